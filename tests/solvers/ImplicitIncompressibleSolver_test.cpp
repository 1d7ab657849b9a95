#include "solvers/ImplicitIncompressibleSolver.h"

#include "LatticeTankSystem.h"
#include "TankBuilder.h"
#include "core/Parallel.h"
#include "solvers/FluidSystem.h"
#include "solvers/TimeStepControl.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace spindrift::solvers {
namespace {

using test::makeLatticeTankSystem;

ImplicitIncompressibleSolver::Settings defaults() {
    return {};
}

// The column at rest under hydrostatic pressure and the bit-for-bit restart are the
// conformance suite's (PressureSolverConformance_test.cpp), run for every solver.

// One step of a column whose particles are 6% too heavy for the lattice (density 6%
// above rest everywhere but at the surface): a strongly compressed state to solve.
PressureStats compressedStep(ImplicitIncompressibleSolver::Settings s,
                             std::unique_ptr<FluidSystem>* out = nullptr) {
    setThreadCount(1);
    auto sys = makeLatticeTankSystem(Vec3d(0.2, 0.3, 0.2), Vec3d(0, 0, 0), Vec3d(0.2, 0.2, 0.2),
                                     0.02, 0.01, 1.06);
    ImplicitIncompressibleSolver solver(s);
    const PressureStats st = solver.step(*sys, 1e-3f);
    if (out) {
        *out = std::move(sys);
    }
    return st;
}

TEST(ImplicitIncompressibleSolver, ConvergesOnACompressedState) {
    auto loose = defaults();
    loose.warmStart = false;
    loose.maxIterations = 1000;
    auto tight = loose;
    tight.maxDensityError = 0.01;
    auto maximum = loose;
    maximum.maximumNorm = true;
    maximum.maxDensityError = 0.5;
    const PressureStats a = compressedStep(loose);
    const PressureStats b = compressedStep(tight);
    const PressureStats c = compressedStep(maximum);
    // Each converged (before the cap) to below its own tolerance, in its norm.
    EXPECT_LT(a.iterations, 1000);
    EXPECT_LT(b.iterations, 1000);
    EXPECT_LT(c.iterations, 1000);
    EXPECT_LE(a.avgDensityError, 0.1);
    EXPECT_LE(b.avgDensityError, 0.01);
    EXPECT_LE(c.maxDensityError, 0.5);
    // Starting 6% off, the solve takes work, and ten times less error takes more.
    EXPECT_GT(a.iterations, 2);
    EXPECT_GT(b.iterations, a.iterations);
    std::cout << "iterations: " << a.iterations << " (0.1%), " << b.iterations << " (0.01%), "
              << c.iterations << " (0.5% max)\n";
}

TEST(ImplicitIncompressibleSolver, DensityAfterEachStepIsWithinTheTolerance) {
    // A dam break (1024 particles) for 0.3 s: after every step the density recomputed at
    // the moved particles is what the solver predicted up to the terms of second order in
    // the displacement.
    setThreadCount(1);
    auto sys = makeLatticeTankSystem(Vec3d(0.3, 0.3, 0.1), Vec3d(0, 0, 0), Vec3d(0.1, 0.2, 0.1),
                                     0.0125, 0.01);
    ImplicitIncompressibleSolver solver(defaults());
    TimeStepControl control;
    control.setMaxDeltaT(2e-3);
    double t = 0, dt = 1e-3, worst = 0, worstReported = 0;
    std::vector<Real> rho;
    while (t < 0.3) {
        dt = control.next(dt, sys->maxSpeed(), 0.0125, 0.01, solver.maxDeltaT(*sys)).deltaT;
        const PressureStats st = solver.step(*sys, static_cast<Real>(dt));
        t += dt;
        ASSERT_LT(st.iterations, 100) << "t = " << t;
        worstReported = std::max(worstReported, st.avgDensityError);
        sys->updateNeighbours();
        sys->computeDensities(rho);
        const DensityError e = sys->densityError(rho);
        if (t > 0.02) {
            worst = std::max(worst, e.average);
        }
    }
    EXPECT_LE(worstReported, 0.1);
    std::cout << "worst recomputed " << worst << "% vs reported " << worstReported << "%\n";
    // Three times the tolerance: the second-order terms the continuity equation leaves out
    // grow at the impact, where particles move a tenth of a spacing per step.
    EXPECT_LT(worst, 0.3);
}

TEST(ImplicitIncompressibleSolver, OneAndTwoThreadsGiveTheSameBits) {
    std::vector<Real> px[2], pp[2];
    std::vector<int> iters[2];
    for (int threads : {1, 2}) {
        setThreadCount(threads);
        auto sys = makeLatticeTankSystem(Vec3d(0.3, 0.3, 0.1), Vec3d(0, 0, 0), Vec3d(0.1, 0.2, 0.1),
                                         0.0125, 0.01);
        ImplicitIncompressibleSolver solver(defaults());
        for (int k = 0; k < 12; ++k) {
            iters[threads - 1].push_back(solver.step(*sys, 2e-3f).iterations);
        }
        const auto& x = sys->fluid().positions();
        px[threads - 1].assign(x.x(), x.x() + x.size());
        pp[threads - 1] = sys->fluid().scalar("p");
    }
    setThreadCount(1);
    EXPECT_EQ(iters[0], iters[1]);
    EXPECT_TRUE(px[0] == px[1]);
    EXPECT_TRUE(pp[0] == pp[1]);
}

TEST(ImplicitIncompressibleSolver, ReadsItsKeysAndNamesBadOnes) {
    FluidSettings s;
    s.mass = 1;
    s.spacing = 0.1;
    const FluidSystem sys(test::TankBuilder(Vec3d(0, 0, 0), Vec3d(0.4, 0.4, 0.4), 0.1)
                              .fluid(Vec3d(0, 0, 0), Vec3d(0.2, 0.2, 0.2)),
                          sph::ParticleSet("walls", sph::ParticleSet::Kind::boundary),
                          sph::CubicSplineKernel(0.2f), {}, s);
    const ImplicitIncompressibleSolver a(
        Dictionary::parse("type IISPH; maxDensityError 0.05; errorNorm maximum; omega 0.6; "
                          "minIterations 3; maxIterations 50; warmStart off; clampPressure off;"),
        sys);
    EXPECT_DOUBLE_EQ(a.settings().maxDensityError, 0.05);
    EXPECT_TRUE(a.settings().maximumNorm);
    EXPECT_DOUBLE_EQ(a.settings().omega, 0.6);
    EXPECT_EQ(a.settings().minIterations, 3);
    EXPECT_EQ(a.settings().maxIterations, 50);
    EXPECT_FALSE(a.settings().warmStart);
    EXPECT_FALSE(a.settings().clampPressure);
    const ImplicitIncompressibleSolver b(Dictionary::parse("type IISPH;"), sys);
    EXPECT_DOUBLE_EQ(b.settings().maxDensityError, 0.1);
    EXPECT_FALSE(b.settings().maximumNorm);
    EXPECT_TRUE(b.settings().warmStart);
    EXPECT_TRUE(b.settings().clampPressure);
    EXPECT_EQ(pressureSolvers().create(Dictionary::parse("type IISPH;"), sys)->type(), "IISPH");
    const std::pair<const char*, const char*> bad[] = {
        {"errorNorm mean;", "errorNorm"},
        {"omega 1.5;", "omega"},
        {"maxDensityError 0;", "maxDensityError"},
        {"minIterations 5; maxIterations 4;", "maxIterations"}};
    for (const auto& [text, key] : bad) {
        try {
            ImplicitIncompressibleSolver(Dictionary::parse(text, "sphSolution"), sys);
            ADD_FAILURE() << text;
        } catch (const Error& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find("sphSolution"), std::string::npos) << what;
            EXPECT_NE(what.find(key), std::string::npos) << what;
        }
    }
}

}  // namespace
}  // namespace spindrift::solvers
