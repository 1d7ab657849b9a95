// GCC 12 reports a false -Wmaybe-uninitialized inside _mm512_extractf64x4_pd when it
// inlines Eigen's AVX-512 double reductions (norms, the SVD); before any include, as the
// intrinsics' header comes with Eigen/Core.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "solvers/IncompressibleSphSolver.h"

#include "TankBuilder.h"
#include "core/Parallel.h"
#include "solvers/FluidSystem.h"
#include "solvers/PressurePoissonMatrix.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace spindrift::solvers {
namespace {

constexpr double kG = 9.81;
constexpr double kRho0 = 1000;
constexpr double kD = 0.025;

using Solver = IncompressibleSphSolver;

// A block of fluid in a closed box tank (TankBuilder), its particles moved by up to
// `jitter` spacings and given random velocities up to `speed` (m/s), so that densities,
// neighbourhoods and the source vary from particle to particle; masses `squeeze` times
// rho0 d^3 compress it. Neighbours, densities and non-pressure accelerations are current.
std::unique_ptr<FluidSystem> makeBlock(const Vec3d& tankHi,
                                       const Vec3d& fluidHi,
                                       double jitter,
                                       double speed,
                                       double squeeze = 1.0,
                                       unsigned seed = 7) {
    setThreadCount(1);  // ctest runs test processes side by side on two cores
    test::TankBuilder tank(Vec3d(0, 0, 0), tankHi, kD);
    const Real H = static_cast<Real>(2 * kD);
    sph::ParticleSet fluid = tank.fluid(Vec3d(0, 0, 0), fluidHi);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    auto& x = fluid.positions();
    auto& v = fluid.vector("U");
    for (std::size_t i = 0; i < fluid.size(); ++i) {
        x.set(i, x[i] + Vec3(Real(jitter * kD * u(rng)), Real(jitter * kD * u(rng)),
                             Real(jitter * kD * u(rng))));
        v.set(i, Vec3(Real(speed * u(rng)), Real(speed * u(rng)), Real(speed * u(rng))));
    }
    FluidSettings s;
    s.restDensity = kRho0;
    s.mass = squeeze * kRho0 * kD * kD * kD;
    s.spacing = kD;
    s.gravity = Vec3d(0, -kG, 0);
    s.nu = 1e-3;
    auto system =
        std::make_unique<FluidSystem>(std::move(fluid), tank.walls(H), sph::CubicSplineKernel(H),
                                      sph::NeighbourSearchSettings{}, s);
    system->updateNeighbours();
    system->computeDensities(system->fluid().scalar("rho"));
    system->computeNonPressureAccelerations(system->fluid().scalar("rho"),
                                            system->fluid().vector("a"));
    return system;
}

Solver::Settings settingsFor(Solver::Laplacian l, Solver::LinearSolver s, bool clamp = true) {
    Solver::Settings out;
    out.laplacian = l;
    out.linearSolver = s;
    out.clampPressure = clamp;
    out.tolerance = 1e-10;
    out.maxIterations = 5000;
    return out;
}

double maxAbs(const Eigen::VectorXd& v) {
    return v.cwiseAbs().maxCoeff();
}

TEST(IncompressibleSphSolver, AssembledIisphMatrixIsTheMatrixFreeOperator) {
    // G p = dt^2 a_p (FluidSystem::addPressureAccelerations), D dx = the density change of
    // the displacements dx by FluidSystem::predictDensities (static walls), and so A p = D G
    // p, for random pressures on a jittered block touching the walls.
    auto system = makeBlock(Vec3d(0.2, 0.25, 0.2), Vec3d(0.2, 0.15, 0.2), 0.2, 0.1);
    const auto& rho = system->fluid().scalar("rho");
    const auto n = static_cast<Index>(system->size());
    const double dt = 2e-3;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0, 2000);
    std::vector<Real> p(static_cast<std::size_t>(n));
    Eigen::VectorXd pd(n);
    for (Index i = 0; i < n; ++i) {
        p[i] = static_cast<Real>(u(rng));
        pd[i] = p[i];
    }
    sph::VectorField ap(static_cast<std::size_t>(n));
    system->addPressureAccelerations(p, rho, ap);
    sph::VectorField dx(static_cast<std::size_t>(n));
    Eigen::VectorXd dxd(3 * n);
    for (Index i = 0; i < n; ++i) {
        const Vec3 d = Real(dt * dt) * ap[i];
        dx.set(i, d);
        dxd.segment<3>(3 * i) = d.cast<double>();
    }
    std::vector<Real> zero(static_cast<std::size_t>(n), 0), drho;
    system->predictDensities(zero, dx, 1, drho);
    Eigen::VectorXd drhod(n);
    for (Index i = 0; i < n; ++i) {
        drhod[i] = drho[i];
    }

    const auto G = PressurePoissonMatrix::gradient(*system, rho, dt);
    const auto D = PressurePoissonMatrix::divergence(*system);
    const auto A = PressurePoissonMatrix::iisph(*system, rho, dt);
    ASSERT_EQ(G.rows(), 3 * n);
    ASSERT_EQ(D.cols(), 3 * n);
    // The references sum ~30 float terms with cancellation (|sum| a few % of the largest
    // term); 1e-4 of the largest result covers that, while one wrong coefficient (the walls'
    // factor 2, a rho_j for rho_i) changes rows by O(1).
    const Eigen::VectorXd Gp = G * pd;
    EXPECT_LT(maxAbs(Gp - dxd), 1e-4 * maxAbs(dxd));
    const Eigen::VectorXd Ddx = D * dxd;
    EXPECT_LT(maxAbs(Ddx - drhod), 1e-4 * maxAbs(drhod));
    const Eigen::VectorXd Ap = A * pd;
    EXPECT_LT(maxAbs(Ap - drhod), 1e-4 * maxAbs(drhod));
    // Not symmetric (the walls' 2 p_i in G against dx_i in D, 1/rho_j^2 on the columns).
    const PressurePoissonMatrix::Matrix At = A.transpose();
    EXPECT_GT((A - At).norm(), 1e-3 * A.norm());
}

TEST(IncompressibleSphSolver, BrookshawMatrixIsTheSphLaplacian) {
    auto system = makeBlock(Vec3d(0.3, 0.3, 0.3), Vec3d(0.3, 0.3, 0.3), 0.0, 0.0);
    const auto& rho = system->fluid().scalar("rho");
    const auto& x = system->fluid().positions();
    const auto n = static_cast<Index>(system->size());
    const double dt = 2e-3;
    std::vector<double> volume;
    const auto A = PressurePoissonMatrix::brookshaw(*system, rho, dt, volume);

    // Brute force over all pairs: dt^2 2 sum_j V_j (p_i - p_j) x_ij . grad W_ij / (r^2 +
    // 0.01 h^2) for a random p.
    const sph::CubicSplineKernel k(static_cast<Real>(2 * kD));
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1000, 1000);
    Eigen::VectorXd p(n), quadratic(n);
    for (Index i = 0; i < n; ++i) {
        p[i] = u(rng);
        quadratic[i] = double(x[i].y()) * x[i].y();
    }
    Eigen::VectorXd reference = Eigen::VectorXd::Zero(n);
    for (Index i = 0; i < n; ++i) {
        for (Index j = 0; j < n; ++j) {
            const Vec3 r = x[i] - x[j];
            const double r2 = r.squaredNorm();
            if (j == i || r2 >= double(k.support()) * k.support()) {
                continue;
            }
            const double eps = 0.01 * double(k.h()) * k.h();
            reference[i] += dt * dt * 2 * (system->mass() / rho[j]) * (p[i] - p[j]) *
                            double(k.gradFactor(std::sqrt(Real(r2)))) * r2 / (r2 + eps);
        }
    }
    // Float kernel values, double sums: 1e-5 of the largest row.
    EXPECT_LT(maxAbs(A * p - reference), 1e-5 * maxAbs(reference));

    // V_i A_ij = V_j A_ji: the scaled matrix is symmetric, as CHOLMOD and CG need.
    double asym = 0;
    for (Index i = 0; i < n; ++i) {
        for (PressurePoissonMatrix::Matrix::InnerIterator it(A, i); it; ++it) {
            asym = std::max(
                asym, std::abs(volume[i] * it.value() - volume[it.col()] * A.coeff(it.col(), i)));
        }
    }
    EXPECT_LT(asym, 1e-12 * volume[0] * std::abs(A.coeff(0, 0)));

    // The Laplacian of y^2 is 2, at the particles a full support from the fluid's faces.
    // The lattice sum differs from the integral it stands for by the lattice's
    // quadrature error with h = d (measured: 2-3%); 5% is the bound.
    const Eigen::VectorXd lap = A * quadratic / (dt * dt);
    int interior = 0;
    for (Index i = 0; i < n; ++i) {
        const Vec3 xi = x[i];
        const double lo = 2 * kD + kD, hi = 0.3 - 3 * kD;
        if ((xi.array() > Real(lo)).all() && (xi.array() < Real(hi)).all()) {
            EXPECT_NEAR(lap[i], 2.0, 0.1) << i;
            ++interior;
        }
    }
    EXPECT_GE(interior, 27);
}

// The reduced matrix of the last solve (its unknowns: the particles not held at p = 0) and
// its 2-norm condition number, from the dense singular values.
double conditionOfLastSolve(Solver& solver, const FluidSystem& system, Real dt) {
    PressurePoissonMatrix::Matrix A;
    std::vector<double> b, volume;
    solver.assemble(system, system.fluid().scalar("rho"), system.fluid().vector("a"), dt, A, b,
                    volume);
    const auto& fixed = solver.dirichlet();
    std::vector<Index> index(fixed.size());
    Index unknowns = 0;
    for (std::size_t i = 0; i < fixed.size(); ++i) {
        index[i] = fixed[i] ? -1 : unknowns++;
    }
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(unknowns, unknowns);
    for (Index i = 0; i < A.rows(); ++i) {
        for (PressurePoissonMatrix::Matrix::InnerIterator it(A, i); it; ++it) {
            if (index[i] >= 0 && index[it.col()] >= 0) {
                M(index[i], index[it.col()]) = (volume.empty() ? 1.0 : volume[i]) * it.value();
            }
        }
    }
    const Eigen::VectorXd s = Eigen::BDCSVD<Eigen::MatrixXd>(M).singularValues();
    return s.maxCoeff() / s.minCoeff();
}

// Each linear solver on the same state; the pressures by particle and the solve's report.
struct Solved {
    std::vector<Real> p;
    double residual = 0;
    double condition = 0;
};

Solved solveWith(FluidSystem& system, const Solver::Settings& settings, Real dt) {
    Solver solver(settings);
    auto& p = system.fluid().scalar("p");
    std::fill(p.begin(), p.end(), Real(0));
    solver.solvePressure(system, dt);
    Solved out;
    out.p = p;
    out.residual = solver.lastSolve().relativeResidual;
    out.condition = conditionOfLastSolve(solver, system, dt);
    return out;
}

// |p - q| / |p| against the bound a residual allows: x - x* = M^-1 r, so the relative
// error is at most cond(M) (r_p + r_q) (relative residuals), plus the pressures' rounding to
// float (2^-24 relative each, 1e-6 with margin).
void expectSamePressures(const Solved& a, const Solved& b, const char* what) {
    double diff = 0, norm = 0;
    for (std::size_t i = 0; i < a.p.size(); ++i) {
        diff += double(a.p[i] - b.p[i]) * (a.p[i] - b.p[i]);
        norm += double(a.p[i]) * a.p[i];
    }
    ASSERT_GT(norm, 0);
    const double bound = a.condition * (a.residual + b.residual) + 1e-6;
    EXPECT_LT(std::sqrt(diff / norm), bound)
        << what << ": cond " << a.condition << ", residuals " << a.residual << ", " << b.residual;
    // The solvers converged for real: the bound itself says the pressures agree to 0.1%.
    EXPECT_LT(bound, 1e-3) << what;
}

TEST(IncompressibleSphSolver, LinearSolversGiveTheSamePressure) {
    // A jittered, moving block with a free surface (clamping on: the rounds must also agree).
    auto system = makeBlock(Vec3d(0.2, 0.3, 0.2), Vec3d(0.2, 0.15, 0.2), 0.15, 0.2);
    const Real dt = 2e-3;
    using L = Solver::LinearSolver;
    const Solved cholmod =
        solveWith(*system, settingsFor(Solver::Laplacian::brookshaw, L::cholmod), dt);
    const Solved umfpack =
        solveWith(*system, settingsFor(Solver::Laplacian::brookshaw, L::umfpack), dt);
    const Solved cg =
        solveWith(*system, settingsFor(Solver::Laplacian::brookshaw, L::conjugateGradient), dt);
    const Solved bicg =
        solveWith(*system, settingsFor(Solver::Laplacian::brookshaw, L::biCGSTAB), dt);
    expectSamePressures(cholmod, umfpack, "brookshaw: umfpack");
    expectSamePressures(cholmod, cg, "brookshaw: conjugateGradient");
    expectSamePressures(cholmod, bicg, "brookshaw: biCGSTAB");

    const Solved lu = solveWith(*system, settingsFor(Solver::Laplacian::iisph, L::umfpack), dt);
    const Solved iisphBicg =
        solveWith(*system, settingsFor(Solver::Laplacian::iisph, L::biCGSTAB), dt);
    expectSamePressures(lu, iisphBicg, "iisph: biCGSTAB");
}

TEST(IncompressibleSphSolver, ClampingHoldsNegativePressuresAtZero) {
    // 3% expanded (masses 0.97 rho0 d^3): the source asks for tension in much of the block.
    auto system = makeBlock(Vec3d(0.2, 0.3, 0.2), Vec3d(0.2, 0.15, 0.2), 0.15, 0.2, 0.97);
    const Real dt = 2e-3;
    for (const auto laplacian : {Solver::Laplacian::iisph, Solver::Laplacian::brookshaw}) {
        SCOPED_TRACE(laplacian == Solver::Laplacian::iisph ? "iisph" : "brookshaw");
        Solver free(settingsFor(laplacian, Solver::LinearSolver::umfpack, false));
        free.solvePressure(*system, dt);
        const auto& p = system->fluid().scalar("p");
        // Unclamped, the surface's density deficit pulls: some pressures are negative.
        ASSERT_LT(*std::min_element(p.begin(), p.end()), 0);

        Solver clamped(settingsFor(laplacian, Solver::LinearSolver::umfpack, true));
        clamped.solvePressure(*system, dt);
        EXPECT_GE(*std::min_element(p.begin(), p.end()), 0);
        EXPECT_GT(clamped.lastSolve().rounds, 1);
        // Converged: the last round found no new negative pressure within the rounds.
        EXPECT_LT(clamped.lastSolve().rounds, clamped.settings().clampRounds);
        // Where p > 0 the equation holds: A p = b on the unknowns (residual of the last
        // round, a direct solve: round-off only).
        EXPECT_LT(clamped.lastSolve().relativeResidual, 1e-9);
    }
}

TEST(IncompressibleSphSolver, ClampingStartsFromTheLastActiveSetAndReachesTheSamePressure) {
    auto system = makeBlock(Vec3d(0.2, 0.3, 0.2), Vec3d(0.2, 0.15, 0.2), 0.15, 0.2, 0.97);
    const Real dt = 2e-3;
    Solver solver(settingsFor(Solver::Laplacian::iisph, Solver::LinearSolver::umfpack, true));
    auto& p = system->fluid().scalar("p");
    std::fill(p.begin(), p.end(), Real(0));
    solver.solvePressure(*system, dt);  // from an empty set: several rounds
    const int coldRounds = solver.lastSolve().rounds;
    ASSERT_GT(coldRounds, 1);
    const std::vector<Real> cold(p.begin(), p.end());
    // Again on the same state: the field p holds the set the first solve ended with, so one
    // solve finds it unchanged, and it is the same complementarity solution.
    solver.solvePressure(*system, dt);
    EXPECT_EQ(solver.lastSolve().rounds, 1);
    double largest = 0, diff = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        largest = std::max(largest, double(std::abs(cold[i])));
        diff = std::max(diff, double(std::abs(p[i] - cold[i])));
    }
    // The same reduced matrix factored again: float storage of p is the only difference.
    EXPECT_LT(diff, 1e-6 * largest);
}

TEST(IncompressibleSphSolver, ReadsItsDictionaryAndRejectsMismatchedSolvers) {
    auto system = makeBlock(Vec3d(0.1, 0.1, 0.1), Vec3d(0.1, 0.05, 0.1), 0, 0);
    {
        const Dictionary d = Dictionary::parse(
            "type ISPH; laplacian brookshaw; source velocityDivergence; linearSolver "
            "conjugateGradient; tolerance 1e-6; maxIterations 50; clampPressure off; "
            "freeSurfaceDensity 0.95;");
        const auto solver = pressureSolvers().create(d, *system);
        const auto& s = dynamic_cast<const Solver&>(*solver).settings();
        EXPECT_EQ(s.laplacian, Solver::Laplacian::brookshaw);
        EXPECT_EQ(s.source, Solver::Source::velocityDivergence);
        EXPECT_EQ(s.linearSolver, Solver::LinearSolver::conjugateGradient);
        EXPECT_DOUBLE_EQ(s.tolerance, 1e-6);
        EXPECT_EQ(s.maxIterations, 50);
        EXPECT_FALSE(s.clampPressure);
        EXPECT_DOUBLE_EQ(s.freeSurfaceDensity, 0.95);
    }
    {
        const auto solver = pressureSolvers().create(Dictionary::parse("type ISPH;"), *system);
        const auto& s = dynamic_cast<const Solver&>(*solver).settings();
        EXPECT_EQ(s.laplacian, Solver::Laplacian::iisph);
        EXPECT_EQ(s.linearSolver, Solver::LinearSolver::umfpack);
        EXPECT_TRUE(s.clampPressure);
    }
    const auto message = [&](const std::string& text) {
        try {
            pressureSolvers().create(Dictionary::parse(text, "sphSolution"), *system);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message("type ISPH;\nlinearSolver cholmod;"),
              "sphSolution:2: linearSolver: expected umfpack or biCGSTAB for laplacian iisph (its "
              "matrix D G is not symmetric), found 'cholmod' (which needs laplacian brookshaw)");
    EXPECT_EQ(message("type ISPH; linearSolver superLU;"),
              "sphSolution:1: linearSolver: unknown 'superLU'; valid: biCGSTAB, cholmod, "
              "conjugateGradient, umfpack");
    EXPECT_EQ(message("type ISPH; freeSurfaceDensity 1.5;"),
              "sphSolution:1: freeSurfaceDensity: expected a fraction of the rest density in (0, "
              "1], found number 1.5");
}

}  // namespace
}  // namespace spindrift::solvers
