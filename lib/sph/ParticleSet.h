#pragma once

#include "core/Types.h"
#include "sph/VectorField.h"

#include <cstddef>
#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace spindrift::sph {

/// What a named per-particle attribute holds; the names match the field file classes
/// (`scalarField`, `vectorField`, `labelField`).
enum class AttributeKind { scalar, vector, label };

/// One set of particles (the fluid, or one boundary) as structure-of-arrays attributes
/// registered by name, so that a model adds its own fields (`addScalar("kappa")`) and they
/// are reordered with the particles and written to time folders with the rest.
///
/// Every set has `positions` (m, a VectorField). Attributes are `size()` long, in SI units;
/// names follow OpenFOAM (`U`, `rho`, `p`, `id`, `phase`, ...). References returned by the
/// accessors stay valid until the attribute is removed (adding others does not move them),
/// but `resize` may reallocate the arrays themselves: take `.data()` after resizing.
///
/// Look attributes up once per loop, not per particle: `auto& rho = set.scalar("rho");`.
class ParticleSet {
public:
    enum class Kind { fluid, boundary };

    /// `name`: the folder the set is written to (`fluid`, or a boundary's name).
    explicit ParticleSet(std::string name = "fluid", Kind kind = Kind::fluid);

    /// Copies are deep (every attribute); moves keep the arrays.
    ParticleSet(const ParticleSet& other);
    ParticleSet& operator=(const ParticleSet& other);
    ParticleSet(ParticleSet&&) noexcept = default;
    ParticleSet& operator=(ParticleSet&&) noexcept = default;
    ~ParticleSet() = default;

    const std::string& name() const { return name_; }
    Kind kind() const { return kind_; }

    std::size_t size() const { return positions().size(); }
    bool empty() const { return size() == 0; }
    /// Resizes every attribute; new particles take each attribute's initial value.
    void resize(std::size_t n);

    VectorField& positions() { return std::get<VectorField>(attributes_.front()->data); }
    const VectorField& positions() const {
        return std::get<VectorField>(attributes_.front()->data);
    }

    /// Registers an attribute filled with `initial`, or returns the existing one of that
    /// name (an existing attribute of another kind is an Error). `write`: whether the field
    /// goes to time folders (false for scratch data such as predicted densities).
    std::vector<Real>& addScalar(const std::string& name, Real initial = 0, bool write = true);
    VectorField& addVector(const std::string& name,
                           const Vec3& initial = Vec3::Zero(),
                           bool write = true);
    std::vector<Index>& addLabel(const std::string& name, Index initial = 0, bool write = true);

    bool has(const std::string& name) const { return find(name) != nullptr; }
    /// Throws Error when absent.
    AttributeKind kindOf(const std::string& name) const;
    /// The attribute `name`; an Error naming the set and the attributes it has when absent
    /// or of another kind.
    std::vector<Real>& scalar(const std::string& name);
    const std::vector<Real>& scalar(const std::string& name) const;
    VectorField& vector(const std::string& name);
    const VectorField& vector(const std::string& name) const;
    std::vector<Index>& label(const std::string& name);
    const std::vector<Index>& label(const std::string& name) const;

    /// Attribute names in registration order, `positions` first.
    std::vector<std::string> attributeNames() const;
    /// Whether `name` is written to time folders.
    bool written(const std::string& name) const;
    void setWritten(const std::string& name, bool write);
    /// Removes an attribute (not `positions`); absent names are ignored.
    void remove(const std::string& name);

    /// Reorders every attribute so that new[i] = old[permutation[i]]; `permutation` must
    /// hold each of 0 .. size()-1 exactly once (an Error otherwise). Used by the Z-order
    /// sort, which keeps neighbours close in memory.
    void reorder(const std::vector<Index>& permutation);

    /// Keeps only the particles `indices` (strictly increasing, each below size(); an Error
    /// otherwise), in that order, in every attribute: particles that leave the set.
    void keep(const std::vector<Index>& indices);

    /// Appends all particles of `other`, which must have the same attributes (names and kinds).
    void append(const ParticleSet& other);

private:
    struct Attribute {
        std::string name;
        AttributeKind kind;
        bool write;
        Real scalarInitial = 0;
        Vec3 vectorInitial = Vec3::Zero();
        Index labelInitial = 0;
        std::variant<std::vector<Real>, VectorField, std::vector<Index>> data;
    };

    Attribute* find(const std::string& name);
    const Attribute* find(const std::string& name) const;
    const Attribute& get(const std::string& name, AttributeKind kind) const;
    Attribute& add(const std::string& name, AttributeKind kind, bool write);

    std::string name_;
    Kind kind_;
    // unique_ptr: references handed out stay valid when attributes are added.
    std::vector<std::unique_ptr<Attribute>> attributes_;
};

}  // namespace spindrift::sph
