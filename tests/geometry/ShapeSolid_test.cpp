#include "geometry/ShapeSolid.h"

#include "geometry/Box.h"
#include "geometry/Sphere.h"

#include <gtest/gtest.h>

#include <numbers>

namespace spindrift::geometry {
namespace {

TEST(ShapeSolid, BoxIsExact) {
    // A box along the axes is tiled by whole cells: volume, centre and inertia exact to
    // rounding (I_xx = V (b^2 + c^2) / 12 per unit density).
    const SolidProperties s = solidOfShape(Box({0.1, 0.2, 0.3}, {0.3, 0.3, 0.34}), 0.005);
    EXPECT_NEAR(s.volume, 0.2 * 0.1 * 0.04, 1e-12);
    EXPECT_NEAR((s.centre - Vec3d(0.2, 0.25, 0.32)).norm(), 0, 1e-12);
    const double v = s.volume;
    EXPECT_NEAR(s.inertia(0, 0), v * (0.1 * 0.1 + 0.04 * 0.04) / 12, 1e-12 * v);
    EXPECT_NEAR(s.inertia(1, 1), v * (0.2 * 0.2 + 0.04 * 0.04) / 12, 1e-12 * v);
    EXPECT_NEAR(s.inertia(2, 2), v * (0.2 * 0.2 + 0.1 * 0.1) / 12, 1e-12 * v);
    EXPECT_NEAR(s.inertia(0, 1), 0, 1e-15);
}

TEST(ShapeSolid, SphereWithinItsCells) {
    // 4/3 pi r^3 and 2/5 m r^2: whole cells of an eighth of floatingBox's spacing on a
    // ball of its 2 cm (measured +0.3% there) stay within 1%.
    const double r = 0.02;
    const SolidProperties s = solidOfShape(Sphere({0.75, 0.2, 0.025}, r), 0.00625 / 8);
    const double volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    EXPECT_NEAR(s.volume / volume, 1, 0.01);
    EXPECT_NEAR((s.centre - Vec3d(0.75, 0.2, 0.025)).norm(), 0, 1e-4);
    EXPECT_NEAR(s.inertia(0, 0) / (0.4 * volume * r * r), 1, 0.02);
}

}  // namespace
}  // namespace spindrift::geometry
