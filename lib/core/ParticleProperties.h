#pragma once

#include "core/Dictionary.h"
#include "core/Motion.h"
#include "core/SolidProperties.h"

#include <map>
#include <optional>
#include <string>

namespace spindrift {

/// `constant/particleProperties`, sphSample's record of how it sampled the case, as the
/// other applications use it: the spacing and the particle volume, and each boundary's motion
/// (sphSolve moves the walls with it, sphRender their meshes). This is the one reader of that
/// file: Case::particleProperties() for every application. The record's other keys (counts,
/// volumes, the lattice) are for people and are not checked.
///
/// ```
/// particleSpacing 0.05;                 // m, > 0 (required)
/// particleVolume  0.000125;             // m^3, > 0 (default spacing^3)
/// boundaries { paddle { motion { type table; ... } } crate { motion { type rigidBody;
///     density 500; } solid { volume 0.001; centreOfMass (..); inertia (..); } } }
/// ```
class ParticleProperties {
public:
    explicit ParticleProperties(const Dictionary& d);

    /// The fluid particles' spacing, m.
    double spacing() const { return spacing_; }
    /// The fluid particles' volume, m^3.
    double volume() const { return volume_; }
    /// The motion of boundary `name` (static when it has none or is not listed).
    Motion motion(const std::string& name) const;
    /// A rigid body's solid of unit density as sphSample integrated it from its shape
    /// (`boundaries/<name>/solid`), when recorded.
    std::optional<SolidProperties> solid(const std::string& name) const;

private:
    std::map<std::string, SolidProperties> solids_;
    std::map<std::string, Motion> motions_;  ///< the listed boundaries' with a motion type
    double spacing_;
    double volume_;
};

}  // namespace spindrift
