// GCC 12 reports a false -Wmaybe-uninitialized inside _mm512_extractf64x4_pd when it
// inlines Eigen's AVX-512 double reductions (the SVD below); before any include, as the
// intrinsics' header comes with Eigen/Core.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "TankBuilder.h"
#include "core/Parallel.h"
#include "solvers/FluidSystem.h"
#include "solvers/IncompressibleSphSolver.h"
#include "solvers/PressurePoissonMatrix.h"
#include "solvers/PressureSolver.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace spindrift::solvers {
namespace {

constexpr double kRho0 = 1000;
constexpr double kD = 0.025;
constexpr double kDt = 2e-3;

// A squeezed block (masses 1.1 rho0 d^3, so the bulk is 10% compressed) with a free top in
// a closed box tank, jittered and stirred so that the source and the neighbourhoods vary;
// the same state every call.
std::unique_ptr<FluidSystem> squeezedBlock() {
    setThreadCount(1);  // ctest runs test processes side by side on two cores
    test::TankBuilder tank(Vec3d(0, 0, 0), Vec3d(0.15, 0.25, 0.15), kD);
    const Real H = static_cast<Real>(2 * kD);
    sph::ParticleSet fluid = tank.fluid(Vec3d(0, 0, 0), Vec3d(0.15, 0.15, 0.15));
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    auto& x = fluid.positions();
    auto& v = fluid.vector("U");
    for (std::size_t i = 0; i < fluid.size(); ++i) {
        x.set(i, x[i] + Real(0.1 * kD) * Vec3(Real(u(rng)), Real(u(rng)), Real(u(rng))));
        v.set(i, Real(0.2) * Vec3(Real(u(rng)), Real(u(rng)), Real(u(rng))));
    }
    FluidSettings s;
    s.restDensity = kRho0;
    s.mass = 1.1 * kRho0 * kD * kD * kD;
    s.spacing = kD;
    s.gravity = Vec3d(0, -9.81, 0);
    s.nu = 1e-3;
    return std::make_unique<FluidSystem>(std::move(fluid), tank.walls(H), sph::CubicSplineKernel(H),
                                         sph::NeighbourSearchSettings{}, s);
}

// The pressures after one step, by particle id.
std::vector<double> pressuresAfterStep(const std::string& dict, PressureStats* stats = nullptr) {
    auto system = squeezedBlock();
    const auto solver = pressureSolvers().create(Dictionary::parse(dict), *system);
    const PressureStats st = solver->step(*system, static_cast<Real>(kDt));
    if (stats) {
        *stats = st;
    }
    const auto& id = system->fluid().label("id");
    const auto& p = system->fluid().scalar("p");
    std::vector<double> out(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
        out[static_cast<std::size_t>(id[i])] = p[i];
    }
    return out;
}

TEST(IisphMatchesIsph, ConvergedPressureIsTheDirectSolution) {
    // Clamping off on both: the two then solve the same linear system D G p = rho0 - rho*
    // (IISPH's error is |rho - rho0| then, so the tolerance bounds the residual both ways).
    const double tolerance = 1e-4;  // % of rho0, average
    PressureStats iisphStats;
    const std::vector<double> iisph = pressuresAfterStep(
        "type IISPH; maxDensityError " + std::to_string(tolerance) +
            "; minIterations 2; maxIterations 40000; omega 0.5; clampPressure off; warmStart "
            "off;",
        &iisphStats);
    ASSERT_LE(iisphStats.avgDensityError, tolerance) << iisphStats.iterations << " iterations";
    // IISPH mirrors p_i onto the walls, as FluidSystem's pressure force does: ISPH is told
    // the same.
    const std::vector<double> isph = pressuresAfterStep(
        "type ISPH; laplacian iisph; linearSolver umfpack; clampPressure off; boundaryPressure "
        "mirrored;");
    ASSERT_EQ(iisph.size(), isph.size());

    // The bound the tolerance allows: IISPH stops with mean |r_i| <= eps rho0 for the
    // residual r = b - A p, and p - p* = A^-1 r, so |p - p*| <= |r| / sigma_min(A). The
    // residual Jacobi leaves is its slowest, smooth mode, whose rms is within 2 x its mean
    // modulus (a sine's ratio is 1.1): |r| <= 2 sqrt(N) eps rho0.
    auto system = squeezedBlock();
    system->updateNeighbours();
    auto& rho = system->fluid().scalar("rho");
    system->computeDensities(rho);
    const Eigen::MatrixXd A = Eigen::MatrixXd(PressurePoissonMatrix::iisph(*system, rho, kDt, 1.0));
    const double sigmaMin = Eigen::BDCSVD<Eigen::MatrixXd>(A).singularValues().minCoeff();
    const auto n = static_cast<double>(isph.size());
    const double residual = 2 * std::sqrt(n) * tolerance / 100 * kRho0;
    double diff = 0, norm = 0;
    for (std::size_t i = 0; i < isph.size(); ++i) {
        diff += (iisph[i] - isph[i]) * (iisph[i] - isph[i]);
        norm += isph[i] * isph[i];
    }
    const double bound = residual / sigmaMin / std::sqrt(norm);
    EXPECT_LT(std::sqrt(diff / norm), bound)
        << "IISPH: " << iisphStats.iterations << " iterations, " << iisphStats.avgDensityError
        << "%; sigma_min " << sigmaMin << ", |p| " << std::sqrt(norm);
    // The tolerance is tight enough to mean something: a few per cent at most.
    EXPECT_LT(bound, 0.05);
}

}  // namespace
}  // namespace spindrift::solvers
