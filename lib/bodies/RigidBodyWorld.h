#pragma once

#include "core/Motion.h"
#include "core/SolidProperties.h"
#include "core/Types.h"

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

namespace spindrift::bodies {

/// Where a dynamic body is and how it moves, about its centre of mass.
struct BodyState {
    Vec3d centre = Vec3d::Zero();  ///< centre of mass, m
    /// The body's turn since the start (the world frame then): x - centre =
    /// orientation (x0 - centre0).
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
    Vec3d velocity = Vec3d::Zero();         ///< of the centre, m/s
    Vec3d angularVelocity = Vec3d::Zero();  ///< rad/s, world frame
};

/// The rigid bodies of a case and their contacts with each other and with the static walls,
/// integrated by Bullet (Debian libbullet-dev): each body a convex hull of its surface with
/// its mass, centre and inertia, each wall a static triangle mesh. The fluid's forces come
/// in through applyLoad() before each step; gravity is the world's.
///
/// Collision margins are a small fraction of the particle spacing (Bullet's default 4 cm
/// would hold a body off the floor by more than a fluid layer).
class RigidBodyWorld {
public:
    /// `margin`: the contact margin, m.
    RigidBodyWorld(const Vec3d& gravity, double margin);
    ~RigidBodyWorld();
    RigidBodyWorld(const RigidBodyWorld&) = delete;
    RigidBodyWorld& operator=(const RigidBodyWorld&) = delete;

    /// A dynamic body of `mass` (kg) whose unit-density solid is `solid` (m^5 inertia),
    /// with the convex hull of `hull` (its surface vertices, world frame at the start) as
    /// its collision shape, starting at rest in its start pose; returns its index. A
    /// non-zero `planeNormal` (a coordinate axis) keeps it moving in its start plane and
    /// turning about the normal only.
    std::size_t addBody(double mass,
                        const SolidProperties& solid,
                        const std::vector<Vec3f>& hull,
                        const Vec3d& planeNormal = Vec3d::Zero());
    /// A static wall: a triangle mesh (world frame).
    void addStatic(const std::vector<Vec3f>& vertices,
                   const std::vector<std::array<int, 3>>& triangles);
    /// A wall with a prescribed motion (a paddle, a hull): a triangle mesh in its body
    /// frame that the bodies collide with where setWallPose() puts it; returns its index.
    std::size_t addMovingWall(const std::vector<Vec3f>& vertices,
                              const std::vector<std::array<int, 3>>& triangles);
    /// Where a moving wall is at the end of the next step (Bullet takes its contact
    /// velocity from the change of pose over the step); `jump`: there at once, at rest
    /// (its start).
    void setWallPose(std::size_t wall, const RigidPose& pose, bool jump = false);

    std::size_t size() const;
    double mass(std::size_t body) const;
    BodyState state(std::size_t body) const;
    void setState(std::size_t body, const BodyState& state);
    /// The body's pose as a wall motion: x = position + orientation x0 for its start
    /// positions x0, velocities of its material.
    RigidPose pose(std::size_t body) const;

    /// Force (N) and torque about the centre (N m) that act on the body during the next
    /// step besides gravity and contacts.
    void applyLoad(std::size_t body, const Vec3d& force, const Vec3d& torque);
    /// Advances every body by dt (s), contacts resolved by Bullet's sequential impulses.
    void step(double dt);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace spindrift::bodies
