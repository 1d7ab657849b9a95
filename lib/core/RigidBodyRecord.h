#pragma once

#include "core/Motion.h"
#include "core/Types.h"

#include <filesystem>
#include <map>
#include <string>

namespace spindrift {

/// One dynamic body's state at a written time, as `<time>/uniform/rigidBodies` holds it
/// (one subdictionary per body, by its boundary name): sphSolve writes it and reads it back
/// on restart, sphRender places the body's surface by it. Its frame is the start's:
/// x = position + orientation x0 for the surface and particles x0 of
/// constant/boundary/<name>.
struct RigidBodyRecord {
    double mass = 0;                     ///< kg
    Vec3d centreOfMass = Vec3d::Zero();  ///< m
    Vec3d position = Vec3d::Zero();      ///< m, the start frame's origin
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< (w x y z) in the file
    Vec3d velocity = Vec3d::Zero();         ///< of the centre of mass, m/s
    Vec3d angularVelocity = Vec3d::Zero();  ///< rad/s, world frame
    Vec3d fluidForce = Vec3d::Zero();       ///< N, the fluid's, last step
    Vec3d fluidTorque = Vec3d::Zero();      ///< N m about the centre

    /// The pose of the body's start frame (velocities of its material at `position`).
    RigidPose pose() const;

    /// Every body of `file`; errors name the file, line and key.
    static std::map<std::string, RigidBodyRecord> read(const std::filesystem::path& file);
    static void write(const std::filesystem::path& file,
                      const std::map<std::string, RigidBodyRecord>& bodies);
};

}  // namespace spindrift
