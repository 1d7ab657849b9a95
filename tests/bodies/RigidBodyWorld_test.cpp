#include "bodies/RigidBodyWorld.h"

#include "common/BoxSurface.h"
#include "core/SolidProperties.h"

#include <gtest/gtest.h>

#include <array>
#include <vector>

namespace spindrift::bodies {
namespace {

using Mesh = spindrift::test::BoxSurface;

const Vec3d g(0, -9.81, 0);

TEST(RigidBodyWorld, FreeFallFollowsGravity) {
    // Bullet's semi-implicit Euler: after n steps of dt, y = y0 - g dt^2 n (n + 1) / 2.
    RigidBodyWorld world(g, 1e-4);
    const Mesh crate({0, 1, 0}, {0.1f, 1.1f, 0.1f});
    const auto body = world.addBody(
        0.5, SolidProperties::ofSurface(crate.vertices, crate.triangles), crate.vertices);
    const double dt = 1e-3;
    const int n = 200;
    for (int k = 0; k < n; ++k) {
        world.step(dt);
    }
    const BodyState s = world.state(body);
    // Single-precision Bullet: measured 4.3e-6 m/s and 4.4e-7 m off after 200 steps.
    EXPECT_NEAR(s.velocity.y(), -9.81 * n * dt, 1e-4);
    EXPECT_NEAR(s.centre.y(), 1.05 - 9.81 * dt * dt * n * (n + 1) / 2, 1e-5);
    EXPECT_NEAR(world.mass(body), 0.5, 1e-12);
}

TEST(RigidBodyWorld, LoadBalancingGravityHoldsTheBody) {
    // The fluid's buoyancy as applyLoad: m g up leaves the body where it is.
    RigidBodyWorld world(g, 1e-4);
    const Mesh crate({0, 0, 0}, {0.1f, 0.1f, 0.1f});
    const auto body = world.addBody(
        0.5, SolidProperties::ofSurface(crate.vertices, crate.triangles), crate.vertices);
    for (int k = 0; k < 100; ++k) {
        world.applyLoad(body, Vec3d(0, 0.5 * 9.81, 0), Vec3d::Zero());
        world.step(1e-3);
    }
    // Float rounding only: measured 1.3e-9 m after 100 steps.
    EXPECT_NEAR((world.state(body).centre - Vec3d(0.05, 0.05, 0.05)).norm(), 0, 1e-6);
}

TEST(RigidBodyWorld, BodyComesToRestOnAStaticFloor) {
    // A crate dropped 5 cm onto a floor mesh at y = 0 settles on it: its hull's contacts
    // are clipped on its faces (SAT), margins left out (measured 5 micrometres low, at rest).
    const double margin = 1e-3;
    RigidBodyWorld world(g, margin);
    const Mesh floor({-1, -0.1f, -1}, {1, 0, 1});
    world.addStatic(floor.vertices, floor.triangles);
    const Mesh crate({0, 0.05f, 0}, {0.1f, 0.15f, 0.1f});
    const auto body = world.addBody(
        0.5, SolidProperties::ofSurface(crate.vertices, crate.triangles), crate.vertices);
    for (int k = 0; k < 1500; ++k) {
        world.step(1e-3);
    }
    const BodyState s = world.state(body);
    EXPECT_LT(s.velocity.norm(), 1e-3);
    EXPECT_LT(s.angularVelocity.norm(), 1e-2);
    // pose(): the start frame moved with the body; its bottom corner is on the floor.
    EXPECT_NEAR(world.pose(body).toWorld(Vec3d(0, 0.05, 0)).y(), 0, 1e-4)
        << "centre " << s.centre.transpose() << " velocity " << s.velocity.transpose();
    EXPECT_NEAR(s.centre.y(), 0.05, 1e-4);
}

TEST(RigidBodyWorld, StateRoundTripsThroughSetState) {
    RigidBodyWorld world(g, 1e-4);
    const Mesh crate({0, 0, 0}, {0.2f, 0.1f, 0.1f});
    const auto body = world.addBody(2, SolidProperties::ofSurface(crate.vertices, crate.triangles),
                                    crate.vertices);
    BodyState s;
    s.centre = Vec3d(1, 2, 3);
    s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Vec3d::UnitY()));
    s.velocity = Vec3d(0.5, 0, 0);
    s.angularVelocity = Vec3d(0, 1, 0);
    world.setState(body, s);
    const BodyState back = world.state(body);
    EXPECT_NEAR((back.centre - s.centre).norm(), 0, 1e-6);
    EXPECT_NEAR(back.orientation.angularDistance(s.orientation), 0, 1e-6);
    EXPECT_NEAR((back.velocity - s.velocity).norm(), 0, 1e-6);
    EXPECT_NEAR((back.angularVelocity - s.angularVelocity).norm(), 0, 1e-6);
    // The frame origin: x = position + R x0 puts the start centre at the centre.
    const RigidPose p = world.pose(body);
    EXPECT_NEAR((p.toWorld(Vec3d(0.1, 0.05, 0.05)) - s.centre).norm(), 0, 1e-6);
}

TEST(RigidBodyWorld, PlanarBodyStaysInItsPlane) {
    // planeNormal z: a push along z and torques about x and y do nothing; about z it turns.
    RigidBodyWorld world(Vec3d::Zero(), 1e-3);
    const Mesh crate({0, 0, 0}, {0.1f, 0.1f, 0.04f});
    const auto body =
        world.addBody(0.2, SolidProperties::ofSurface(crate.vertices, crate.triangles),
                      crate.vertices, Vec3d(0, 0, 1));
    for (int k = 0; k < 100; ++k) {
        world.applyLoad(body, Vec3d(1, 0, 5), Vec3d(0.01, 0.01, 0.001));
        world.step(1e-3);
    }
    const BodyState s = world.state(body);
    EXPECT_NEAR(s.centre.z(), 0.02, 1e-7);
    EXPECT_NEAR(s.velocity.z(), 0, 1e-7);
    EXPECT_GT(s.velocity.x(), 0.4);  // 1 N on 0.2 kg for 0.1 s: 0.5 m/s
    EXPECT_NEAR(s.angularVelocity.x(), 0, 1e-7);
    EXPECT_NEAR(s.angularVelocity.y(), 0, 1e-7);
    EXPECT_GT(std::abs(s.angularVelocity.z()), 0);
}

TEST(RigidBodyWorld, BodiesStackOnEachOther) {
    // A crate dropped onto another that rests on the floor comes to rest on it, each on the
    // surface below it (measured within 10 micrometres).
    const double margin = 1e-3;
    RigidBodyWorld world(g, margin);
    const Mesh floor({-1, -0.1f, -1}, {1, 0, 1});
    world.addStatic(floor.vertices, floor.triangles);
    const Mesh lower({0, 0, 0}, {0.1f, 0.1f, 0.1f});
    const Mesh upper({0.01f, 0.15f, 0.01f}, {0.09f, 0.25f, 0.09f});
    const auto a = world.addBody(0.5, SolidProperties::ofSurface(lower.vertices, lower.triangles),
                                 lower.vertices);
    const auto b = world.addBody(0.5, SolidProperties::ofSurface(upper.vertices, upper.triangles),
                                 upper.vertices);
    for (int k = 0; k < 1500; ++k) {
        world.step(1e-3);
    }
    EXPECT_NEAR(world.state(a).centre.y(), 0.05, 1e-4);
    EXPECT_NEAR(world.state(b).centre.y(), 0.15, 1e-4)
        << "the upper crate on the lower one; lower at " << world.state(a).centre.transpose()
        << ", upper at " << world.state(b).centre.transpose();
    EXPECT_LT(world.state(b).velocity.norm(), 1e-3);
    EXPECT_NEAR(world.state(b).centre.x(), 0.05, 1e-3);  // it did not skid off
    EXPECT_NEAR(world.state(b).centre.z(), 0.05, 1e-3);
}

TEST(RigidBodyWorld, MovingWallPushesABody) {
    // A paddle (a wall with a prescribed motion) moving at 0.5 m/s along x meets a crate
    // resting 5 cm ahead of it on the floor and pushes it: after 1 s the paddle's face has
    // moved from 0 to 0.5 m and the crate's back face stays at it (a kinematic contact).
    RigidBodyWorld world(g, 1e-3);
    const Mesh floor({-1, -0.1f, -1}, {2, 0, 1});
    world.addStatic(floor.vertices, floor.triangles);
    const Mesh paddle({-0.05f, 0, -0.2f}, {0, 0.2f, 0.2f});  // body frame: face at x = 0
    const auto wall = world.addMovingWall(paddle.vertices, paddle.triangles);
    RigidPose at;
    world.setWallPose(wall, at, true);
    const Mesh crate({0.05f, 0, -0.05f}, {0.15f, 0.1f, 0.05f});
    const auto body = world.addBody(
        0.5, SolidProperties::ofSurface(crate.vertices, crate.triangles), crate.vertices);
    const double dt = 1e-3;
    for (int k = 1; k <= 1000; ++k) {
        at.position = Vec3d(0.5 * k * dt, 0, 0);
        at.linearVelocity = Vec3d(0.5, 0, 0);
        world.setWallPose(wall, at);
        world.step(dt);
    }
    const BodyState s = world.state(body);
    // Its back face (centre - 0.05) at the paddle's face (0.5); friction on the floor keeps
    // it from running ahead. Measured 0.5 mm behind (one step of the paddle's travel: the
    // contact acts on the pose of the step before), 1.5e-5 m/s slow, 2.7e-6 m above the
    // floor.
    EXPECT_NEAR(s.centre.x() - 0.05, 0.5, 1e-3) << s.centre.transpose();
    EXPECT_NEAR(s.velocity.x(), 0.5, 1e-3);
    EXPECT_NEAR(s.centre.y(), 0.05, 1e-4);  // still on the floor
}

}  // namespace
}  // namespace spindrift::bodies
