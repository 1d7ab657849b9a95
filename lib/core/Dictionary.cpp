#include "core/Dictionary.h"

// Dictionary's reading, lookup, use tracking, editing and writing; the value codecs
// (ValueReader, DictionaryValue<T>) are in DictionaryValue.cpp.

#include "core/AtomicFile.h"
#include "core/DictionaryEntry.h"
#include "core/DictionaryParser.h"
#include "core/EditDistance.h"
#include "core/Tokenizer.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

namespace spindrift {

namespace fs = std::filesystem;

namespace {

std::string describeValue(const std::vector<Token>& tokens) {
    return describeTokens(tokens);
}

std::string joinKeys(const std::vector<std::string>& keys) {
    std::string out;
    for (const std::string& k : keys) {
        out += (out.empty() ? "" : ", ") + k;
    }
    return out.empty() ? "none" : out;
}

}  // namespace

Dictionary::Dictionary() = default;
Dictionary::~Dictionary() = default;
Dictionary::Dictionary(Dictionary&& other) noexcept = default;
Dictionary& Dictionary::operator=(Dictionary&& other) noexcept = default;

Dictionary::Dictionary(const Dictionary& other)
    : header_(other.header_ ? std::make_unique<Dictionary>(*other.header_) : nullptr)
    , scope_(other.scope_)
    , location_(other.location_)
    , asked_(other.asked_)
    , defaults_(other.defaults_) {
    entries_.reserve(other.entries_.size());
    for (const auto& e : other.entries_) {
        entries_.push_back(std::make_unique<Entry>(*e));
    }
}

Dictionary& Dictionary::operator=(const Dictionary& other) {
    if (this != &other) {
        Dictionary copy(other);
        *this = std::move(copy);
    }
    return *this;
}

Dictionary Dictionary::read(const fs::path& file, const ReadOptions& options) {
    std::ifstream in(file, std::ios::binary);
    std::error_code ec;
    if (!in || fs::is_directory(file, ec)) {
        const bool exists = fs::exists(file, ec);
        throw Error::at(SourceLocation{file.string(), 0}, "",
                        std::string("expected a readable dictionary file, found ") +
                            (exists ? "one that cannot be read" : "no such file"));
    }
    std::ostringstream buffer;
    buffer << in.rdbuf();
    return parse(buffer.str(), file.string(), options);
}

namespace {

/// The message on one line whatever user text it quotes (a file name, a `${...}` spanning
/// lines): compiler-style tools read errors line by line.
Error flattened(const Error& e) {
    std::string message = e.what();
    for (char& c : message) {
        if (c == '\n' || c == '\r') {
            c = ' ';
        }
    }
    return Error(message);
}

}  // namespace

Dictionary Dictionary::parse(std::string_view text,
                             const std::string& fileName,
                             const ReadOptions& options) {
    Dictionary d;
    DictionaryParser parser(options);
    try {
        parser.parseTop(d, text, fileName);
    } catch (const Error& e) {
        throw flattened(e);
    }
    return d;
}

Dictionary::Entry* Dictionary::findLocal(std::string_view key) {
    for (auto& e : entries_) {
        if (!e->directive && e->key == key) {
            return e.get();
        }
    }
    return nullptr;
}

const Dictionary::Entry* Dictionary::findLocal(std::string_view key) const {
    return const_cast<Dictionary*>(this)->findLocal(key);
}

Dictionary::Entry& Dictionary::appendEntry(std::string key) {
    entries_.push_back(std::make_unique<Entry>());
    entries_.back()->key = std::move(key);
    return *entries_.back();
}

std::string Dictionary::scopedKey(std::string_view key) const {
    if (scope_.empty()) {
        return std::string(key);
    }
    return key.empty() ? scope_ : scope_ + "/" + std::string(key);
}

namespace {

void remember(std::vector<std::string>& asked, std::string_view key) {
    if (std::find(asked.begin(), asked.end(), key) == asked.end()) {
        asked.emplace_back(key);
    }
}

}  // namespace

const Dictionary* Dictionary::walk(std::string_view path, std::string_view& last, bool mark) const {
    const Dictionary* d = this;
    for (;;) {
        // A literal key holding '/' wins over the path reading of it.
        if (d->findLocal(path)) {
            last = path;
            return d;
        }
        const std::size_t slash = path.find('/');
        if (slash == std::string_view::npos) {
            last = path;
            return d;
        }
        const std::string_view head = path.substr(0, slash);
        remember(d->asked_, head);
        const Entry* e = d->findLocal(head);
        if (!e || !e->dict) {
            last = path;
            return nullptr;
        }
        if (mark) {
            e->used = true;
        }
        d = e->dict.get();
        path.remove_prefix(slash + 1);
    }
}

const Dictionary::Entry* Dictionary::findPath(std::string_view path, bool mark) const {
    std::string_view last;
    const Dictionary* d = walk(path, last, mark);
    if (!d) {
        return nullptr;
    }
    remember(d->asked_, last);
    return d->findLocal(last);
}

const Dictionary::Entry& Dictionary::require(std::string_view key) const {
    std::string_view last;
    const Dictionary* d = walk(key, last, true);
    if (!d) {
        // Report the deepest dictionary reached and the component missing there.
        const Dictionary* cur = this;
        std::string_view rest = key;
        for (;;) {
            const std::size_t slash = rest.find('/');
            const std::string_view head = rest.substr(0, slash);
            const Entry* e = cur->findLocal(head);
            if (!e || !e->dict) {
                const std::string where = cur->scope_.empty() ? "the top level" : cur->scope_;
                throw Error::at(e ? e->where : cur->location_, cur->scopedKey(head),
                                e ? "expected a dictionary (on the way to '" + std::string(key) +
                                        "'), found " + describeValue(e->tokens)
                                  : "missing dictionary '" + std::string(head) + "' in " + where +
                                        " (keys: " + joinKeys(cur->keys()) + ")" +
                                        didYouMean(head, cur->keys()));
            }
            cur = e->dict.get();
            rest.remove_prefix(slash + 1);
        }
    }
    remember(d->asked_, last);
    const Entry* e = d->findLocal(last);
    if (!e) {
        const std::string where = d->scope_.empty() ? "the top level" : d->scope_;
        throw Error::at(d->location_, d->scopedKey(last),
                        "missing key '" + std::string(last) + "' in " + where +
                            " (keys: " + joinKeys(d->keys()) + ")" + didYouMean(last, d->keys()));
    }
    e->used = true;
    return *e;
}

SourceLocation Dictionary::location(std::string_view key) const {
    const Entry* e = findPath(key, false);
    return e ? e->where : location_;
}

bool Dictionary::found(std::string_view key) const {
    return findPath(key, false) != nullptr;
}

bool Dictionary::isDict(std::string_view key) const {
    const Entry* e = findPath(key, false);
    return e && e->dict;
}

std::vector<std::string> Dictionary::keys() const {
    std::vector<std::string> out;
    out.reserve(entries_.size());
    for (const auto& e : entries_) {
        if (!e->directive) {
            out.push_back(e->key);
        }
    }
    return out;
}

bool Dictionary::empty() const {
    return entries_.empty();
}

const Dictionary& Dictionary::subDict(std::string_view key) const {
    const Entry& e = require(key);
    if (!e.dict) {
        throw Error::at(e.where, scopedKey(key),
                        "expected a dictionary { ... }, found " + describeValue(e.tokens));
    }
    return *e.dict;
}

const Dictionary* Dictionary::findDict(std::string_view key) const {
    const Entry* e = findPath(key, true);
    if (!e || !e->dict) {
        return nullptr;
    }
    e->used = true;
    return e->dict.get();
}

const std::vector<Token>& Dictionary::tokens(std::string_view key) const {
    const Entry& e = require(key);
    if (e.dict) {
        throw Error::at(e.where, scopedKey(key), "expected a value, found a dictionary { ... }");
    }
    return e.tokens;
}

std::vector<Dictionary> Dictionary::dictList(std::string_view key) const {
    const std::vector<Token>& t = tokens(key);
    const SourceLocation where = location(key);
    ValueReader in(t, where, scopedKey(key));
    in.expected = "list of dictionaries ( { ... } ... )";
    std::vector<Dictionary> out;
    const ValueReader::ListStart start = in.beginList();
    if (start.uniform) {
        in.fail(in.expected);
    }
    while (!in.endOfList()) {
        in.expect('{');
        // The braces' tokens, balanced, re-read as dictionary text.
        std::vector<Token> body;
        int depth = 1;
        for (;;) {
            const Token& n = in.next();
            if (n.isPunctuation('{')) {
                ++depth;
            } else if (n.isPunctuation('}') && --depth == 0) {
                break;
            }
            body.push_back(n);
        }
        std::string text;
        for (const Token& b : body) {
            text += b.spelling() + (b.isPunctuation(';') ? "\n" : " ");
        }
        Dictionary element = parse(text, where.file, ReadOptions{false});
        element.location_ = where;
        element.setScope(scopedKey(key) + "/" + std::to_string(out.size()));
        out.push_back(std::move(element));
    }
    if (start.count >= 0 && static_cast<long long>(out.size()) != start.count) {
        in.error("expected " + std::to_string(start.count) + " dictionaries, found " +
                 std::to_string(out.size()));
    }
    in.finish();
    return out;
}

void Dictionary::markUsed(std::string_view key) const {
    if (!key.empty()) {
        const Entry* e = findPath(key, true);
        if (e) {
            e->used = true;
            if (e->dict) {
                e->dict->markUsed();
            }
        }
        return;
    }
    for (const auto& e : entries_) {
        e->used = true;
        if (e->dict) {
            e->dict->markUsed();
        }
    }
}

void Dictionary::collectUnused(std::vector<std::string>& out) const {
    for (const auto& e : entries_) {
        if (e->directive) {
            continue;
        }
        if (!e->used) {
            out.push_back(scopedKey(e->key));
        } else if (e->dict) {
            e->dict->collectUnused(out);
        }
    }
}

std::vector<std::string> Dictionary::unusedKeys() const {
    std::vector<std::string> out;
    collectUnused(out);
    return out;
}

void Dictionary::reportUnused() const {
    for (const auto& e : entries_) {
        if (e->directive) {
            continue;
        }
        if (!e->used) {
            const std::string where = scope_.empty() ? "the top level" : scope_;
            std::string hint = didYouMean(e->key, asked_);
            if (hint.empty() && !asked_.empty()) {
                hint = " (keys read here: " + joinKeys(asked_) + ")";
            }
            throw Error::at(e->where, "", "'" + e->key + "' is not a key of " + where + hint);
        }
        if (e->dict) {
            e->dict->reportUnused();
        }
    }
}

void Dictionary::noteDefault(std::string_view key, std::string value) const {
    defaults_.push_back(scopedKey(key) + " " + value);
}

void Dictionary::collectDefaults(std::vector<std::string>& out) const {
    out.insert(out.end(), defaults_.begin(), defaults_.end());
    for (const auto& e : entries_) {
        if (e->dict) {
            e->dict->collectDefaults(out);
        }
    }
}

std::vector<std::string> Dictionary::defaultsUsed() const {
    std::vector<std::string> out;
    collectDefaults(out);
    return out;
}

void Dictionary::failValue(std::string_view key, std::string_view expected) const {
    throw Error::at(location(key), scopedKey(key),
                    "expected " + std::string(expected) + ", found " +
                        describeValue(findPath(key, false)->tokens));
}

std::size_t Dictionary::choiceIndex(std::string_view key,
                                    const std::vector<std::string_view>& words) const {
    const std::string word = get<std::string>(key);
    for (std::size_t i = 0; i < words.size(); ++i) {
        if (words[i] == word) {
            return i;
        }
    }
    throw Error::at(location(key), scopedKey(key),
                    unknownNameMessage(word, std::vector<std::string>(words.begin(), words.end())));
}

void Dictionary::setScope(std::string scope) {
    scope_ = std::move(scope);
    for (auto& e : entries_) {
        if (e->dict) {
            e->dict->setScope(scopedKey(e->key));
        }
    }
}

namespace {

/// Splits "a/b/c" into the dictionary path "a/b" and the last key "c".
std::pair<std::string_view, std::string_view> splitLast(std::string_view path) {
    const std::size_t slash = path.rfind('/');
    if (slash == std::string_view::npos) {
        return {{}, path};
    }
    return {path.substr(0, slash), path.substr(slash + 1)};
}

}  // namespace

Dictionary& Dictionary::subDictOrAdd(std::string_view key) {
    if (key.empty()) {
        throw Error::at(location_, scope_, "subDictOrAdd: expected a keyword, found nothing");
    }
    Dictionary* d = this;
    std::string_view rest = key;
    for (;;) {
        const std::size_t slash = rest.find('/');
        const std::string_view head = rest.substr(0, slash);
        if (head.empty()) {
            throw Error::at(d->location_, d->scopedKey(key),
                            "expected a path of keywords a/b/c, found an empty component");
        }
        Entry* e = d->findLocal(head);
        if (!e) {
            e = &d->appendEntry(std::string(head));
            e->dict = std::make_unique<Dictionary>();
            e->dict->scope_ = d->scopedKey(head);
            e->dict->location_ = d->location_;
            e->where = d->location_;
        } else if (!e->dict) {
            throw Error::at(e->where, d->scopedKey(head),
                            "expected a dictionary, found " + describeValue(e->tokens));
        }
        e->used = true;
        d = e->dict.get();
        if (slash == std::string_view::npos) {
            return *d;
        }
        rest.remove_prefix(slash + 1);
    }
}

void Dictionary::setTokens(std::string_view key, std::vector<Token> tokens) {
    const auto [path, last] = splitLast(key);
    Dictionary& d = path.empty() ? *this : subDictOrAdd(path);
    if (last.empty()) {
        throw Error::at(location_, scopedKey(key), "set: expected a keyword, found nothing");
    }
    Entry* e = d.findLocal(last);
    if (!e) {
        e = &d.appendEntry(std::string(last));
        e->where = d.location_;
    }
    e->dict.reset();
    e->tokens = std::move(tokens);
}

void Dictionary::set(std::string_view key, const Dictionary& value) {
    const auto [path, last] = splitLast(key);
    Dictionary& d = path.empty() ? *this : subDictOrAdd(path);
    if (last.empty()) {
        throw Error::at(location_, scopedKey(key), "set: expected a keyword, found nothing");
    }
    auto copy = std::make_unique<Dictionary>(value);
    copy->header_.reset();
    Entry* e = d.findLocal(last);
    if (!e) {
        e = &d.appendEntry(std::string(last));
        e->where = d.location_;
    }
    e->tokens.clear();
    e->dict = std::move(copy);
    e->dict->setScope(d.scopedKey(last));
}

void Dictionary::setFromText(std::string_view key,
                             std::string_view text,
                             const ReadOptions& options) {
    Dictionary scratch;
    DictionaryParser parser(options);
    const std::string name(splitLast(key).second);
    parser.parseValue(*this, scratch, name.empty() ? std::string("value") : name, text,
                      location_.file.empty() ? "<value>" : location_.file);
    const Entry& e = *scratch.entries_.front();
    if (e.dict) {
        set(key, *e.dict);
    } else {
        setTokens(key, e.tokens);
    }
}

void Dictionary::remove(std::string_view key) {
    Dictionary* d = this;
    std::string_view last = key;
    // A literal key holding '/' is removed as such; otherwise `a/b/c` is a path.
    const std::size_t slash = key.rfind('/');
    if (!findLocal(key) && slash != std::string_view::npos) {
        const Entry* e = findPath(key.substr(0, slash), false);
        if (!e || !e->dict) {
            return;
        }
        d = e->dict.get();
        last = key.substr(slash + 1);
    }
    auto& v = d->entries_;
    v.erase(std::remove_if(v.begin(), v.end(),
                           [last](const auto& en) { return !en->directive && en->key == last; }),
            v.end());
}

void Dictionary::merge(const Dictionary& other) {
    for (const auto& src : other.entries_) {
        if (src->directive) {
            entries_.push_back(std::make_unique<Entry>(*src));
            continue;
        }
        Entry* e = findLocal(src->key);
        if (e && e->dict && src->dict) {
            e->dict->merge(*src->dict);
            continue;
        }
        if (!e) {
            e = &appendEntry(src->key);
        }
        e->where = src->where;
        e->tokens = src->tokens;
        e->dict = src->dict ? std::make_unique<Dictionary>(*src->dict) : nullptr;
        if (e->dict) {
            e->dict->setScope(scopedKey(e->key));
        }
    }
}

bool Dictionary::operator==(const Dictionary& other) const {
    if (entries_.size() != other.entries_.size()) {
        return false;
    }
    for (std::size_t i = 0; i < entries_.size(); ++i) {
        const Entry& a = *entries_[i];
        const Entry& b = *other.entries_[i];
        if (a.key != b.key || a.directive != b.directive || a.tokens != b.tokens ||
            static_cast<bool>(a.dict) != static_cast<bool>(b.dict)) {
            return false;
        }
        if (a.dict && !(*a.dict == *b.dict)) {
            return false;
        }
    }
    return true;
}

namespace {

std::string keySpelling(const std::string& key) {
    return isPlainWord(key) ? key : Token::string(key).spelling();
}

}  // namespace

void Dictionary::writeBody(std::string& out, int indent) const {
    const std::string pad(static_cast<std::size_t>(indent) * 4, ' ');
    for (const auto& e : entries_) {
        if (e->directive) {
            // Kept as written: `#include "file"`, `#remove (a b)`, `$macro;`.
            out += pad + e->key;
            if (!e->tokens.empty()) {
                out += " " + joinTokens(e->tokens);
            }
            out += e->key[0] == '$' ? ";\n" : "\n";
            continue;
        }
        const std::string key = keySpelling(e->key);
        if (e->dict) {
            out += pad + key + "\n" + pad + "{\n";
            e->dict->writeBody(out, indent + 1);
            out += pad + "}\n";
            continue;
        }
        out += pad + key;
        if (!e->tokens.empty()) {
            // Values line up in column 16 as in OpenFOAM's own files.
            out += std::string(key.size() < 15 ? 16 - key.size() : 1, ' ');
            out += joinTokens(e->tokens);
        }
        out += ";\n";
    }
}

std::string Dictionary::str() const {
    std::string out;
    writeBody(out, 0);
    return out;
}

void Dictionary::write(const fs::path& file, std::string_view className) const {
    Dictionary header = header_ ? *header_ : Dictionary();
    if (!header.found("version")) {
        header.setFromText("version", "2.0", ReadOptions{false});  // spelt as OpenFOAM does
    }
    header.set("format", std::string("ascii"));
    header.set("class", std::string(className));
    header.set("object", file.filename().string());
    std::string text =
        "/*--------------------------------*- C++ -*----------------------------------*\\\n"
        "  Written by Spindrift\n"
        "\\*---------------------------------------------------------------------------*/\n"
        "FoamFile\n{\n";
    header.writeBody(text, 1);
    text += "}\n\n" + str();
    AtomicFile atomic(file);
    {
        std::ofstream out(atomic.path(), std::ios::binary | std::ios::trunc);
        if (!out) {
            throw Error::at(
                SourceLocation{file.string(), 0}, "",
                std::string("expected a writable folder, found ") + std::strerror(errno));
        }
        errno = 0;
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        out.flush();
        if (!out) {
            // The system's reason ("No space left on device", "File too large"), as the
            // field writers give it.
            throw Error::at(SourceLocation{file.string(), 0}, "",
                            std::string("writing failed (disk full?): ") +
                                (errno != 0 ? std::strerror(errno) : "the write failed") +
                                "; the old file is unchanged");
        }
    }
    atomic.commit();
}

FoamHeader parseFoamHeader(std::string_view text, const std::string& fileName) {
    Tokenizer tz(text, fileName);
    FoamHeader h{Dictionary(), 0, 1};
    DictionaryParser parser(ReadOptions{false});
    try {
        parser.parseHeader(tz, h.dict);
        tz.skipSpace();
    } catch (const Error& e) {
        throw flattened(e);
    }
    h.bodyOffset = tz.offset();
    h.bodyLine = tz.line();
    return h;
}

}  // namespace spindrift
