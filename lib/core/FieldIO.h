#pragma once

#include "core/Error.h"
#include "core/PositionLimit.h"
#include "core/Types.h"

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

namespace spindrift {

/// The FoamFile `class` of a particle field: scalarField, vectorField or labelField.
enum class FieldType { scalar, vector, label };
/// The FoamFile `format` of a field file (controlDict `writeFormat`).
enum class FieldFormat { ascii, binary };

/// "scalarField", "vectorField", "labelField".
const char* fieldClassName(FieldType type);
/// "ascii", "binary".
const char* fieldFormatName(FieldFormat format);

/// One particle field in memory: a name and one value per particle, held in the precision it
/// was made or read in (float or double for scalar and vector fields, 32-bit labels), so that
/// a converter (sphToVTK) keeps a double file double. Vector components are interleaved:
/// `x0 y0 z0 x1 y1 z1 ...`.
///
/// ```cpp
/// Field u = Field::vectors("U", velocities);        // std::vector<Vec3>
/// Field rho = Field::scalars("rho", densities);      // std::vector<Real>
/// Field id = Field::labels("id", ids);               // std::vector<Index>
/// std::vector<Vec3> back = u.asVectors<Real>();      // converted copy
/// ```
class Field {
public:
    using Storage =
        std::variant<std::vector<float>, std::vector<double>, std::vector<std::int32_t>>;

    /// An empty scalar field without a name.
    Field() = default;
    /// Takes `data` as it is; throws Error when `type` and `data` disagree (a label field
    /// needs int32 data, a vector field a multiple of 3 values).
    Field(std::string name, FieldType type, Storage data);

    /// T = float or double: one value per particle.
    template <class T>
    requires std::is_floating_point_v<T>
    static Field scalars(std::string name, std::vector<T> values) {
        return Field(std::move(name), FieldType::scalar, Storage(std::move(values)));
    }
    /// T = float or double: 3 interleaved components per particle.
    template <class T>
    requires std::is_floating_point_v<T>
    static Field vectors(std::string name, std::vector<T> xyz) {
        return Field(std::move(name), FieldType::vector, Storage(std::move(xyz)));
    }
    /// One Eigen 3-vector per particle (Vec3, Vec3f, Vec3d).
    template <class T>
    static Field vectors(std::string name, const std::vector<Eigen::Matrix<T, 3, 1>>& v) {
        std::vector<T> xyz(3 * v.size());
        for (std::size_t i = 0; i < v.size(); ++i) {
            xyz[3 * i] = v[i].x();
            xyz[3 * i + 1] = v[i].y();
            xyz[3 * i + 2] = v[i].z();
        }
        return vectors(std::move(name), std::move(xyz));
    }
    static Field labels(std::string name, std::vector<std::int32_t> values) {
        return Field(std::move(name), FieldType::label, Storage(std::move(values)));
    }

    const std::string& name() const { return name_; }
    void setName(std::string name) { name_ = std::move(name); }
    FieldType type() const { return type_; }
    /// Number of particles.
    std::size_t size() const;
    /// 3 for vector fields, else 1.
    int components() const { return type_ == FieldType::vector ? 3 : 1; }
    /// Bytes per component as stored: 4 (float, label) or 8 (double).
    int componentBytes() const;
    bool isDouble() const { return std::holds_alternative<std::vector<double>>(data_); }
    const Storage& storage() const { return data_; }

    /// The stored values without conversion; throws Error unless they are held as T.
    template <class T>
    std::span<const T> data() const {
        if (const auto* v = std::get_if<std::vector<T>>(&data_)) {
            return *v;
        }
        throw Error(name_ + ": the field's values are not held as the type asked for");
    }
    /// The values converted to T: float or double from a scalar or vector field, int32 from
    /// a label field. Throws Error for a label field asked as floating point or the reverse.
    template <class T>
    std::vector<T> values() const {
        return std::visit(
            [&](const auto& v) -> std::vector<T> {
                using S = typename std::decay_t<decltype(v)>::value_type;
                if constexpr (std::is_floating_point_v<T> == std::is_floating_point_v<S>) {
                    return std::vector<T>(v.begin(), v.end());
                } else {
                    throw Error(name_ + ": a " + fieldClassName(type_) + " cannot be read as " +
                                (std::is_floating_point_v<T> ? "real numbers" : "labels"));
                }
            },
            data_);
    }
    /// A vector field's values as Eigen 3-vectors of T; throws Error for other fields.
    template <class T>
    std::vector<Eigen::Matrix<T, 3, 1>> asVectors() const {
        if (type_ != FieldType::vector) {
            throw Error(name_ + ": expected a vectorField, found " + fieldClassName(type_));
        }
        const std::vector<T> xyz = values<T>();
        std::vector<Eigen::Matrix<T, 3, 1>> v(xyz.size() / 3);
        for (std::size_t i = 0; i < v.size(); ++i) {
            v[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
        }
        return v;
    }

private:
    std::string name_;
    FieldType type_ = FieldType::scalar;
    Storage data_ = std::vector<float>{};
};

/// How writeField spells a file.
struct FieldWriteOptions {
    FieldFormat format = FieldFormat::binary;  ///< controlDict writeFormat
    int precision = 6;     ///< significant digits of ascii values (controlDict writePrecision)
    std::string location;  ///< FoamFile `location` ("0.04/fluid"); left out when empty
};

/// The FoamFile header of a field file, and where its body starts.
struct FieldHeader {
    std::string className;               ///< FoamFile `class` as written
    bool isField = false;                ///< className is scalarField, vectorField or labelField
    FieldType type = FieldType::scalar;  ///< valid when isField
    FieldFormat format = FieldFormat::ascii;
    std::string object;            ///< FoamFile `object`, else the file name
    int labelBits = 32;            ///< from `arch`
    int scalarBits = 64;           ///< from `arch`; 64 when an ascii file has no arch
    bool bigEndian = false;        ///< `arch "MSB;..."`
    SourceLocation classLocation;  ///< where `class` was read, for messages
    std::size_t bodyOffset = 0;
    int bodyLine = 1;
};

/// Particle field files, as DESIGN.md and OpenFOAM's `IOField` define them: a FoamFile
/// header (`class scalarField | vectorField | labelField`, `object`, `format ascii |
/// binary`, and `arch "LSB;label=32;scalar=32"`, scalar=64 for double data), then the list
/// body `N ( ... )`. Ascii bodies hold one value per line, vectors as `(x y z)`; uniform
/// lists `N{v}` and uncounted lists `( ... )` are read too. Binary bodies are the raw bytes
/// of the N values between the parentheses, in the byte order `arch` names.
///
/// The reader checks the count against the bytes left in the file before it allocates, so
/// a corrupt or hostile count is an error, not an out-of-memory; every error is one line,
/// `file:line: <field>: expected X, found Y`.
///
/// ```cpp
/// writeField(dir / "U", Field::vectors("U", u), {FieldFormat::binary});
/// std::vector<Vec3> u = readVectorField<Real>(dir / "U");   // float or double files
/// Field any = readField(dir / "rho");                        // in the file's precision
/// ```
/// Writes `field` to `file` (not atomically: write into an AtomicDirectory).
void writeField(const std::filesystem::path& file,
                const Field& field,
                const FieldWriteOptions& options = {});

/// Reads a field file in the precision it was written in.
Field readField(const std::filesystem::path& file);
/// A field object named `positions` is checked as it is read: a non-finite component, or
/// one beyond maxPositionMagnitude (core/PositionLimit.h), is an Error naming the file, the
/// particle and the value.
/// Parses the bytes of a field file; `fileName` is used in messages.
Field parseField(std::string_view bytes, const std::string& fileName);
/// Parses only the header. Throws Error for a missing or malformed FoamFile header, and for
/// a field class with a bad `format` or `arch`; a non-field class is returned with
/// isField false.
FieldHeader parseFieldHeader(std::string_view bytes, const std::string& fileName);

/// A scalarField file as T (float or double), whatever precision it holds.
template <class T = Real>
std::vector<T> readScalarField(const std::filesystem::path& file);
/// A vectorField file as Eigen 3-vectors of T (float or double).
template <class T = Real>
std::vector<Eigen::Matrix<T, 3, 1>> readVectorField(const std::filesystem::path& file);
/// A labelField file.
std::vector<Index> readLabelField(const std::filesystem::path& file);

/// The whole file as bytes; throws Error (`file: cannot open: reason`).
std::string readFileBytes(const std::filesystem::path& file);

/// Uniform lists `N{v}` hold one value whatever N is; this bounds N so that a corrupt one
/// cannot exhaust memory (2^25 = 33.5 million particles, 805 MB as double vectors).
inline constexpr std::int64_t maxUniformFieldSize = std::int64_t{1} << 25;

extern template std::vector<float> readScalarField<float>(const std::filesystem::path&);
extern template std::vector<double> readScalarField<double>(const std::filesystem::path&);
extern template std::vector<Eigen::Matrix<float, 3, 1>> readVectorField<float>(
    const std::filesystem::path&);
extern template std::vector<Eigen::Matrix<double, 3, 1>> readVectorField<double>(
    const std::filesystem::path&);

}  // namespace spindrift
