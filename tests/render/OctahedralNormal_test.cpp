#include "render/OctahedralNormal.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace spindrift::render {
namespace {

TEST(OctahedralNormal, RoundTripIsWithinTheQuantisationBound) {
    std::mt19937 rng(7);
    std::normal_distribution<float> g(0.0f, 1.0f);
    float worst = 0.0f;
    for (int i = 0; i < 20000; ++i) {
        const Vec3f n = Vec3f(g(rng), g(rng), g(rng)).normalized();
        const Vec3f m = OctahedralNormal::decode(OctahedralNormal::encode(n));
        EXPECT_NEAR(m.norm(), 1.0f, 1e-6f);          // decode normalises
        worst = std::max(worst, n.cross(m).norm());  // sin of the angle: exact for small ones
    }
    // Rounding to the lattice moves x and y by at most half a step, h = 1 / 65535, and z = 1 -
    // |x| - |y| by up to 2h: |dp| <= sqrt(6) h = 3.7e-5 on the octahedron; projecting it onto
    // the sphere (|p|_2 >= 1 / sqrt(3)) stretches that by at most sqrt(3): 6.5e-5 rad, plus
    // float rounding.
    EXPECT_LT(worst, 7e-5f);
    EXPECT_GT(worst, 0.0f);  // 16 bits per coordinate cannot be exact everywhere
}

TEST(OctahedralNormal, KeepsTheAxesAndBothHemispheres) {
    for (const Vec3f& n : {Vec3f(1, 0, 0), Vec3f(-1, 0, 0), Vec3f(0, 1, 0), Vec3f(0, -1, 0),
                           Vec3f(0, 0, 1), Vec3f(0, 0, -1)}) {
        const Vec3f m = OctahedralNormal::decode(OctahedralNormal::encode(n));
        // The axes lie on the square's lattice up to half a step (32767.5 is not whole).
        EXPECT_LT(m.cross(n).norm(), 7e-5f) << n.transpose();
        EXPECT_GT(m.dot(n), 0.0f) << n.transpose();
    }
    const Vec3f down = Vec3f(0.3f, -0.2f, -0.9f).normalized();
    EXPECT_LT(OctahedralNormal::decode(OctahedralNormal::encode(down)).z(), -0.85f);
}

}  // namespace
}  // namespace spindrift::render
