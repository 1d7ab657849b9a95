#include "core/FieldIO.h"

#include "core/Dictionary.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <sys/stat.h>
#include <type_traits>
#include <unistd.h>
#include <variant>

namespace spindrift {

namespace fs = std::filesystem;

static_assert(std::endian::native == std::endian::little,
              "binary fields are written in the host's byte order, labelled LSB");
static_assert(sizeof(Vec3) == 3 * sizeof(Real), "Vec3 must be three packed Reals");

const char* fieldClassName(FieldType type) {
    switch (type) {
        case FieldType::scalar:
            return "scalarField";
        case FieldType::vector:
            return "vectorField";
        case FieldType::label:
            return "labelField";
    }
    return "?";
}

const char* fieldFormatName(FieldFormat format) {
    return format == FieldFormat::binary ? "binary" : "ascii";
}

Field::Field(std::string name, FieldType type, Storage data)
    : name_(std::move(name)), type_(type), data_(std::move(data)) {
    const bool isLabel = std::holds_alternative<std::vector<std::int32_t>>(data_);
    if (isLabel != (type_ == FieldType::label)) {
        throw Error(name_ + ": a " + fieldClassName(type_) +
                    (isLabel ? " cannot hold labels" : " holds labels, not real numbers"));
    }
    const std::size_t n = std::visit([](const auto& v) { return v.size(); }, data_);
    if (type_ == FieldType::vector && n % 3 != 0) {
        throw Error(name_ + ": a vectorField needs 3 components per particle, found " +
                    std::to_string(n) + " values");
    }
}

std::size_t Field::size() const {
    const std::size_t n = std::visit([](const auto& v) { return v.size(); }, data_);
    return n / static_cast<std::size_t>(components());
}

int Field::componentBytes() const {
    return isDouble() ? 8 : 4;
}

namespace {

// A cursor over the body of a field file that knows its line, for messages.
class Scanner {
public:
    Scanner(std::string_view bytes, const FieldHeader& header, std::string file, std::string key)
        : p_(bytes.data() + std::min(header.bodyOffset, bytes.size()))
        , end_(bytes.data() + bytes.size())
        , line_(header.bodyLine)
        , file_(std::move(file))
        , key_(std::move(key)) {}

    // Whitespace and `//`, `/* */` comments, as in the dictionary language.
    void skipSpace() {
        while (p_ < end_) {
            const char c = *p_;
            if (c == '\n') {
                ++line_;
                ++p_;
            } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
                ++p_;
            } else if (c == '/' && p_ + 1 < end_ && p_[1] == '/') {
                while (p_ < end_ && *p_ != '\n') {
                    ++p_;
                }
            } else if (c == '/' && p_ + 1 < end_ && p_[1] == '*') {
                const int startLine = line_;
                p_ += 2;
                while (p_ + 1 < end_ && !(p_[0] == '*' && p_[1] == '/')) {
                    line_ += *p_ == '\n' ? 1 : 0;
                    ++p_;
                }
                if (p_ + 1 >= end_) {
                    line_ = startLine;
                    fail("unterminated /* comment");
                }
                p_ += 2;
            } else {
                return;
            }
        }
    }

    bool atEnd() const { return p_ >= end_; }
    char peek() const { return p_ < end_ ? *p_ : '\0'; }
    bool take(char c) {
        if (p_ < end_ && *p_ == c) {
            ++p_;
            return true;
        }
        return false;
    }
    std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
    const char* position() const { return p_; }
    void advance(std::size_t n) { p_ += n; }
    const char* end() const { return end_; }
    int line() const { return line_; }
    void setLine(int line) { line_ = line; }

    // What stands at the cursor, for "found ..." in messages.
    std::string found() const {
        if (p_ >= end_) {
            return "the end of the file";
        }
        const unsigned char c = static_cast<unsigned char>(*p_);
        if (c < 32 || c > 126) {
            char text[32];
            std::snprintf(text, sizeof text, "byte 0x%02x", c);
            return text;
        }
        const char* q = p_;
        while (q < end_ && q - p_ < 24 && *q > ' ' && *q < 127) {
            ++q;
            if (q - p_ == 1 && std::strchr("(){}", *p_)) {
                break;  // a lone bracket is its own token
            }
        }
        return "'" + std::string(p_, q) + "'";
    }

    [[noreturn]] void fail(const std::string& message) const {
        throw Error::at(SourceLocation{file_, line_}, key_, message);
    }
    [[noreturn]] void expected(const std::string& what) const {
        fail("expected " + what + ", found " + found());
    }

private:
    const char* p_;
    const char* end_;
    int line_;
    std::string file_;
    std::string key_;
};

bool endsNumber(char c) {
    return c == '\0' || c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v' ||
           c == '(' || c == ')' || c == '{' || c == '}' || c == '/';
}

std::string ordinal(std::int64_t i, std::int64_t n) {
    std::string s = std::to_string(i + 1);
    if (n >= 0) {
        s += " of ";
        s += std::to_string(n);
    }
    return s;
}

// One ascii number into T (float, double, int32 or int64).
template <class T>
T readNumber(Scanner& in, const char* what, std::int64_t i, std::int64_t n) {
    in.skipSpace();
    T value{};
    const char* first = in.position();
    const char* last = in.end();
    // from_chars does not take the '+' that C's strtod and OpenFOAM accept.
    if (first < last && *first == '+') {
        ++first;
    }
    const auto [stop, ec] = std::from_chars(first, last, value);
    const char next = stop < last ? *stop : '\0';
    if (ec == std::errc::result_out_of_range) {
        in.fail(std::string(what) + " " + ordinal(i, n) + " is out of range for " +
                (std::is_integral_v<T> ? "a 32-bit label"
                 : sizeof(T) == 4      ? "float"
                                       : "double"));
    }
    if (ec != std::errc{} || !endsNumber(next)) {
        in.expected(std::string(std::is_integral_v<T> ? "an integer" : "a number") + " for " +
                    what + " " + ordinal(i, n));
    }
    in.advance(static_cast<std::size_t>(stop - in.position()));
    return value;
}

// One ascii element (1 or 3 components) appended to `out`.
template <class T>
void readAsciiElement(
    Scanner& in, std::vector<T>& out, int components, std::int64_t i, std::int64_t n) {
    if (components == 1) {
        out.push_back(readNumber<T>(in, "value", i, n));
        return;
    }
    in.skipSpace();
    if (!in.take('(')) {
        in.expected("'(' starting vector " + ordinal(i, n));
    }
    for (int c = 0; c < 3; ++c) {
        out.push_back(readNumber<T>(in, "a component of vector", i, n));
    }
    in.skipSpace();
    if (!in.take(')')) {
        in.expected("')' closing vector " + ordinal(i, n) + " (3 components)");
    }
}

// Reads the element count N; returns -1 when the list starts with '(' and has none.
std::int64_t readCount(Scanner& in, bool binary) {
    in.skipSpace();
    const char c = in.peek();
    if (c == '(' && !binary) {
        return -1;
    }
    if (c < '0' || c > '9') {
        in.expected(binary ? "the element count N of the list 'N (...)'"
                           : "the element count N or '(' starting the list");
    }
    std::int64_t n = 0;
    const char* first = in.position();
    const auto [stop, ec] = std::from_chars(first, in.end(), n);
    const std::string spelt(first, stop);
    if (ec == std::errc::result_out_of_range || n > std::numeric_limits<Index>::max()) {
        in.fail("count " + spelt + " is out of range (at most " +
                std::to_string(std::numeric_limits<Index>::max()) + " particles)");
    }
    const char next = stop < in.end() ? *stop : '\0';
    if (!endsNumber(next) || next == '/' || next == ')' || next == '\0') {
        in.expected("the element count N of the list");
    }
    in.advance(static_cast<std::size_t>(stop - first));
    return n;
}

void expectEnd(Scanner& in) {
    in.skipSpace();
    if (!in.atEnd()) {
        in.fail("unexpected " + in.found() + " after the end of the list");
    }
}

// Ascii body into a vector of T (float, double or int32).
template <class T>
std::vector<T> readAsciiBody(Scanner& in, int components) {
    std::vector<T> values;
    const std::int64_t n = readCount(in, false);
    in.skipSpace();
    const int openLine = in.line();
    if (n >= 0 && in.take('{')) {
        if (n > maxUniformFieldSize) {
            in.fail("uniform list count " + std::to_string(n) + " exceeds the limit of " +
                    std::to_string(maxUniformFieldSize) + " particles");
        }
        readAsciiElement(in, values, components, 0, 1);
        in.skipSpace();
        if (!in.take('}')) {
            in.expected("'}' closing the uniform list 'N{value}'");
        }
        const std::vector<T> one = values;
        values.resize(static_cast<std::size_t>(n) * static_cast<std::size_t>(components));
        for (std::size_t i = 0; i < values.size(); i += one.size()) {
            std::copy(one.begin(), one.end(), values.begin() + static_cast<std::ptrdiff_t>(i));
        }
    } else {
        if (!in.take('(')) {
            in.expected(n >= 0 ? "'(' or '{' after the count " + std::to_string(n)
                               : std::string("'(' starting the list"));
        }
        if (n >= 0) {
            // Each scalar needs a digit and a separator, each vector `(0 0 0)` and one: a
            // count the remaining bytes cannot hold is refused before anything is allocated.
            const std::size_t minBytes = components == 1 ? 2 : 8;
            if (static_cast<std::size_t>(n) > (in.remaining() + 1) / minBytes) {
                in.setLine(openLine);
                in.fail("count " + std::to_string(n) + " needs at least " +
                        std::to_string(static_cast<std::size_t>(n) * minBytes) +
                        " bytes of ascii data, but only " + std::to_string(in.remaining()) +
                        " are left in the file (truncated, or a wrong count)");
            }
            values.reserve(static_cast<std::size_t>(n) * components);
            for (std::int64_t i = 0; i < n; ++i) {
                in.skipSpace();
                if (in.peek() == ')') {
                    in.fail("the list ends after " + std::to_string(i) + " of its " +
                            std::to_string(n) + " values");
                }
                readAsciiElement(in, values, components, i, n);
            }
            in.skipSpace();
            if (!in.take(')')) {
                in.expected("')' closing the list of " + std::to_string(n) +
                            " values (more values than the count?)");
            }
        } else {
            for (std::int64_t i = 0;; ++i) {
                in.skipSpace();
                if (in.take(')')) {
                    break;
                }
                if (in.atEnd()) {
                    in.setLine(openLine);
                    in.fail("the list '(' has no closing ')'");
                }
                if (i >= std::numeric_limits<Index>::max()) {
                    in.fail("more than " + std::to_string(std::numeric_limits<Index>::max()) +
                            " values");
                }
                readAsciiElement(in, values, components, i, -1);
            }
        }
    }
    expectEnd(in);
    return values;
}

template <class T>
void swapBytes(std::vector<T>& v) {
    for (T& x : v) {
        unsigned char* b = reinterpret_cast<unsigned char*>(&x);
        for (std::size_t i = 0; i < sizeof(T) / 2; ++i) {
            std::swap(b[i], b[sizeof(T) - 1 - i]);
        }
    }
}

// Binary body: File is the type of the values in the file (float, double, int32, int64).
template <class File>
std::vector<File> readBinaryBody(Scanner& in, int components, bool bigEndian) {
    const std::int64_t n = readCount(in, true);
    in.skipSpace();
    const int openLine = in.line();
    if (in.peek() == '{') {
        in.fail("uniform lists 'N{...}' are not read in binary fields; write the N values");
    }
    if (!in.take('(')) {
        in.expected("'(' after the count " + std::to_string(n));
    }
    const std::size_t count = static_cast<std::size_t>(n) * static_cast<std::size_t>(components);
    const std::size_t bytes = count * sizeof(File);
    if (bytes + 1 > in.remaining()) {
        in.setLine(openLine);
        in.fail("count " + std::to_string(n) + " needs " + std::to_string(bytes) +
                " bytes of binary data and a ')', but only " + std::to_string(in.remaining()) +
                " bytes are left in the file (truncated, or a wrong count or arch)");
    }
    std::vector<File> values(count);
    if (bytes > 0) {
        std::memcpy(values.data(), in.position(), bytes);
    }
    in.advance(bytes);
    if (!in.take(')')) {
        in.setLine(openLine);
        in.fail("expected ')' after the " + std::to_string(bytes) +
                " bytes of binary data of the list that starts here, found " + in.found() +
                " (a wrong count or arch?)");
    }
    if (bigEndian) {
        swapBytes(values);
    }
    // Binary data carries no newlines of its own that count as lines for the reader.
    expectEnd(in);
    return values;
}

std::string fileNameOf(const std::string& fileName) {
    return fs::path(fileName).filename().string();
}

}  // namespace

FieldHeader parseFieldHeader(std::string_view bytes, const std::string& fileName) {
    const FoamHeader foam = parseFoamHeader(bytes, fileName);
    const Dictionary& d = foam.dict;
    FieldHeader h;
    h.bodyOffset = foam.bodyOffset;
    h.bodyLine = foam.bodyLine;
    h.classLocation = d.location("class");
    if (!d.found("class")) {
        throw Error::at(d.location(), "FoamFile/class",
                        "missing; expected scalarField, vectorField or labelField");
    }
    h.className = d.get<std::string>("class");
    h.object = d.found("object") ? d.get<std::string>("object") : fileNameOf(fileName);
    if (h.className == "scalarField") {
        h.type = FieldType::scalar;
    } else if (h.className == "vectorField") {
        h.type = FieldType::vector;
    } else if (h.className == "labelField") {
        h.type = FieldType::label;
    } else {
        d.markUsed();
        return h;
    }
    h.isField = true;

    if (!d.found("format")) {
        throw Error::at(d.location(), "FoamFile/format", "missing; expected ascii or binary");
    }
    const std::string format = d.get<std::string>("format");
    if (format == "ascii") {
        h.format = FieldFormat::ascii;
    } else if (format == "binary") {
        h.format = FieldFormat::binary;
    } else {
        throw Error::at(d.location("format"), "FoamFile/format",
                        "expected ascii or binary, found '" + format + "'");
    }

    if (!d.found("arch")) {
        if (h.format == FieldFormat::binary) {
            throw Error::at(d.location(), "FoamFile/arch",
                            "missing; a binary field needs its byte order and sizes, e.g. "
                            "arch \"LSB;label=32;scalar=32\";");
        }
        d.markUsed();
        return h;
    }
    const std::string arch = d.get<std::string>("arch");
    const SourceLocation archAt = d.location("arch");
    std::size_t pos = 0;
    bool order = false;
    while (pos <= arch.size()) {
        std::size_t semi = arch.find(';', pos);
        if (semi == std::string::npos) {
            semi = arch.size();
        }
        const std::string part = arch.substr(pos, semi - pos);
        pos = semi + 1;
        if (part.empty()) {
            continue;
        }
        if (part == "LSB" || part == "MSB") {
            h.bigEndian = part == "MSB";
            order = true;
        } else if (part == "label=32" || part == "label=64") {
            h.labelBits = part == "label=64" ? 64 : 32;
        } else if (part == "scalar=32" || part == "scalar=64") {
            h.scalarBits = part == "scalar=64" ? 64 : 32;
        } else {
            throw Error::at(archAt, "FoamFile/arch",
                            "expected LSB or MSB, label=32|64 and scalar=32|64 separated by "
                            "';', found '" +
                                part + "' in \"" + arch + "\"");
        }
    }
    if (!order && h.format == FieldFormat::binary) {
        throw Error::at(archAt, "FoamFile/arch",
                        "the byte order (LSB or MSB) is missing from \"" + arch + "\"");
    }
    d.markUsed();
    return h;
}

namespace {

// Positions reach libraries that assert or allocate by extent (Embree, OpenVDB, the grids):
// every application refuses a non-finite or absurd one where it is read, naming the file,
// the particle and the value.
void checkPositions(const Field& field, const std::string& fileName) {
    std::visit(
        [&](const auto& v) {
            using T = typename std::decay_t<decltype(v)>::value_type;
            if constexpr (std::is_floating_point_v<T>) {
                for (std::size_t k = 0; k < v.size(); ++k) {
                    if (!admissibleCoordinate(v[k])) {
                        std::ostringstream m;
                        m << fileName << ": particle " << k / 3 << ": position component "
                          << "xyz"[k % 3] << " = " << v[k] << ": expected a finite coordinate "
                          << "of at most " << maxPositionMagnitude << " m in magnitude";
                        throw Error(m.str());
                    }
                }
            }
        },
        field.storage());
}

Field parseBody(std::string_view bytes, const FieldHeader& h, const std::string& fileName) {
    Scanner in(bytes, h, fileName, h.object);
    const int components = h.type == FieldType::vector ? 3 : 1;
    Field::Storage data;
    if (h.format == FieldFormat::ascii) {
        if (h.type == FieldType::label) {
            data = readAsciiBody<std::int32_t>(in, 1);
        } else if (h.scalarBits == 32) {
            data = readAsciiBody<float>(in, components);
        } else {
            data = readAsciiBody<double>(in, components);
        }
    } else if (h.type == FieldType::label) {
        if (h.labelBits == 32) {
            data = readBinaryBody<std::int32_t>(in, 1, h.bigEndian);
        } else {
            const std::vector<std::int64_t> wide = readBinaryBody<std::int64_t>(in, 1, h.bigEndian);
            std::vector<std::int32_t> labels(wide.size());
            for (std::size_t i = 0; i < wide.size(); ++i) {
                if (wide[i] < std::numeric_limits<std::int32_t>::min() ||
                    wide[i] > std::numeric_limits<std::int32_t>::max()) {
                    in.fail("label " + std::to_string(wide[i]) + " (value " +
                            std::to_string(i + 1) + ") does not fit in 32 bits");
                }
                labels[i] = static_cast<std::int32_t>(wide[i]);
            }
            data = std::move(labels);
        }
    } else if (h.scalarBits == 32) {
        data = readBinaryBody<float>(in, components, h.bigEndian);
    } else {
        data = readBinaryBody<double>(in, components, h.bigEndian);
    }
    Field field(h.object, h.type, std::move(data));
    if (h.object == "positions" && h.type == FieldType::vector) {
        checkPositions(field, fileName);
    }
    return field;
}

FieldHeader requireField(const FieldHeader& h,
                         const std::string& fileName,
                         std::optional<FieldType> expected) {
    if (!h.isField || (expected && h.type != *expected)) {
        SourceLocation at = h.classLocation;
        if (at.file.empty()) {
            at.file = fileName;
        }
        const std::string want = expected ? std::string(fieldClassName(*expected))
                                          : "scalarField, vectorField or labelField";
        throw Error::at(at, "FoamFile/class", "expected " + want + ", found '" + h.className + "'");
    }
    return h;
}

Field readExpecting(const fs::path& file, std::optional<FieldType> expected) {
    const std::string bytes = readFileBytes(file);
    const std::string name = file.string();
    const FieldHeader h = requireField(parseFieldHeader(bytes, name), name, expected);
    return parseBody(bytes, h, name);
}

}  // namespace

Field parseField(std::string_view bytes, const std::string& fileName) {
    const FieldHeader h = requireField(parseFieldHeader(bytes, fileName), fileName, {});
    return parseBody(bytes, h, fileName);
}

Field readField(const fs::path& file) {
    return readExpecting(file, std::nullopt);
}

template <class T>
std::vector<T> readScalarField(const fs::path& file) {
    return readExpecting(file, FieldType::scalar).values<T>();
}

template <class T>
std::vector<Eigen::Matrix<T, 3, 1>> readVectorField(const fs::path& file) {
    return readExpecting(file, FieldType::vector).asVectors<T>();
}

std::vector<Index> readLabelField(const fs::path& file) {
    return readExpecting(file, FieldType::label).values<Index>();
}

template std::vector<float> readScalarField<float>(const fs::path&);
template std::vector<double> readScalarField<double>(const fs::path&);
template std::vector<Eigen::Matrix<float, 3, 1>> readVectorField<float>(const fs::path&);
template std::vector<Eigen::Matrix<double, 3, 1>> readVectorField<double>(const fs::path&);

std::string readFileBytes(const fs::path& file) {
    const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        throw Error(file.string() + ": cannot open: " + std::strerror(errno));
    }
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        ::close(fd);
        throw Error(file.string() + ": cannot read: not a regular file");
    }
    std::string bytes(static_cast<std::size_t>(st.st_size), '\0');
    std::size_t got = 0;
    while (got < bytes.size()) {
        const ssize_t r = ::read(fd, bytes.data() + got, bytes.size() - got);
        if (r < 0 && errno == EINTR) {
            continue;
        }
        if (r <= 0) {
            const int err = errno;
            ::close(fd);
            throw Error(file.string() + ": cannot read: " +
                        (r == 0 ? std::string("the file shrank while being read")
                                : std::string(std::strerror(err))));
        }
        got += static_cast<std::size_t>(r);
    }
    ::close(fd);
    return bytes;
}

namespace {

std::string headerText(const Field& field, const FieldWriteOptions& options) {
    std::string h = "FoamFile\n{\n";
    auto entry = [&](const char* key, const std::string& value) {
        std::string k = "    ";
        k += key;
        k.resize(16, ' ');
        h += k;
        h += value;
        h += ";\n";
    };
    entry("version", "2.0");
    entry("format", fieldFormatName(options.format));
    entry("arch", std::string("\"LSB;label=32;scalar=") + (field.isDouble() ? "64" : "32") + "\"");
    entry("class", fieldClassName(field.type()));
    if (!options.location.empty()) {
        entry("location", "\"" + options.location + "\"");
    }
    entry("object", field.name());
    h += "}\n\n";
    return h;
}

template <class T>
void appendNumber(std::string& out, T value, int precision) {
    char buffer[64];
    std::to_chars_result r;
    if constexpr (std::is_integral_v<T>) {
        r = std::to_chars(buffer, buffer + sizeof buffer, value);
    } else {
        r = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general,
                          precision);
    }
    out.append(buffer, r.ptr);
}

template <class T>
std::string asciiBody(const std::vector<T>& v, int components, int precision) {
    std::string out;
    out.reserve(v.size() * (components == 3 ? 8 : 4) + 64);
    const std::size_t n = v.size() / static_cast<std::size_t>(components);
    out += std::to_string(n);
    out += "\n(\n";
    for (std::size_t i = 0; i < n; ++i) {
        if (components == 1) {
            appendNumber(out, v[i], precision);
        } else {
            out += '(';
            for (int c = 0; c < 3; ++c) {
                if (c > 0) {
                    out += ' ';
                }
                appendNumber(out, v[3 * i + static_cast<std::size_t>(c)], precision);
            }
            out += ')';
        }
        out += '\n';
    }
    out += ")\n";
    return out;
}

}  // namespace

void writeField(const fs::path& file, const Field& field, const FieldWriteOptions& options) {
    if (options.precision < 1 || options.precision > 30) {
        throw Error(file.string() + ": writePrecision: expected 1 to 30, found " +
                    std::to_string(options.precision));
    }
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    if (!out) {
        throw Error(file.string() + ": cannot write: " + std::strerror(errno));
    }
    out << headerText(field, options);
    std::visit(
        [&](const auto& v) {
            if (options.format == FieldFormat::ascii) {
                out << asciiBody(v, field.components(), options.precision);
            } else {
                out << field.size() << "\n(";
                out.write(reinterpret_cast<const char*>(v.data()),
                          static_cast<std::streamsize>(v.size() * sizeof(v[0])));
                out << ")\n";
            }
        },
        field.storage());
    out.close();
    if (!out) {
        throw Error(file.string() + ": writing failed (disk full?): " + std::strerror(errno));
    }
}

}  // namespace spindrift
