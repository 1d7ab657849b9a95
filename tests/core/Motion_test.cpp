#include "core/Motion.h"

#include "core/Dictionary.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace spindrift {
namespace {

TEST(Motion, RotationAboutAnAxis) {
    const Motion m =
        Motion::fromDict(Dictionary::parse("type rotation; origin (1 0 0); axis (0 0 2); rpm 15;"));
    // 15 rpm: a quarter turn per second.
    const RigidPose p = m.pose(1.0);
    EXPECT_NEAR((p.toWorld(Vec3d(1, 0, 0)) - Vec3d(1, 1, 0)).norm(), 0, 1e-12);
    EXPECT_NEAR((p.angularVelocity - Vec3d(0, 0, std::numbers::pi / 2)).norm(), 0, 1e-12);
    // The material velocity is the time derivative of the world position.
    const Vec3d body(0.3, -0.2, 0.5);
    const double h = 1e-6;
    const Vec3d fd = (m.pose(1 + h).toWorld(body) - m.pose(1 - h).toWorld(body)) / (2 * h);
    EXPECT_NEAR((p.velocityAt(p.toWorld(body)) - fd).norm(), 0, 1e-7);
    EXPECT_NEAR((p.toBody(p.toWorld(body)) - body).norm(), 0, 1e-12);
}

TEST(Motion, TableInterpolates) {
    const Motion m = Motion::fromDict(Dictionary::parse(
        "type table; values ((0 (0 0 0) (0 0 0)) (2 (2 0 0) (0 0 90)) (3 (2 1 0) (0 0 90)));"));
    const RigidPose a = m.pose(1.0);
    EXPECT_NEAR((a.position - Vec3d(1, 0, 0)).norm(), 0, 1e-12);
    EXPECT_NEAR((a.toWorld(Vec3d(1, 0, 0)) - Vec3d(1 + std::sqrt(0.5), std::sqrt(0.5), 0)).norm(),
                0, 1e-12);
    EXPECT_NEAR((a.linearVelocity - Vec3d(1, 0, 0)).norm(), 0, 1e-12);
    EXPECT_NEAR((a.angularVelocity - Vec3d(0, 0, std::numbers::pi / 4)).norm(), 0, 1e-12);
    EXPECT_NEAR((m.pose(10).position - Vec3d(2, 1, 0)).norm(), 0, 1e-12);  // held after the end
    EXPECT_NEAR((m.pose(-1).position - Vec3d(0, 0, 0)).norm(), 0, 1e-12);
}

TEST(Motion, Errors) {
    auto error = [](const char* text) {
        try {
            Motion::fromDict(Dictionary::parse(text, "sampleDict").subDict("motion"));
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(error("motion { type table;\nvalues ((0 (0 0 0) (0 0 0)) (0 (1 0 0) (0 0 0))); }"),
              "sampleDict:2: motion/values: expected increasing times, found 0 after 0");
    EXPECT_EQ(error("motion { type spin; }"),
              "sampleDict:1: motion/type: unknown 'spin'; valid: constantVelocity, none, rigidBody, "
              "rotation, static, table");
    EXPECT_EQ(error("motion { type rotation; origin (0 0 0); axis (0 0 1); }"),
              "sampleDict:1: motion/omega: expected one of 'omega' (rad/s) or 'rpm'");
    EXPECT_EQ(error("motion { type rigidBody; }"),
              "sampleDict:1: motion: expected one of density (kg/m^3) or mass (kg), found "
              "neither");
    const std::string tilted = error("motion { type rigidBody; mass 1; planeNormal (0 1 1); }");
    EXPECT_NE(tilted.find("motion/planeNormal"), std::string::npos) << tilted;
    EXPECT_NE(tilted.find("a coordinate axis"), std::string::npos) << tilted;
}

TEST(Motion, RigidBodyKeepsItsPlane) {
    const Motion m = Motion::fromDict(Dictionary::parse(
        "type rigidBody; density 500; velocity (1 0 0); planeNormal (0 0 -2);"));
    EXPECT_TRUE(m.dynamic());
    EXPECT_EQ(m.density(), 500);
    EXPECT_EQ(m.planeNormal(), Vec3d(0, 0, 1));
    EXPECT_EQ(m.pose(3.0).linearVelocity, Vec3d(1, 0, 0));  // its start, at any time
}

Motion motion(const std::string& text) {
    return Motion::fromDict(Dictionary::parse(text, "particleProperties"));
}

TEST(Motion, ConstantVelocity) {
    const auto m = motion("type constantVelocity; velocity (1 0 -2); origin (0 1 0);");
    const RigidPose p = m.pose(0.5);
    EXPECT_TRUE(p.toWorld(Vec3d(0, 0, 0)).isApprox(Vec3d(0.5, 1, -1)));
    EXPECT_TRUE(p.velocityAt(Vec3d(3, 3, 3)).isApprox(Vec3d(1, 0, -2)));
}

TEST(Motion, RotationKeepsDistancesAndHasRigidVelocity) {
    const auto m = motion("type rotation; origin (1 0 0); axis (0 0 1); rpm 60;");
    // 60 rpm = 2 pi rad/s: a quarter turn after 0.25 s.
    const RigidPose p = m.pose(0.25);
    const Vec3d x = p.toWorld(Vec3d(1, 0, 0));
    EXPECT_NEAR(x.x(), 1, 1e-12);
    EXPECT_NEAR(x.y(), 1, 1e-12);
    const Vec3d v = p.velocityAt(x);
    EXPECT_NEAR(v.x(), -2 * std::numbers::pi, 1e-9);
    EXPECT_NEAR(v.y(), 0, 1e-9);
}

TEST(Motion, TableInterpolatesAndHolds) {
    const auto m = motion("type table; values ((0 (0 0 0) (0 0 0)) (1 (2 0 0) (0 0 90)));");
    EXPECT_TRUE(m.pose(-1).position.isApprox(Vec3d(0, 0, 0)));
    EXPECT_TRUE(m.pose(0.5).position.isApprox(Vec3d(1, 0, 0)));
    EXPECT_TRUE(m.pose(0.5).linearVelocity.isApprox(Vec3d(2, 0, 0)));
    EXPECT_NEAR(m.pose(0.5).angularVelocity.z(), std::numbers::pi / 2, 1e-9);
    EXPECT_TRUE(m.pose(3).toWorld(Vec3d(1, 0, 0)).isApprox(Vec3d(2, 1, 0), 1e-12));
}

TEST(Motion, BadEntriesThrow) {
    EXPECT_THROW(motion("type wobble;"), Error);
    EXPECT_THROW(motion("type rotation; origin (0 0 0); axis (0 0 0); omega 1;"), Error);
    EXPECT_THROW(motion("type rotation; origin (0 0 0); axis (0 0 1);"), Error);
    EXPECT_THROW(motion("type table; values ((1 (0 0 0) (0 0 0)) (0 (0 0 0) (0 0 0)));"), Error);
    EXPECT_FALSE(motion("type none;").moving());
}

}  // namespace
}  // namespace spindrift
