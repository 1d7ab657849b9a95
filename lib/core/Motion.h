#pragma once

#include "core/Dictionary.h"
#include "core/Types.h"

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace spindrift {

/// Where a rigid body (a moving wall, a paddle) is at time t: x_world = position +
/// orientation x_body, and the velocity of its material at x, v = linearVelocity +
/// angularVelocity x (x - position).
struct RigidPose {
    Vec3d position = Vec3d::Zero();  ///< m
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
    Vec3d linearVelocity = Vec3d::Zero();   ///< m/s
    Vec3d angularVelocity = Vec3d::Zero();  ///< rad/s, world frame

    Vec3d toWorld(const Vec3d& body) const { return position + orientation * body; }
    Vec3d toBody(const Vec3d& world) const { return orientation.conjugate() * (world - position); }
    Vec3d rotate(const Vec3d& body) const { return orientation * body; }
    Vec3d velocityAt(const Vec3d& x) const {
        return linearVelocity + angularVelocity.cross(x - position);
    }
};

/// The prescribed motion of a boundary: `motion { type ...; }` in sphSample's sampleDict,
/// recorded by sphSample in constant/particleProperties, replayed by sphSolve (moving the
/// wall particles) and sphRender (moving the wall meshes). Boundary particles and meshes
/// are stored in the body frame, x_body = pose(0)^-1 x_world:
///
/// | type             | keys                                 | motion                         |
/// |------------------|--------------------------------------|--------------------------------|
/// | none             |                                      | static                         |
/// | constantVelocity | velocity (m/s); origin (m, (0 0 0))  | position = origin + velocity t |
/// | rotation         | origin; axis; omega (rad/s) or rpm   | about the axis through origin  |
/// | table            | values ((t (x y z) (roll pitch yaw))) | linear, slerp; held outside    |
/// | rigidBody        | density (kg/m^3) or mass (kg); velocity, angularVelocity (start); planeNormal (a coordinate axis) | moved by the fluid's forces, gravity and contact (sphSolve); with planeNormal only along its start plane and about the normal, as in a flume section |
///
/// A rigidBody's pose is not a function of time: sphSolve integrates it (its frame at the
/// start is the world's, pose(t) is the start pose) and writes it to
/// `<t>/uniform/rigidBodies`, where sphRender reads it.
///
/// The solver moves the walls to pose(t) at the start of every step, and gives each wall
/// particle the velocity of the body there, which the wall friction and the density
/// prediction of splitting solvers see.
class Motion {
public:
    enum class Type { none, constantVelocity, rotation, table, rigidBody };

    Motion() = default;
    /// Reads `dict` (errors name its entries); unknown keys are left to reportUnused().
    static Motion fromDict(const Dictionary& dict);

    Type type() const { return type_; }
    const char* typeName() const;
    bool moving() const { return type_ != Type::none; }
    /// A body the simulation moves (rigidBody), whose pose() is only its start.
    bool dynamic() const { return type_ == Type::rigidBody; }
    /// rigidBody: the density (kg/m^3; 0 when the mass is given) or the mass (kg; 0 when
    /// the density is given), and the start velocities.
    double density() const { return density_; }
    double mass() const { return mass_; }
    /// rigidBody: the axis its motion is held along and turns about only, (0 0 0) for free.
    const Vec3d& planeNormal() const { return planeNormal_; }
    RigidPose pose(double t) const;

private:
    struct Row {
        double t;
        Vec3d position;
        Eigen::Quaterniond orientation;
    };

    Type type_ = Type::none;
    Vec3d origin_ = Vec3d::Zero();
    Vec3d velocity_ = Vec3d::Zero();
    Vec3d axis_ = Vec3d::UnitZ();
    double omega_ = 0;
    Vec3d angularVelocity_ = Vec3d::Zero();  ///< rigidBody: at the start, rad/s
    double density_ = 0;
    double mass_ = 0;
    Vec3d planeNormal_ = Vec3d::Zero();
    std::vector<Row> table_;
};

}  // namespace spindrift
