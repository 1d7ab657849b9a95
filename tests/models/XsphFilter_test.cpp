#include "models/XsphFilter.h"

#include "LatticeBlock.h"

#include <gtest/gtest.h>

#include <cmath>

namespace spindrift::models {
namespace {

using Block = test::LatticeBlock;
using test::kRho0;

TEST(XsphFilter, LeavesUniformAndLinearFlowsAlone) {
    Block b;
    auto& u = b.fluid.vector("U");
    const auto& x = b.fluid.positions();
    for (std::size_t i = 0; i < u.size(); ++i) {
        u.set(i, Vec3(1, -2, 0.5) + Vec3(0.3f * x[i].y(), 0, 0));
    }
    XsphFilter xsph(0.5f);
    xsph.correctVelocities(b.view(), b.rho, u);
    // Uniform: every v_j - v_i is 0. Linear shear: the lattice is symmetric about the
    // centre particle, so the terms of opposite neighbours cancel (float rounding only).
    const Vec3 c = u[static_cast<std::size_t>(b.centre())];
    EXPECT_NEAR(c.x(), 1 + 0.3 * 0.3, 1e-6);
    EXPECT_NEAR(c.y(), -2, 1e-6);
    EXPECT_NEAR(c.z(), 0.5, 1e-6);
}

TEST(XsphFilter, PullsAParticleTowardsItsNeighbours) {
    Block b;
    auto& u = b.fluid.vector("U");
    const auto i = static_cast<std::size_t>(b.centre());
    u.set(i, Vec3(1, 0, 0));
    const Real eps = 0.2f;
    // Expected: v_i - eps sum_j (2 m / (2 rho0)) W_ij v_i, the sum over the lattice
    // neighbours, evaluated here from the kernel formula directly.
    Real sum = 0;
    std::visit(
        [&](const auto& k) {
            for (Index j : b.search.fluidNeighbours()[b.centre()]) {
                sum += k.W((b.fluid.positions()[i] - b.fluid.positions()[j]).norm());
            }
        },
        b.kernel);
    const Real expected = 1 - eps * Block::d * Block::d * Block::d * sum;
    XsphFilter xsph(eps);
    xsph.correctVelocities(b.view(), b.rho, u);
    EXPECT_NEAR(u[i].x(), expected, 1e-6);
    EXPECT_LT(u[i].x(), 1);
}

TEST(XsphFilter, ConservesMomentum) {
    Block b;
    auto& u = b.fluid.vector("U");
    Vec3d before = Vec3d::Zero();
    for (std::size_t i = 0; i < u.size(); ++i) {
        // Any velocities and densities: the pair weights 2m/(rho_i + rho_j) W_ij are
        // symmetric, so each pair exchanges equal and opposite momentum.
        u.set(i, Vec3(std::sin(Real(i)), std::cos(3 * Real(i)), Real(i % 5) - 2));
        b.rho[i] = kRho0 + Real(i % 9);
        before += u[i].cast<double>();
    }
    XsphFilter xsph(0.5f);
    xsph.correctVelocities(b.view(), b.rho, u);
    Vec3d after = Vec3d::Zero();
    for (std::size_t i = 0; i < u.size(); ++i) {
        after += u[i].cast<double>();
    }
    // Float rounding of 343 velocities of order 1.
    EXPECT_LT((after - before).norm(), 1e-4);
}

TEST(XsphFilter, ReadsItsDictionaryAndIsRegistered) {
    const Dictionary d = Dictionary::parse("type xsph; epsilon 0.1;");
    auto m = fluidModels().create(d);
    EXPECT_EQ(m->type(), "xsph");
    EXPECT_NEAR(dynamic_cast<XsphFilter&>(*m).epsilon(), 0.1, 1e-7);
    d.reportUnused();
    const Dictionary bad = Dictionary::parse("type xsph; epsilon 2;", "sphSchemes");
    EXPECT_THROW(fluidModels().create(bad), Error);
    const Dictionary unknown = Dictionary::parse("type xsphh;", "sphSchemes");
    try {
        fluidModels().create(unknown);
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("did you mean 'xsph'"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace spindrift::models
