#include "core/Dictionary.h"
#include "core/DictionaryEntry.h"
#include "core/Tokenizer.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

// The value codecs of Dictionary: ValueReader, which reads one entry's tokens as a value
// with the messages every Error of a bad value gives, and DictionaryValue<T>, the decode
// and encode of each type get<T>() and set() take. Lookup, editing and writing are in
// Dictionary.cpp.

namespace spindrift {

namespace {

/// Largest uniform list `N{v}` a value may expand to: a typo or hostile count must not
/// allocate gigabytes. Field files (which can be larger) have their own reader.
constexpr long long maxUniformList = 1LL << 26;

}  // namespace

ValueReader::ValueReader(const std::vector<Token>& tokens, SourceLocation where, std::string key)
    : tokens_(tokens), where_(std::move(where)), key_(std::move(key)) {}

void ValueReader::fail(std::string_view what) const {
    std::string found = describeTokens(tokens_);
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
    // Every number a case gives is a finite quantity: an infinite or undefined one only ever
    // ends in an empty result or a blow-up far from the key that caused it.
    fail(t.isWord("inf") || t.isWord("-inf") || t.isWord("nan") ? expected + ", finite"
                                                                 : expected);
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

}  // namespace spindrift
