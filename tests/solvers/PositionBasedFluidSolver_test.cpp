#include "solvers/PositionBasedFluidSolver.h"

#include "TankBuilder.h"
#include "core/Error.h"
#include "core/Parallel.h"
#include "solvers/FluidSystem.h"
#include "solvers/PredictiveCorrectiveSolver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace spindrift::solvers {
namespace {

constexpr double kRho0 = 1000;

FluidSettings settingsFor(double d, Vec3d g) {
    FluidSettings s;
    s.restDensity = kRho0;
    s.mass = kRho0 * d * d * d;
    s.spacing = d;
    s.gravity = g;
    s.nu = 0;
    s.viscosity = false;
    return s;
}

// A free block of n^3 particles on a lattice of spacing `pitch` (no walls).
sph::ParticleSet block(int n, double pitch) {
    sph::ParticleSet f("fluid");
    f.addVector("U");
    f.resize(static_cast<std::size_t>(n * n * n));
    std::size_t q = 0;
    for (int k = 0; k < n; ++k) {
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                f.positions().set(q++, (pitch * Vec3d(i, j, k)).cast<Real>());
            }
        }
    }
    return f;
}

Vec3d centreOfMass(const FluidSystem& s) {
    Vec3d c = Vec3d::Zero();
    for (std::size_t i = 0; i < s.fluid().size(); ++i) {
        c += s.fluid().positions()[i].cast<double>();
    }
    return c / double(s.fluid().size());
}

FluidSystem freeBlock(double pitch) {
    const double d = 0.05;
    return FluidSystem(block(8, pitch), sph::ParticleSet("walls", sph::ParticleSet::Kind::boundary),
                       sph::CubicSplineKernel(static_cast<Real>(2 * d)), {},
                       settingsFor(d, Vec3d::Zero()));
}

TEST(PositionBasedFluidSolver, CompressedBlockExpandsToTheToleranceAboutItsCentreOfMass) {
    // A block squeezed to 96% of the spacing (12% over rest density in the interior), no
    // gravity, no walls. The corrections are pairwise antisymmetric (eq. 12), so the
    // centre of mass stays where it is; the density error ends below the tolerance.
    setThreadCount(1);
    FluidSystem sys = freeBlock(0.96 * 0.05);
    const Vec3d before = centreOfMass(sys);
    PositionBasedFluidSolver::Settings s;
    PositionBasedFluidSolver solver(s, sys);
    const PressureStats st = solver.step(sys, 1e-3f);
    ASSERT_LT(st.iterations, s.maxIterations);
    EXPECT_LE(st.avgDensityError, s.maxDensityError);
    // 1e-6 m: float positions of 0.35 m summed over 512 particles.
    EXPECT_LT((centreOfMass(sys) - before).norm(), 1e-6);
    // The reported error is that of the positions written.
    sys.updateNeighbours();
    std::vector<Real> rho;
    sys.computeDensities(rho);
    EXPECT_NEAR(sys.densityError(rho).average, st.avgDensityError, 1e-4);  // float sums
    // Velocities are the displacement over dt: the block expands, momentum stays zero
    // (m sum v = m sum dx / dt = 0 up to float rounding of 1e-3 m/s per particle).
    Vec3d momentum = Vec3d::Zero();
    for (std::size_t i = 0; i < sys.fluid().size(); ++i) {
        momentum += sys.fluid().vector("U")[i].cast<double>();
    }
    EXPECT_LT(momentum.norm() / double(sys.fluid().size()), 1e-3);
}

TEST(PositionBasedFluidSolver, BlockAtRestDensityStaysPutUnlessTheTensileTermPushes) {
    // On the lattice the density is rho0 inside and less at the faces: C = 0 everywhere,
    // nothing moves. With s_corr (repulsive, eq. 13), the faces are pushed outwards and the
    // block grows about its fixed centre of mass.
    setThreadCount(1);
    for (bool tensile : {false, true}) {
        FluidSystem sys = freeBlock(0.05);
        const Vec3d before = centreOfMass(sys);
        double spreadBefore = 0;
        for (std::size_t i = 0; i < sys.fluid().size(); ++i) {
            spreadBefore += (sys.fluid().positions()[i].cast<double>() - before).norm();
        }
        PositionBasedFluidSolver::Settings s;
        s.tensileInstability = tensile;
        PositionBasedFluidSolver solver(s, sys);
        solver.step(sys, 1e-3f);
        double spread = 0;
        for (std::size_t i = 0; i < sys.fluid().size(); ++i) {
            spread += (sys.fluid().positions()[i].cast<double>() - before).norm();
        }
        EXPECT_LT((centreOfMass(sys) - before).norm(), 1e-6);  // float sums, as above
        if (tensile) {
            EXPECT_GT(spread, spreadBefore * (1 + 1e-4));
        } else {
            EXPECT_NEAR(spread, spreadBefore, 1e-5 * spreadBefore);  // float rounding
        }
    }
}

TEST(PositionBasedFluidSolver, XsphSmoothsVelocityNoise) {
    // A block with alternating velocities +-u along x: XSPH (eq. 17) pulls each particle
    // towards its neighbours' mean, so the velocity variance falls; without it, a step
    // without gravity, walls or compression leaves the velocities as they were.
    setThreadCount(1);
    double variance[2] = {0, 0};
    for (int on = 0; on < 2; ++on) {
        FluidSystem sys = freeBlock(0.05);
        auto& u = sys.fluid().vector("U");
        for (std::size_t i = 0; i < u.size(); ++i) {
            u.set(i, Vec3(i % 2 ? 0.01f : -0.01f, 0, 0));
        }
        PositionBasedFluidSolver::Settings s;
        s.xsph = on ? 0.1 : 0.0;
        PositionBasedFluidSolver solver(s, sys);
        solver.step(sys, 1e-3f);
        for (std::size_t i = 0; i < u.size(); ++i) {
            variance[on] += double(u[i].squaredNorm());
        }
    }
    EXPECT_NEAR(variance[0], 512 * 1e-4, 512 * 1e-4 * 1e-3);  // float rounding of v
    EXPECT_LT(variance[1], 0.9 * variance[0]);
}

TEST(PositionBasedFluidSolver, WrittenPressureMovesTheParticlesAsTheCorrectionDid) {
    // One correction (at most one iteration), no gravity, no viscosity: a step moves each
    // particle by the correction alone, which is dt^2 times the symmetric pressure force of
    // the written p with the walls mirrored (the header's p = -rho0 lambda / dt^2). A block
    // squeezed to 96% of the spacing in a tank corner: 12% over rest density, walls beside.
    setThreadCount(1);
    const double d = 0.05;
    const Real dt = 2e-3f;
    test::TankBuilder tank(Vec3d(0, 0, 0), Vec3d(0.5, 0.5, 0.5), d);
    const auto make = [&] {
        sph::ParticleSet f = tank.fluid(Vec3d(0, 0, 0), Vec3d(0.3, 0.3, 0.3));
        const Vec3 corner = Vec3::Constant(static_cast<Real>(d));
        for (std::size_t i = 0; i < f.size(); ++i) {
            f.positions().set(i, corner + Real(0.96) * (f.positions()[i] - corner));
        }
        return FluidSystem(std::move(f), tank.walls(static_cast<Real>(2 * d)),
                           sph::CubicSplineKernel(static_cast<Real>(2 * d)), {},
                           settingsFor(d, Vec3d::Zero()));
    };
    FluidSystem stepped = make();
    FluidSystem reference = make();
    PositionBasedFluidSolver::Settings s;
    s.minIterations = 1;
    s.maxIterations = 1;
    PositionBasedFluidSolver solver(s, stepped);
    solver.step(stepped, dt);

    reference.updateNeighbours();
    const std::size_t n = reference.fluid().size();
    std::vector<std::size_t> byId(n);
    for (std::size_t i = 0; i < n; ++i) {
        byId[stepped.fluid().label("id")[i]] = i;
    }
    std::vector<Real> p(n), rho0(n, static_cast<Real>(kRho0));
    const auto& id = reference.fluid().label("id");
    for (std::size_t i = 0; i < n; ++i) {
        p[i] = stepped.fluid().scalar("p")[byId[id[i]]];
    }
    ASSERT_GT(*std::max_element(p.begin(), p.end()), 0);
    sph::VectorField a;
    a.resize(n);
    reference.addPressureAccelerations(p, rho0, a);
    double largest = 0, worst = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 moved =
            stepped.fluid().positions()[byId[id[i]]] - reference.fluid().positions()[i];
        largest = std::max(largest, double(moved.norm()));
        worst = std::max(worst, double((moved - dt * dt * a[i]).norm()));
    }
    ASSERT_GT(largest, 1e-4);  // m: the squeeze moves particles by ~1% of d
    // Float sums over the same pairs in another order, and float positions of ~0.3 m
    // (3e-8 m each): 1e-3 of the largest correction.
    EXPECT_LT(worst, 1e-3 * largest);
}

TEST(PositionBasedFluidSolver, AkinciWallsHoldADamBreak) {
    setThreadCount(1);
    const double d = 0.025;
    test::TankBuilder tank(Vec3d(0, 0, 0), Vec3d(0.3, 0.3, 0.15), d);
    FluidSettings fs = settingsFor(d, Vec3d(0, -9.81, 0));
    fs.nu = 1e-3;
    fs.viscosity = true;
    FluidSystem sys(tank.fluid(Vec3d(0, 0, 0), Vec3d(0.1, 0.2, 0.15)),
                    tank.walls(static_cast<Real>(2 * d)),
                    sph::CubicSplineKernel(static_cast<Real>(2 * d)), {}, fs);
    PositionBasedFluidSolver::Settings s;
    s.vorticity = true;
    s.xsph = 0.01;
    PositionBasedFluidSolver solver(s, sys);
    long leaks = 0;
    for (int step = 0; step < 100; ++step) {
        const PressureStats st = solver.step(sys, 2e-3f);
        if (st.iterations < s.maxIterations) {
            EXPECT_LE(st.avgDensityError, s.maxDensityError) << "step " << step;
        }
        leaks += sys.countLeaks();
    }
    EXPECT_EQ(leaks, 0);
    const auto& x = sys.fluid().positions();
    for (std::size_t i = 0; i < x.size(); ++i) {
        const Vec3 p = x[i];
        ASSERT_TRUE(p.x() > 0 && p.x() < 0.3 && p.y() > 0 && p.y() < 0.3 && p.z() > 0 &&
                    p.z() < 0.15)
            << i << ": " << p.transpose();
    }
}

TEST(PositionBasedFluidSolver, SameFieldsForOneAndTwoThreads) {
    std::vector<Real> out[2];
    for (int threads : {1, 2}) {
        setThreadCount(threads);
        FluidSystem sys = freeBlock(0.96 * 0.05);
        PositionBasedFluidSolver::Settings s;
        s.tensileInstability = true;
        s.vorticity = true;
        s.xsph = 0.01;
        PositionBasedFluidSolver solver(s, sys);
        for (int step = 0; step < 3; ++step) {
            solver.step(sys, 1e-3f);
        }
        for (std::size_t i = 0; i < sys.fluid().size(); ++i) {
            out[threads - 1].push_back(sys.fluid().positions()[i].x());
            out[threads - 1].push_back(sys.fluid().vector("U")[i].y());
        }
    }
    setThreadCount(1);
    EXPECT_EQ(out[0], out[1]);
}

TEST(PositionBasedFluidSolver, ReadsItsDictionaryAndNamesBadEntries) {
    FluidSystem sys = freeBlock(0.05);
    const auto read = [&](const std::string& text) {
        return PositionBasedFluidSolver(
            Dictionary::parse("p { type PBF; " + text + " }", "sphSolution").subDict("p"), sys);
    };
    const auto s = read(
        "relaxation 1e-3; tensileInstability on; k 0.2; n 3; deltaQ 0.1; "
        "xsph 0.02; vorticity on; epsilon 0.5; maxIterations 9;");
    EXPECT_EQ(s.settings().relaxation, 1e-3);
    EXPECT_TRUE(s.settings().tensileInstability);
    EXPECT_EQ(s.settings().k, 0.2);
    EXPECT_EQ(s.settings().n, 3);
    EXPECT_EQ(s.settings().deltaQ, 0.1);
    EXPECT_EQ(s.settings().xsph, 0.02);
    EXPECT_TRUE(s.settings().vorticity);
    EXPECT_EQ(s.settings().epsilon, 0.5);
    EXPECT_EQ(s.settings().maxIterations, 9);
    // D0 = 1 / (2 k dt^2) of PCISPH's prototype.
    EXPECT_NEAR(s.prototypeGradientNorm() * 2 *
                    PredictiveCorrectiveSolver::prototypeStiffness(sys.kernel(), 0.05,
                                                                   kRho0 * 1.25e-4, kRho0),
                1.0, 1e-6);
    try {
        read("deltaQ 1.5;");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("deltaQ"), std::string::npos) << e.what();
    }
    EXPECT_THROW(read("errorNorm l2;"), Error);
    EXPECT_THROW(read("xsph 2;"), Error);
}

}  // namespace
}  // namespace spindrift::solvers
