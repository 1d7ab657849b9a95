#include "core/Dictionary.h"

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

/// Largest uniform list `N{v}` a value may expand to: a typo or hostile count must not
/// allocate gigabytes. Field files (which can be larger) have their own reader.
constexpr long long maxUniformList = 1LL << 26;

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

ValueReader::ValueReader(const std::vector<Token>& tokens, SourceLocation where, std::string key)
    : tokens_(tokens), where_(std::move(where)), key_(std::move(key)) {}

void ValueReader::fail(std::string_view what) const {
    std::string found = describeValue(tokens_);
    if (tokens_.size() > 1 && pos_ < tokens_.size()) {
        found = tokens_[pos_].describe() + " in " + found;
    } else if (tokens_.size() > 1 && pos_ >= tokens_.size()) {
        found = "the end of " + found;
    }
    throw Error::at(where_, key_, "expected " + std::string(what) + ", found " + found);
}

void ValueReader::error(std::string_view message) const {
    throw Error::at(where_, key_, std::string(message));
}

const Token& ValueReader::peek() const {
    if (atEnd()) {
        fail(expected);
    }
    return tokens_[pos_];
}

const Token& ValueReader::next() {
    const Token& t = peek();
    ++pos_;
    return t;
}

double ValueReader::number() {
    const Token& t = peek();
    if (t.kind == Token::Kind::Number) {
        ++pos_;
        return t.number;
    }
    if (t.isWord("inf") || t.isWord("-inf") || t.isWord("nan")) {
        ++pos_;
        return t.text == "nan"
                   ? std::numeric_limits<double>::quiet_NaN()
                   : (t.text == "inf" ? 1 : -1) * std::numeric_limits<double>::infinity();
    }
    fail(expected);
}

long long ValueReader::integer() {
    const Token& t = peek();
    if (t.kind != Token::Kind::Number) {
        fail(expected);
    }
    long long value = 0;
    if (t.isInteger) {
        std::string_view s = t.text;
        if (!s.empty() && s.front() == '+') {
            s.remove_prefix(1);
        }
        const auto r = std::from_chars(s.data(), s.data() + s.size(), value);
        if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
            fail(expected + " (within 64 bits)");
        }
    } else {
        // `10.0` or an #eval result: accepted when it is a whole number held exactly.
        constexpr double exact = 9007199254740992.0;  // 2^53
        if (t.number != std::floor(t.number) || std::abs(t.number) > exact) {
            fail(expected);
        }
        value = static_cast<long long>(t.number);
    }
    ++pos_;
    return value;
}

std::string ValueReader::word() {
    const Token& t = peek();
    if (t.kind != Token::Kind::Word && t.kind != Token::Kind::String) {
        fail(expected);
    }
    ++pos_;
    return t.text;
}

void ValueReader::expect(char punctuation) {
    if (atEnd() || !tokens_[pos_].isPunctuation(punctuation)) {
        fail(expected);
    }
    ++pos_;
}

void ValueReader::skipDimensions() {
    const std::string_view last = std::string_view(key_).substr(key_.rfind('/') + 1);
    if (pos_ + 1 < tokens_.size() && tokens_[pos_].kind == Token::Kind::Word &&
        tokens_[pos_].text == last && tokens_[pos_ + 1].isPunctuation('[')) {
        ++pos_;
    }
    if (pos_ < tokens_.size() && tokens_[pos_].isPunctuation('[')) {
        while (pos_ < tokens_.size() && !tokens_[pos_].isPunctuation(']')) {
            ++pos_;
        }
        expect(']');
    }
}

ValueReader::ListStart ValueReader::beginList() {
    ListStart start;
    if (pos_ + 1 < tokens_.size() && tokens_[pos_].kind == Token::Kind::Number &&
        (tokens_[pos_ + 1].isPunctuation('(') || tokens_[pos_ + 1].isPunctuation('{'))) {
        start.count = integer();
        if (start.count < 0) {
            --pos_;
            fail(expected + " (a list size is not negative)");
        }
        if (tokens_[pos_].isPunctuation('{')) {
            if (start.count > maxUniformList) {
                --pos_;
                fail(expected + " of at most " + std::to_string(maxUniformList) + " elements");
            }
            start.uniform = true;
            ++pos_;
            return start;
        }
    }
    expect('(');
    return start;
}

bool ValueReader::endOfList() {
    if (atEnd()) {
        fail(expected);
    }
    if (tokens_[pos_].isPunctuation(')')) {
        ++pos_;
        return true;
    }
    return false;
}

void ValueReader::endList(const ListStart& start) {
    expect(start.uniform ? '}' : ')');
}

void ValueReader::finish() {
    if (!atEnd()) {
        fail(expected);
    }
}

namespace {

template <class T, class Element>
std::vector<T> readList(ValueReader& in, Element element) {
    const ValueReader::ListStart start = in.beginList();
    std::vector<T> out;
    if (start.uniform) {
        const T value = element(in);
        in.endList(start);
        out.assign(static_cast<std::size_t>(start.count), value);
        return out;
    }
    while (!in.endOfList()) {
        out.push_back(element(in));
    }
    if (start.count >= 0 && static_cast<long long>(out.size()) != start.count) {
        in.error("expected " + in.expected + " of " + std::to_string(start.count) +
                 " elements (the count before '('), found " + std::to_string(out.size()));
    }
    return out;
}

double readFloat(ValueReader& in) {
    const double v = in.number();
    if (std::isfinite(v) && std::abs(v) > static_cast<double>(std::numeric_limits<float>::max())) {
        in.fail(in.expected + " within single precision");
    }
    return v;
}

Token floatToken(float value) {
    if (!std::isfinite(value)) {
        return Token::real(value);
    }
    char buffer[32];
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, value);
    Token t;
    t.kind = Token::Kind::Number;
    t.text = std::string(buffer, r.ptr);
    t.number = static_cast<double>(value);
    t.isInteger = t.text.find_first_of(".eE") == std::string::npos;
    return t;
}

template <class V>
void writeVector(const V& v, std::vector<Token>& out) {
    out.push_back(Token::punctuation('('));
    for (int i = 0; i < 3; ++i) {
        if constexpr (std::is_same_v<typename V::Scalar, float>) {
            out.push_back(floatToken(v[i]));
        } else {
            out.push_back(Token::real(v[i]));
        }
    }
    out.push_back(Token::punctuation(')'));
}

}  // namespace

const char* DictionaryValue<bool>::name() {
    return "switch (true/false, on/off, yes/no)";
}
bool DictionaryValue<bool>::decode(ValueReader& in) {
    // OpenFOAM's Switch names (v1912 Switch.C), plus their one-letter forms.
    static const char* const yes[] = {"true", "yes", "on", "any", "t", "y"};
    static const char* const no[] = {"false", "no", "off", "none", "f", "n"};
    const Token& t = in.peek();
    if (t.kind == Token::Kind::Word) {
        for (const char* w : yes) {
            if (t.text == w) {
                in.next();
                return true;
            }
        }
        for (const char* w : no) {
            if (t.text == w) {
                in.next();
                return false;
            }
        }
    }
    in.fail(in.expected);
}
void DictionaryValue<bool>::encode(const bool& value, std::vector<Token>& out) {
    out.push_back(Token::word(value ? "true" : "false"));
}

const char* DictionaryValue<int>::name() {
    return "integer";
}
int DictionaryValue<int>::decode(ValueReader& in) {
    const long long v = in.integer();
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
        in.error("expected integer within 32 bits, found " + std::to_string(v));
    }
    return static_cast<int>(v);
}
void DictionaryValue<int>::encode(const int& value, std::vector<Token>& out) {
    out.push_back(Token::integer(value));
}

const char* DictionaryValue<long>::name() {
    return "integer";
}
long DictionaryValue<long>::decode(ValueReader& in) {
    return static_cast<long>(in.integer());
}
void DictionaryValue<long>::encode(const long& value, std::vector<Token>& out) {
    out.push_back(Token::integer(value));
}

const char* DictionaryValue<unsigned long>::name() {
    return "non-negative integer";
}
unsigned long DictionaryValue<unsigned long>::decode(ValueReader& in) {
    const long long v = in.integer();
    if (v < 0) {
        in.error("expected non-negative integer, found " + std::to_string(v));
    }
    return static_cast<unsigned long>(v);
}
void DictionaryValue<unsigned long>::encode(const unsigned long& value, std::vector<Token>& out) {
    if (value > static_cast<unsigned long>(std::numeric_limits<long long>::max())) {
        throw Error("DictionaryValue<unsigned long>: " + std::to_string(value) +
                    " does not fit a signed 64-bit label");
    }
    out.push_back(Token::integer(static_cast<long long>(value)));
}

const char* DictionaryValue<float>::name() {
    return "scalar";
}
float DictionaryValue<float>::decode(ValueReader& in) {
    in.skipDimensions();
    return static_cast<float>(readFloat(in));
}
void DictionaryValue<float>::encode(const float& value, std::vector<Token>& out) {
    out.push_back(floatToken(value));
}

const char* DictionaryValue<double>::name() {
    return "scalar";
}
double DictionaryValue<double>::decode(ValueReader& in) {
    in.skipDimensions();
    return in.number();
}
void DictionaryValue<double>::encode(const double& value, std::vector<Token>& out) {
    out.push_back(Token::real(value));
}

const char* DictionaryValue<std::string>::name() {
    return "word or string";
}
std::string DictionaryValue<std::string>::decode(ValueReader& in) {
    return in.word();
}
void DictionaryValue<std::string>::encode(const std::string& value, std::vector<Token>& out) {
    out.push_back(isPlainWord(value) ? Token::word(value) : Token::string(value));
}

const char* DictionaryValue<Vec3d>::name() {
    return "vector (x y z)";
}
Vec3d DictionaryValue<Vec3d>::decode(ValueReader& in) {
    in.skipDimensions();
    in.expect('(');
    Vec3d v;
    for (int i = 0; i < 3; ++i) {
        v[i] = in.number();
    }
    in.expect(')');
    return v;
}
void DictionaryValue<Vec3d>::encode(const Vec3d& value, std::vector<Token>& out) {
    writeVector(value, out);
}

const char* DictionaryValue<Vec3f>::name() {
    return "vector (x y z)";
}
Vec3f DictionaryValue<Vec3f>::decode(ValueReader& in) {
    in.skipDimensions();
    in.expect('(');
    Vec3f v;
    for (int i = 0; i < 3; ++i) {
        v[i] = static_cast<float>(readFloat(in));
    }
    in.expect(')');
    return v;
}
void DictionaryValue<Vec3f>::encode(const Vec3f& value, std::vector<Token>& out) {
    writeVector(value, out);
}

const char* DictionaryValue<Eigen::Matrix3d>::name() {
    return "tensor (xx xy xz yx yy yz zx zy zz)";
}
Eigen::Matrix3d DictionaryValue<Eigen::Matrix3d>::decode(ValueReader& in) {
    in.skipDimensions();
    in.expect('(');
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
            m(r, c) = in.number();
        }
    }
    in.expect(')');
    return m;
}
void DictionaryValue<Eigen::Matrix3d>::encode(const Eigen::Matrix3d& value,
                                              std::vector<Token>& out) {
    out.push_back(Token::punctuation('('));
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
            out.push_back(Token::real(value(r, c)));
        }
    }
    out.push_back(Token::punctuation(')'));
}

const char* DictionaryValue<std::vector<double>>::name() {
    return "list of scalars";
}
std::vector<double> DictionaryValue<std::vector<double>>::decode(ValueReader& in) {
    return readList<double>(in, [](ValueReader& r) { return r.number(); });
}
void DictionaryValue<std::vector<double>>::encode(const std::vector<double>& value,
                                                  std::vector<Token>& out) {
    out.push_back(Token::punctuation('('));
    for (double v : value) {
        out.push_back(Token::real(v));
    }
    out.push_back(Token::punctuation(')'));
}

const char* DictionaryValue<std::vector<float>>::name() {
    return "list of scalars";
}
std::vector<float> DictionaryValue<std::vector<float>>::decode(ValueReader& in) {
    return readList<float>(in, [](ValueReader& r) { return static_cast<float>(readFloat(r)); });
}
void DictionaryValue<std::vector<float>>::encode(const std::vector<float>& value,
                                                 std::vector<Token>& out) {
    out.push_back(Token::punctuation('('));
    for (float v : value) {
        out.push_back(floatToken(v));
    }
    out.push_back(Token::punctuation(')'));
}

const char* DictionaryValue<std::vector<int>>::name() {
    return "list of integers";
}
std::vector<int> DictionaryValue<std::vector<int>>::decode(ValueReader& in) {
    return readList<int>(in, [](ValueReader& r) { return DictionaryValue<int>::decode(r); });
}
void DictionaryValue<std::vector<int>>::encode(const std::vector<int>& value,
                                               std::vector<Token>& out) {
    out.push_back(Token::punctuation('('));
    for (int v : value) {
        out.push_back(Token::integer(v));
    }
    out.push_back(Token::punctuation(')'));
}

const char* DictionaryValue<std::vector<std::string>>::name() {
    return "list of words";
}
std::vector<std::string> DictionaryValue<std::vector<std::string>>::decode(ValueReader& in) {
    return readList<std::string>(in, [](ValueReader& r) { return r.word(); });
}
void DictionaryValue<std::vector<std::string>>::encode(const std::vector<std::string>& value,
                                                       std::vector<Token>& out) {
    out.push_back(Token::punctuation('('));
    for (const std::string& v : value) {
        DictionaryValue<std::string>::encode(v, out);
    }
    out.push_back(Token::punctuation(')'));
}

const char* DictionaryValue<std::vector<Vec3d>>::name() {
    return "list of vectors";
}
std::vector<Vec3d> DictionaryValue<std::vector<Vec3d>>::decode(ValueReader& in) {
    return readList<Vec3d>(in, [](ValueReader& r) { return DictionaryValue<Vec3d>::decode(r); });
}
void DictionaryValue<std::vector<Vec3d>>::encode(const std::vector<Vec3d>& value,
                                                 std::vector<Token>& out) {
    out.push_back(Token::punctuation('('));
    for (const Vec3d& v : value) {
        writeVector(v, out);
    }
    out.push_back(Token::punctuation(')'));
}

const char* DictionaryValue<std::vector<Vec3f>>::name() {
    return "list of vectors";
}
std::vector<Vec3f> DictionaryValue<std::vector<Vec3f>>::decode(ValueReader& in) {
    return readList<Vec3f>(in, [](ValueReader& r) { return DictionaryValue<Vec3f>::decode(r); });
}
void DictionaryValue<std::vector<Vec3f>>::encode(const std::vector<Vec3f>& value,
                                                 std::vector<Token>& out) {
    out.push_back(Token::punctuation('('));
    for (const Vec3f& v : value) {
        writeVector(v, out);
    }
    out.push_back(Token::punctuation(')'));
}

const char* DictionaryValue<std::vector<Token>>::name() {
    return "tokens";
}
std::vector<Token> DictionaryValue<std::vector<Token>>::decode(ValueReader& in) {
    std::vector<Token> out;
    while (!in.atEnd()) {
        out.push_back(in.next());
    }
    return out;
}
void DictionaryValue<std::vector<Token>>::encode(const std::vector<Token>& value,
                                                 std::vector<Token>& out) {
    out.insert(out.end(), value.begin(), value.end());
}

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
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        out.flush();
        if (!out) {
            throw Error::at(SourceLocation{file.string(), 0}, "",
                            "writing failed (disk full?): the old file is unchanged");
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
