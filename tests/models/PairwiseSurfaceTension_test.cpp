// The pairwise-force surface tension (lib/models/PairwiseSurfaceTension): its shape, its
// calibration against Kirkwood and Buff's integral, and its pair forces on a lattice block.
#include "models/PairwiseSurfaceTension.h"

#include "LatticeBlock.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace spindrift::models {
namespace {

TEST(PairwiseSurfaceTension, ShapeRepelsBelowAThirdAttractsBeyondAndEndsAtTheRange) {
    const PairwiseShape shape(1.0f);
    EXPECT_GT(shape.phi(0.2f), 0);
    EXPECT_NEAR(shape.phi(1.0f / 3), 0, 1e-6);
    EXPECT_LT(shape.phi(0.6f), 0);
    EXPECT_EQ(shape.phi(1.01f), 0);
    // The series stands for cos(3 pi r / 2H) to float precision over the whole range.
    for (int i = 0; i < 1000; ++i) {
        const double r = i / 1000.0;
        EXPECT_NEAR(shape.phi(static_cast<Real>(r)), std::cos(1.5 * std::numbers::pi * r), 3e-6)
            << r;
    }
    // u(r) = int_r^H phi: its slope is -phi, and it is zero at the range.
    const double r = 0.45, h = 1e-5;
    EXPECT_NEAR((shape.potential(r + h) - shape.potential(r - h)) / (2 * h), -shape.phi(0.45f),
                1e-5);
    EXPECT_NEAR(shape.potential(1.0 - 1e-9), 0, 1e-6);
}

// Kirkwood and Buff's tension of a step profile of number density 1/d^3 with pair force
// s phi: sigma / s = -(pi / 8) d^-6 int_0^H r^4 phi dr (Simpson's rule).
double continuumTensionPerStrength(double H, double d) {
    const int n = 2000;
    double sum = 0;
    for (int i = 0; i <= n; ++i) {
        const double r = H * i / n;
        const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        sum += w * std::pow(r, 4) * std::cos(1.5 * std::numbers::pi * r / H);
    }
    const double integral = sum * H / (3 * n);
    return -std::numbers::pi / 8 * integral / std::pow(d, 6);
}

TEST(PairwiseSurfaceTension, LatticeCalibrationTendsToKirkwoodBuffAsTheRangeGrows) {
    // The lattice sum of the work to part the fluid is the continuum integral's Riemann sum:
    // 10% below it at the solvers' range of 2 spacings, within 2% at 8 (the sum's error
    // falls as the range holds more lattice points).
    const double d = 0.01;
    double previous = 1;
    for (const double spacings : {2.0, 4.0, 8.0}) {
        const double lattice = PairwiseSurfaceTension::tensionPerStrength(spacings * d, d);
        const double continuum = continuumTensionPerStrength(spacings * d, d);
        const double error = std::abs(lattice / continuum - 1);
        EXPECT_GT(lattice, 0);
        EXPECT_LT(error, 0.11) << spacings;
        if (spacings == 8.0) {
            EXPECT_LT(error, 0.02);
        }
        EXPECT_LT(error, previous) << spacings;
        previous = error;
    }
}

using Block = test::LatticeBlock;

sph::VectorField accelerations(const Block& b, Real sigma) {
    sph::VectorField a;
    a.resize(b.fluid.size());
    PairwiseSurfaceTension(sigma).addAccelerations(b.view(), b.rho, a);
    return a;
}

TEST(PairwiseSurfaceTension, KeepsMomentumPullsTheSurfaceInAndLeavesTheInteriorAlone) {
    const Block b;
    const sph::VectorField a = accelerations(b, 0.07f);
    // Equal and opposite pair forces on equal masses: float rounding of ~343 terms only.
    const test::FieldSum total = test::sumOf(a);
    EXPECT_GT(total.largest, 0);
    EXPECT_LT(total.sum.norm(), 1e-4f * total.largest);
    const Real face = a[Block::at(3, 3, 0)].norm();
    EXPECT_LT(a[Block::at(3, 3, 3)].norm(), 1e-4f * face);
    EXPECT_GT(a[Block::at(3, 3, 0)].z(), 0);
}

TEST(PairwiseSurfaceTension, IsLinearInSigmaAndReadsItsKey) {
    const Block b;
    const std::size_t i = Block::at(1, 2, 0);
    EXPECT_NEAR(accelerations(b, 0.14f)[i].z(), 2 * accelerations(b, 0.07f)[i].z(),
                1e-5f * std::abs(accelerations(b, 0.14f)[i].z()));
    EXPECT_EQ(accelerations(b, 0)[i].norm(), 0);
    const PairwiseSurfaceTension m(Dictionary::parse("type pairwise; sigma 0.0728;"));
    EXPECT_EQ(m.describe(), "pairwise (sigma 0.0728 N/m)");
    EXPECT_THROW(PairwiseSurfaceTension{Dictionary::parse("type pairwise; sigma -1;")}, Error);
    EXPECT_THROW(PairwiseSurfaceTension{Dictionary::parse("type pairwise;")}, Error);
}

}  // namespace
}  // namespace spindrift::models
