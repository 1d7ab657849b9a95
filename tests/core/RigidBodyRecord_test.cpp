#include "core/RigidBodyRecord.h"

#include "common/TestDir.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace spindrift {
namespace {

TEST(RigidBodyRecord, WritesAndReadsBackEveryBody) {
    test::TestDir dir;
    RigidBodyRecord a;
    a.mass = 2.5;
    a.centreOfMass = Vec3d(0.1, 0.2, 0.3);
    a.position = Vec3d(0.01, -0.02, 0);
    a.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vec3d(1, 2, 3).normalized()));
    a.velocity = Vec3d(1, 0, -1);
    a.angularVelocity = Vec3d(0, 2, 0);
    a.fluidForce = Vec3d(0, 24.5, 0);
    RigidBodyRecord b;
    b.mass = 7;
    const auto file = dir.path() / "rigidBodies";
    RigidBodyRecord::write(file, {{"crate", a}, {"ball", b}});
    const auto back = RigidBodyRecord::read(file);
    ASSERT_EQ(back.size(), 2u);
    const RigidBodyRecord& r = back.at("crate");
    EXPECT_DOUBLE_EQ(r.mass, 2.5);
    EXPECT_NEAR((r.centreOfMass - a.centreOfMass).norm(), 0, 1e-15);
    EXPECT_NEAR(r.orientation.angularDistance(a.orientation), 0, 1e-12);
    EXPECT_NEAR((r.fluidForce - a.fluidForce).norm(), 0, 1e-12);
    EXPECT_DOUBLE_EQ(back.at("ball").mass, 7);
}

TEST(RigidBodyRecord, PoseVelocityIsTheMaterialsAtTheFrameOrigin) {
    // Spinning about z through the centre (1 0 0): the frame origin (0 0 0) moves at
    // w x (0 - c) = (0 0 1) x (-1 0 0) = (0 -1 0).
    RigidBodyRecord r;
    r.centreOfMass = Vec3d(1, 0, 0);
    r.angularVelocity = Vec3d(0, 0, 1);
    EXPECT_NEAR((r.pose().linearVelocity - Vec3d(0, -1, 0)).norm(), 0, 1e-15);
}

TEST(RigidBodyRecord, ShortQuaternionNamesFileAndKey) {
    test::TestDir dir;
    const auto file = dir.path() / "rigidBodies";
    std::ofstream(file) << "crate { mass 1; centreOfMass (0 0 0); position (0 0 0);\n"
                           "orientation (1 0 0); velocity (0 0 0); angularVelocity (0 0 0); }\n";
    try {
        RigidBodyRecord::read(file);
        FAIL() << "a three-number orientation was accepted";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("rigidBodies"), std::string::npos) << what;
        EXPECT_NE(what.find("crate/orientation"), std::string::npos) << what;
        EXPECT_NE(what.find("found 3 numbers"), std::string::npos) << what;
    }
}

}  // namespace
}  // namespace spindrift
