#pragma once

#include "core/Error.h"
#include "core/Token.h"
#include "core/Types.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace spindrift {

class Dictionary;

/// Reads typed values from the tokens of one primitive entry, and words its errors as
/// `file:line: scope/key: expected <what>, found <what was there>`.
class ValueReader {
public:
    ValueReader(const std::vector<Token>& tokens, SourceLocation where, std::string key);

    bool atEnd() const { return pos_ >= tokens_.size(); }
    const Token& peek() const;  ///< throws (as fail) at the end
    const Token& next();        ///< throws (as fail) at the end
    double number();            ///< next token as a Number
    long long integer();        ///< next token as an integral Number
    std::string word();         ///< next token as a Word or String
    void expect(char punctuation);
    /// Skips an OpenFOAM dimension set `[0 1 -2 0 0 0 0]` and a leading copy of the key
    /// (`nu nu [0 2 -1 0 0 0 0] 1e-6;`), so dimensioned entries read as plain values.
    void skipDimensions();
    /// Starts a list: `(`, `N (`, or `N {` (uniform). Returns the count (-1 when not
    /// counted) and whether it is a uniform list (the caller reads one element then calls
    /// endList).
    struct ListStart {
        long long count = -1;
        bool uniform = false;
    };
    ListStart beginList();
    /// True at the closing `)` of a non-uniform list (consumes it).
    bool endOfList();
    void endList(const ListStart& start);
    /// Throws unless every token was consumed.
    void finish();

    /// Throws `expected <expected>, found <the whole value>`.
    [[noreturn]] void fail(std::string_view expected) const;
    /// Throws a message about this entry at its location.
    [[noreturn]] void error(std::string_view message) const;

    /// The expected-type name of the value being read, for fail() messages from nested reads.
    std::string expected;

private:
    const std::vector<Token>& tokens_;
    std::size_t pos_ = 0;
    SourceLocation where_;
    std::string key_;
};

/// Conversion between C++ values and dictionary tokens. Specialised for bool, int,
/// long (= std::int64_t), unsigned long (= std::size_t), float, double, std::string,
/// Vec3d, Vec3f, Eigen::Matrix3d (9 numbers, row-major), std::vector of double, float,
/// int, std::string, Vec3d, Vec3f, and std::vector<Token> (the raw tokens). Another module
/// may add a type by specialising this template with these two functions.
template <class T>
struct DictionaryValue;

#define SPINDRIFT_DICTIONARY_VALUE(T)                                \
    template <>                                                      \
    struct DictionaryValue<T> {                                      \
        static const char* name();                                   \
        static T decode(ValueReader& in);                            \
        static void encode(const T& value, std::vector<Token>& out); \
    }

SPINDRIFT_DICTIONARY_VALUE(bool);
SPINDRIFT_DICTIONARY_VALUE(int);
SPINDRIFT_DICTIONARY_VALUE(long);
SPINDRIFT_DICTIONARY_VALUE(unsigned long);
SPINDRIFT_DICTIONARY_VALUE(float);
SPINDRIFT_DICTIONARY_VALUE(double);
SPINDRIFT_DICTIONARY_VALUE(std::string);
SPINDRIFT_DICTIONARY_VALUE(Vec3d);
SPINDRIFT_DICTIONARY_VALUE(Vec3f);
SPINDRIFT_DICTIONARY_VALUE(Eigen::Matrix3d);
SPINDRIFT_DICTIONARY_VALUE(std::vector<double>);
SPINDRIFT_DICTIONARY_VALUE(std::vector<float>);
SPINDRIFT_DICTIONARY_VALUE(std::vector<int>);
SPINDRIFT_DICTIONARY_VALUE(std::vector<std::string>);
SPINDRIFT_DICTIONARY_VALUE(std::vector<Vec3d>);
SPINDRIFT_DICTIONARY_VALUE(std::vector<Vec3f>);
SPINDRIFT_DICTIONARY_VALUE(std::vector<Token>);

#undef SPINDRIFT_DICTIONARY_VALUE

/// How a dictionary file is read.
struct ReadOptions {
    /// Resolve `#include`, `#includeEtc`, `$var` and `#eval` while reading (OpenFOAM's
    /// behaviour). When false, directives and macros are kept as written, so that a file can
    /// be edited and rewritten without expanding it (foamDictionary's
    /// `-disableFunctionEntries`).
    bool expand = true;
};

/// An OpenFOAM-syntax dictionary: ordered `key value;` entries and nested `key { ... }`
/// dictionaries, as read from a file (macros and includes resolved) or built in code.
///
/// The language is OpenFOAM's (ESI v1912 `dictionary`, `ISstream`, `primitiveEntry`):
/// `//` and `/* */` comments, a `FoamFile` header, words, quoted strings, numbers,
/// switches (true/false, on/off, yes/no, y/n, t/f, none), lists `( ... )`, counted lists
/// `N ( ... )`, uniform lists `N{v}`, dimension sets `[0 1 -2 0 0 0 0]`, `#include "file"`
/// (relative to the including file), `#includeIfPresent`, `#includeEtc "file"`
/// (SPINDRIFT_ETC's folders, then `<executable>/../etc`, then the source tree's etc/),
/// `#remove key`, `$var`, `${var}`, scoped
/// `$a.b`, `$a/b`, `$..a` (parent), `$:a.b` (top level), sub-dictionary copies
/// `{ $solver; iterations 8; }`, and `#eval "expr"` / `#eval{ expr }` arithmetic
/// (+ - * / ^ %, parentheses, sqrt sin cos tan asin acos atan atan2 exp log log10 pow abs
/// min max floor ceil round sinh cosh tanh degToRad radToDeg, pi, and $var inside).
/// A repeated key replaces the earlier value; a repeated sub-dictionary is merged into it.
///
/// Lookups take a key or a path `a/b/c`. Every `get` marks the entry used, so that
/// reportUnused() can turn a key nobody read (a typo) into an error, as pbrt's
/// ReportUnused does. Every error is one compiler-style line:
/// `file:line: scope/key: expected X, found Y`.
///
/// A Dictionary is a value: copying copies every entry; `used` marks are per copy. Reads
/// record what was asked for, so read one Dictionary from one thread at a time (read the
/// settings before a parallel loop, as the hot loops should anyway).
class Dictionary {
public:
    Dictionary();
    ~Dictionary();
    Dictionary(const Dictionary& other);
    Dictionary(Dictionary&& other) noexcept;
    Dictionary& operator=(const Dictionary& other);
    Dictionary& operator=(Dictionary&& other) noexcept;

    /// Reads and parses a file (includes relative to it). Throws Error.
    static Dictionary read(const std::filesystem::path& file, const ReadOptions& options = {});
    /// Parses text; `fileName` is used in messages and to resolve relative `#include`s
    /// (relative to the current directory when it names no existing file's folder).
    static Dictionary parse(std::string_view text,
                            const std::string& fileName = "<string>",
                            const ReadOptions& options = {});

    /// Scope path from the top, e.g. "pressureSolver/dfsph"; "" at the top.
    const std::string& scope() const { return scope_; }
    /// File and line of the opening brace (the file start for the top level).
    const SourceLocation& location() const { return location_; }
    /// Where the entry `key` (a path) was read; the dictionary's location if it is absent.
    SourceLocation location(std::string_view key) const;

    bool found(std::string_view key) const;
    bool isDict(std::string_view key) const;
    /// Keys in file order, FoamFile header excluded.
    std::vector<std::string> keys() const;
    bool empty() const;

    /// The value of `key` (a path) as T. Throws for a missing key (listing the keys of the
    /// scope), a sub-dictionary, or a value that is not a T (`expected scalar, found word
    /// 'auto'`). Marks the entry used.
    template <class T>
    T get(std::string_view key) const {
        ValueReader in(tokens(key), location(key), scopedKey(key));
        in.expected = DictionaryValue<T>::name();
        T value = DictionaryValue<T>::decode(in);
        in.finish();
        return value;
    }

    /// get<T>(key) when the key exists, else `fallback` (recorded in defaultsUsed()).
    template <class T>
    T getOrDefault(std::string_view key, const T& fallback) const {
        if (!found(key)) {
            std::vector<Token> t;
            DictionaryValue<T>::encode(fallback, t);
            noteDefault(key, joinTokens(t));
            return fallback;
        }
        return get<T>(key);
    }

    /// get<T>(key), then `ok(value)` must hold, else `expected <expected>, found <value>`.
    /// Example: `d.getCheck<Real>("cfl", [](Real c) { return c > 0; }, "a positive number")`.
    template <class T, class Pred>
    T getCheck(std::string_view key, Pred ok, std::string_view expected) const {
        T value = get<T>(key);
        if (!ok(value)) {
            failValue(key, expected);
        }
        return value;
    }

    /// getOrDefault with the same check as getCheck (applied to a present value only).
    template <class T, class Pred>
    T getCheckOrDefault(std::string_view key,
                        const T& fallback,
                        Pred ok,
                        std::string_view expected) const {
        if (!found(key)) {
            return getOrDefault<T>(key, fallback);
        }
        return getCheck<T>(key, ok, expected);
    }

    /// A keyword from a fixed set, as the value it stands for: `choices` pairs each
    /// accepted word with its value. Any other word fails with the registry's message,
    /// `file:line: key: unknown 'bianry'; valid: ascii, binary (did you mean 'binary'?)`.
    /// Example: `d.getChoice<Format>("writeFormat", {{"ascii", ascii}, {"binary", binary}})`.
    template <class E>
    E getChoice(std::string_view key,
                std::initializer_list<std::pair<const char*, E>> choices) const {
        std::vector<std::string_view> words;
        words.reserve(choices.size());
        for (const auto& c : choices) {
            words.emplace_back(c.first);
        }
        return (choices.begin() + choiceIndex(key, words))->second;
    }

    /// getChoice when the key exists, else `fallback` (recorded in defaultsUsed() by its
    /// word).
    template <class E>
    E getChoiceOrDefault(std::string_view key,
                         E fallback,
                         std::initializer_list<std::pair<const char*, E>> choices) const {
        if (found(key)) {
            return getChoice<E>(key, choices);
        }
        for (const auto& c : choices) {
            if (c.second == fallback) {
                noteDefault(key, c.first);
                break;
            }
        }
        return fallback;
    }

    /// The sub-dictionary `key` (a path); throws when missing or not a dictionary.
    /// Marks it used.
    const Dictionary& subDict(std::string_view key) const;
    /// The sub-dictionary `key`, or nullptr when missing or not a dictionary. Marks it used.
    const Dictionary* findDict(std::string_view key) const;
    /// Raw tokens of a primitive entry (after macro expansion). Marks it used.
    const std::vector<Token>& tokens(std::string_view key) const;
    /// A list of dictionaries, `key ( { a 1; } { a 2; } );`, as Dictionaries with scopes
    /// `key/0`, `key/1`, ... Their unread keys are not seen by reportUnused().
    std::vector<Dictionary> dictList(std::string_view key) const;

    /// Marks `key` (or the whole dictionary when key is empty) and everything below as used,
    /// for entries read by other means.
    void markUsed(std::string_view key = {}) const;
    /// Throws Error for the first unread key, depth first, with a did-you-mean from the
    /// keys the program asked for: `file:line: 'maxIter' is not a key of
    /// pressureSolver/dfsph (did you mean 'maxIterations'?)`. Ignores FoamFile.
    void reportUnused() const;
    /// Scoped paths of all unread keys (a sub-dictionary nobody opened counts as one).
    std::vector<std::string> unusedKeys() const;
    /// `scope/key value` for every getOrDefault that fell back, in call order, recursively.
    std::vector<std::string> defaultsUsed() const;

    /// Sets `key` (a path; missing sub-dictionaries are added) to `value`, replacing an
    /// existing entry in place or appending a new one. std::string becomes a word when it
    /// is one, else a quoted string. T = Dictionary sets a sub-dictionary.
    template <class T>
    void set(std::string_view key, const T& value) {
        std::vector<Token> t;
        DictionaryValue<T>::encode(value, t);
        setTokens(key, std::move(t));
    }
    void set(std::string_view key, const char* value) { set(key, std::string(value)); }
    void set(std::string_view key, const Dictionary& value);
    /// Sets a primitive entry from raw tokens.
    void setTokens(std::string_view key, std::vector<Token> tokens);
    /// Sets `key` from text in dictionary syntax: `1e-3`, `(0 0 -9.81)`, `{ a 1; }`.
    /// Macros in it are resolved against this dictionary (kept as written when
    /// `options.expand` is false).
    void setFromText(std::string_view key, std::string_view text, const ReadOptions& options = {});
    /// The sub-dictionary `key` (a path), added empty when missing; throws when `key` is a
    /// primitive entry.
    Dictionary& subDictOrAdd(std::string_view key);
    /// Removes `key` (a path) if present.
    void remove(std::string_view key);
    /// Adds every entry of `other`, replacing primitives and merging sub-dictionaries.
    void merge(const Dictionary& other);

    /// The parsed `FoamFile` header, or nullptr.
    const Dictionary* header() const { return header_.get(); }

    /// OpenFOAM syntax, no header, readable back to an equal Dictionary and accepted by
    /// OpenFOAM's foamDictionary.
    std::string str() const;
    /// Writes a FoamFile header and str(), atomically: to a temporary file in the same
    /// folder, then renamed over `file`. The header is the parsed one (its `location`,
    /// `note`... kept) or a new one, with `format ascii`, `class className` and
    /// `object <file name>`.
    void write(const std::filesystem::path& file, std::string_view className = "dictionary") const;

    /// Same keys in the same order, equal sub-dictionaries, equal tokens (kind and text).
    /// Locations, scopes and used marks are ignored.
    bool operator==(const Dictionary& other) const;

    /// `scope/key` for messages.
    std::string scopedKey(std::string_view key) const;

private:
    friend class DictionaryParser;
    struct Entry;

    Entry* findLocal(std::string_view key);
    const Entry* findLocal(std::string_view key) const;
    /// Resolves a path to (the dictionary holding the last component, the last component).
    const Dictionary* walk(std::string_view path, std::string_view& last, bool mark) const;
    const Entry* findPath(std::string_view path, bool mark) const;
    const Entry& require(std::string_view key) const;
    Entry& appendEntry(std::string key);
    void noteDefault(std::string_view key, std::string value) const;
    [[noreturn]] void failValue(std::string_view key, std::string_view expected) const;
    /// The index of `key`'s word in `words`; throws the unknown-name Error when absent.
    std::size_t choiceIndex(std::string_view key, const std::vector<std::string_view>& words) const;
    void setScope(std::string scope);
    void writeBody(std::string& out, int indent) const;
    void collectUnused(std::vector<std::string>& out) const;
    void collectDefaults(std::vector<std::string>& out) const;

    std::vector<std::unique_ptr<Entry>> entries_;
    std::unique_ptr<Dictionary> header_;
    std::string scope_;
    SourceLocation location_;
    mutable std::vector<std::string> asked_;     ///< keys the program looked up here
    mutable std::vector<std::string> defaults_;  ///< `key value` for each default used
};

/// A FoamFile header and where the body after it begins, for field files whose body is a
/// bare (possibly binary) list that the dictionary parser must not read.
struct FoamHeader {
    Dictionary dict;         ///< the entries inside `FoamFile { }` (format, class, object...)
    std::size_t bodyOffset;  ///< byte offset of the first token after the header and comments
    int bodyLine;            ///< 1-based line of that byte
};

/// Parses the leading comments and `FoamFile { ... }` of `text`. Throws Error when the
/// header is missing or malformed.
FoamHeader parseFoamHeader(std::string_view text, const std::string& fileName);

}  // namespace spindrift
