// The Akinci 2013 surface tension and adhesion model (lib/models/AkinciSurfaceTension): its
// splines, and the properties its pair forces must have on a lattice block.
#include "models/AkinciSurfaceTension.h"

#include "LatticeBlock.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace spindrift::models {
namespace {

constexpr Real kH = 0.2f;

TEST(AkinciSurfaceTension, CohesionSplineIsContinuousRepulsiveNearAndZeroBeyondSupport) {
    const Real half = kH / 2;
    // The two pieces meet at H/2 (to float rounding of the 1/H^9 scale).
    EXPECT_NEAR(AkinciSplines(kH).cohesion(half * (1 - 1e-5f)),
                AkinciSplines(kH).cohesion(half * (1 + 1e-5f)),
                1e-4 * AkinciSplines(kH).cohesion(half));
    // Close particles repel (C < 0), those near H attract (C > 0), none beyond H.
    EXPECT_LT(AkinciSplines(kH).cohesion(0.05f * kH), 0);
    EXPECT_GT(AkinciSplines(kH).cohesion(0.7f * kH), 0);
    EXPECT_EQ(AkinciSplines(kH).cohesion(1.01f * kH), 0);
    // The paper's closed form at r = 3H/4: 32/(pi H^9) (H/4)^3 (3H/4)^3.
    const Real r = 0.75f * kH;
    const double expected = 32.0 / (std::numbers::pi * std::pow(double(kH), 9)) *
                            std::pow(0.25 * kH, 3) * std::pow(0.75 * kH, 3);
    EXPECT_NEAR(AkinciSplines(kH).cohesion(r), expected, 1e-5 * expected);
}

TEST(AkinciSurfaceTension, AdhesionSplineLivesOnTheOuterHalfOfTheSupport) {
    EXPECT_EQ(AkinciSplines(kH).adhesion(0.4f * kH), 0);
    EXPECT_EQ(AkinciSplines(kH).adhesion(1.1f * kH), 0);
    // Its peak is at 3H/4, where the root's argument is H/4.
    const double peak = 0.007 / std::pow(double(kH), 3.25) * std::pow(0.25 * kH, 0.25);
    EXPECT_NEAR(AkinciSplines(kH).adhesion(0.75f * kH), peak, 1e-5 * peak);
    EXPECT_LT(AkinciSplines(kH).adhesion(0.6f * kH), peak);
    EXPECT_LT(AkinciSplines(kH).adhesion(0.9f * kH), peak);
}

// The block has d = 0.1 m and support 2d = kH.
using Block = test::LatticeBlock;

sph::VectorField accelerations(const Block& b, Real gamma) {
    sph::VectorField a;
    a.resize(b.fluid.size());
    AkinciSurfaceTension(gamma, 0).addAccelerations(b.view(), b.rho, a);
    return a;
}

TEST(AkinciSurfaceTension, KeepsTheMomentumOfTheFluid) {
    // Every pair force is antisymmetric (K_ij = K_ji), so the accelerations of equal
    // masses sum to zero; float sums of ~343 terms of size |a| leave ~1e-5 |a|.
    const sph::VectorField a = accelerations(Block(), 0.5f);
    const test::FieldSum total = test::sumOf(a);
    EXPECT_GT(total.largest, 0);
    EXPECT_LT(total.sum.norm(), 1e-4f * total.largest);
}

TEST(AkinciSurfaceTension, PullsTheSurfaceInAndLeavesTheInteriorAlone) {
    const Block b;
    const sph::VectorField a = accelerations(b, 0.5f);
    // The centre sees a symmetric neighbourhood: nothing (float rounding only).
    const Real face = a[Block::at(3, 3, 0)].norm();
    EXPECT_LT(a[Block::at(3, 3, 3)].norm(), 1e-4f * face);
    // The middle of the bottom face is pulled up into the block, the corner towards the
    // centre along the diagonal, more strongly than the face.
    EXPECT_GT(a[Block::at(3, 3, 0)].z(), 0);
    EXPECT_NEAR(a[Block::at(3, 3, 0)].x(), 0, 1e-4f * face);
    const Vec3 corner = a[Block::at(0, 0, 0)];
    EXPECT_GT(corner.x(), 0);
    EXPECT_NEAR(corner.x(), corner.y(), 1e-4f * corner.norm());
    EXPECT_NEAR(corner.x(), corner.z(), 1e-4f * corner.norm());
    EXPECT_GT(corner.norm(), face);
}

TEST(AkinciSurfaceTension, IsLinearInGammaAndOffAtZero) {
    const Block b;
    const sph::VectorField a1 = accelerations(b, 0.25f);
    const sph::VectorField a2 = accelerations(b, 0.5f);
    const sph::VectorField a0 = accelerations(b, 0.0f);
    const std::size_t i = Block::at(1, 2, 0);
    EXPECT_NEAR(a2[i].z(), 2 * a1[i].z(), 1e-5f * std::abs(a2[i].z()));
    EXPECT_EQ(a0[i].norm(), 0);
}

TEST(AkinciSurfaceTension, ReadsItsKeys) {
    const AkinciSurfaceTension m(Dictionary::parse("type akinci2013; gamma 0.5; beta 2;"));
    EXPECT_EQ(m.describe(), "akinci2013 (gamma 0.5, beta 2)");
    const Dictionary bad = Dictionary::parse("type akinci2013; gamma -1;", "sphSchemes");
    EXPECT_THROW(AkinciSurfaceTension{bad}, Error);
}

}  // namespace
}  // namespace spindrift::models
