#pragma once

#include "core/Types.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <vector>

namespace spindrift {
class Dictionary;
}

namespace spindrift {

/// The volume, centre and inertia of a solid of unit density (a rigid body's, times its
/// density). ofSurface(): of the solid a closed triangle surface bounds, the exact
/// integrals over the tetrahedra each triangle makes with the origin (the divergence
/// theorem), so a mesh of either orientation gives the same solid.
struct SolidProperties {
    double volume = 0;             ///< m^3
    Vec3d centre = Vec3d::Zero();  ///< m
    Eigen::Matrix3d inertia =
        Eigen::Matrix3d::Zero();  ///< about the centre, m^5 (x density: kg m^2)

    static SolidProperties ofSurface(const std::vector<Vec3f>& vertices,
                                     const std::vector<std::array<int, 3>>& triangles);
    /// As sphSample records a rigid body's solid in constant/particleProperties:
    /// `volume`, `centreOfMass`, `inertia` (9 numbers, row-major, unit density).
    void write(Dictionary& d) const;
    static SolidProperties read(const Dictionary& d);
};

}  // namespace spindrift
