#include "core/SolidProperties.h"

#include "common/BoxSurface.h"
#include "core/Dictionary.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <array>
#include <vector>

namespace spindrift {
namespace {

TEST(SolidProperties, BoxHasItsTextbookVolumeCentreAndInertia) {
    // A 2 x 1 x 0.5 box at (1..3, 0..1, 4..4.5): I_xx = V (b^2 + c^2) / 12 per unit density.
    for (const bool flip : {false, true}) {
        const test::BoxSurface box({1, 0, 4}, {3, 1, 4.5f}, flip);
        const SolidProperties s = SolidProperties::ofSurface(box.vertices, box.triangles);
        EXPECT_NEAR(s.volume, 1.0, 1e-9) << "flip " << flip;
        EXPECT_NEAR((s.centre - Vec3d(2, 0.5, 4.25)).norm(), 0, 1e-9);
        EXPECT_NEAR(s.inertia(0, 0), (1 + 0.25) / 12, 1e-9);
        EXPECT_NEAR(s.inertia(1, 1), (4 + 0.25) / 12, 1e-9);
        EXPECT_NEAR(s.inertia(2, 2), (4 + 1.0) / 12, 1e-9);
        EXPECT_NEAR(s.inertia(0, 1), 0, 1e-9);  // the box's axes are principal
    }
}

TEST(SolidProperties, OpenSurfaceIsRefused) {
    const std::vector<Vec3f> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    EXPECT_THROW(SolidProperties::ofSurface(v, {{0, 1, 2}}), Error);
}

TEST(SolidProperties, DictionaryRoundTrip) {
    SolidProperties s;
    s.volume = 0.001;
    s.centre = Vec3d(0.1, 0.2, 0.3);
    s.inertia = Eigen::Matrix3d::Identity() * 1e-7;
    Dictionary d;
    s.write(d);
    const SolidProperties back = SolidProperties::read(Dictionary::parse(d.str()));
    EXPECT_DOUBLE_EQ(back.volume, s.volume);
    EXPECT_EQ(back.centre, s.centre);
    EXPECT_EQ(back.inertia, s.inertia);
    EXPECT_THROW(SolidProperties::read(Dictionary::parse(
                     "volume 0; centreOfMass (0 0 0); inertia (1 0 0 0 1 0 0 0 1);")),
                 Error);
}

}  // namespace
}  // namespace spindrift
