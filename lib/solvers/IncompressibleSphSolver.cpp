// GCC 12 reports a false -Wmaybe-uninitialized inside _mm512_extractf64x4_pd when it
// inlines Eigen's AVX-512 double reductions (the norms and dot products of the solve and of
// ConjugateGradient and BiCGSTAB; the intrinsic's undefined lane is discarded by design).
// Before any include, as the intrinsics' header comes with Eigen/Core.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "solvers/IncompressibleSphSolver.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "core/Stopwatch.h"
#include "solvers/FluidSystem.h"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/UmfPackSupport>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace spindrift::solvers {

namespace {

using Matrix = PressurePoissonMatrix::Matrix;
using Vector = Eigen::VectorXd;

// The states of a particle in the solve (IncompressibleSphSolver::dirichlet()).
constexpr char kFree = 0;     // an unknown
constexpr char kClamped = 1;  // held at p = 0 because its pressure came out negative
constexpr char kHeld = 2;     // held at p = 0: isolated, free surface (brookshaw), pinned

bool symmetricSolver(IncompressibleSphSolver::LinearSolver s) {
    return s == IncompressibleSphSolver::LinearSolver::cholmod ||
           s == IncompressibleSphSolver::LinearSolver::conjugateGradient;
}

bool directSolver(IncompressibleSphSolver::LinearSolver s) {
    return s == IncompressibleSphSolver::LinearSolver::umfpack ||
           s == IncompressibleSphSolver::LinearSolver::cholmod;
}

// The rows and columns of the unknowns (index[i] >= 0) of A, each row times scale[i] when
// `scale` is given: the system left once the Dirichlet particles' p = 0 is put in.
Matrix reduce(const Matrix& A,
              const std::vector<Index>& index,
              Index unknowns,
              const std::vector<double>* scale) {
    const auto n = static_cast<Index>(index.size());
    std::vector<int> count(static_cast<std::size_t>(unknowns) + 1, 0);
    parallelFor(0, n, [&](std::int64_t i) {
        if (index[i] < 0) {
            return;
        }
        int c = 0;
        for (Matrix::InnerIterator it(A, static_cast<Index>(i)); it; ++it) {
            c += index[it.col()] >= 0;
        }
        count[index[i] + 1] = c;
    });
    for (Index k = 0; k < unknowns; ++k) {
        count[k + 1] += count[k];
    }
    Matrix M(unknowns, unknowns);
    M.resizeNonZeros(count[unknowns]);
    std::copy(count.begin(), count.end(), M.outerIndexPtr());
    int* inner = M.innerIndexPtr();
    double* value = M.valuePtr();
    parallelFor(0, n, [&](std::int64_t i) {
        const Index k = index[i];
        if (k < 0) {
            return;
        }
        const double s = scale ? (*scale)[i] : 1.0;
        int at = count[k];
        // index[] is increasing over the unknowns, so the columns stay sorted.
        for (Matrix::InnerIterator it(A, static_cast<Index>(i)); it; ++it) {
            const Index c = index[it.col()];
            if (c >= 0) {
                inner[at] = c;
                value[at++] = s * it.value();
            }
        }
    });
    return M;
}

// Pins (fixes to p = 0) one particle, the least dense, of every group of connected unknowns
// with no Dirichlet neighbour: a group enclosed by walls alone has its pressure fixed only
// up to a constant (the Brookshaw matrix's rows sum to zero there). Returns the count.
Index pinEnclosedGroups(const Matrix& A, const std::vector<Real>& rho, std::vector<char>& fixed) {
    const auto n = static_cast<Index>(fixed.size());
    std::vector<char> seen(fixed.size(), 0);
    std::vector<Index> stack, group;
    Index pinned = 0;
    for (Index start = 0; start < n; ++start) {
        if (fixed[start] || seen[start]) {
            continue;
        }
        bool anchored = false;
        group.clear();
        stack.assign(1, start);
        seen[start] = 1;
        while (!stack.empty()) {
            const Index i = stack.back();
            stack.pop_back();
            group.push_back(i);
            for (Matrix::InnerIterator it(A, i); it; ++it) {
                const auto j = static_cast<Index>(it.col());
                if (j == i || it.value() == 0) {
                    continue;
                }
                if (fixed[j]) {
                    anchored = true;
                } else if (!seen[j]) {
                    seen[j] = 1;
                    stack.push_back(j);
                }
            }
        }
        if (!anchored) {
            const Index lightest = *std::min_element(
                group.begin(), group.end(), [&](Index a, Index b) { return rho[a] < rho[b]; });
            fixed[lightest] = kHeld;
            ++pinned;
        }
    }
    return pinned;
}

}  // namespace

std::string linearSolverName(IncompressibleSphSolver::LinearSolver s) {
    switch (s) {
        case IncompressibleSphSolver::LinearSolver::umfpack:
            return "umfpack";
        case IncompressibleSphSolver::LinearSolver::cholmod:
            return "cholmod";
        case IncompressibleSphSolver::LinearSolver::conjugateGradient:
            return "conjugateGradient";
        case IncompressibleSphSolver::LinearSolver::biCGSTAB:
            return "biCGSTAB";
    }
    return "?";
}

IncompressibleSphSolver::IncompressibleSphSolver(const Settings& settings) : settings_(settings) {
    if (settings_.laplacian == Laplacian::iisph && symmetricSolver(settings_.linearSolver)) {
        throw Error("ISPH: linearSolver " + linearSolverName(settings_.linearSolver) +
                    " needs a symmetric matrix (laplacian brookshaw); laplacian iisph's D G is "
                    "not symmetric: use umfpack or biCGSTAB");
    }
}

IncompressibleSphSolver::IncompressibleSphSolver(const Dictionary& d, const FluidSystem& system) {
    (void)system;
    Settings s;
    s.laplacian = d.getChoiceOrDefault<Laplacian>(
        "laplacian", Laplacian::iisph,
        {{"iisph", Laplacian::iisph}, {"brookshaw", Laplacian::brookshaw}});
    s.source = d.getChoiceOrDefault<Source>("source", Source::densityInvariant,
                                            {{"densityInvariant", Source::densityInvariant},
                                             {"velocityDivergence", Source::velocityDivergence}});
    s.linearSolver = d.getChoiceOrDefault<LinearSolver>(
        "linearSolver",
        s.laplacian == Laplacian::iisph ? LinearSolver::umfpack : LinearSolver::cholmod,
        {{"umfpack", LinearSolver::umfpack},
         {"cholmod", LinearSolver::cholmod},
         {"conjugateGradient", LinearSolver::conjugateGradient},
         {"biCGSTAB", LinearSolver::biCGSTAB}});
    if (s.laplacian == Laplacian::iisph && symmetricSolver(s.linearSolver)) {
        throw Error::at(d.location("linearSolver"), d.scopedKey("linearSolver"),
                        "expected umfpack or biCGSTAB for laplacian iisph (its matrix D G is not "
                        "symmetric), found '" +
                            linearSolverName(s.linearSolver) +
                            "' (which needs laplacian brookshaw)");
    }
    s.tolerance = d.getCheckOrDefault<double>(
        "tolerance", 1e-8, [](double v) { return v > 0 && v < 1; },
        "a relative residual in (0, 1)");
    s.maxIterations = d.getCheckOrDefault<int>(
        "maxIterations", 1000, [](int v) { return v > 0; }, "an iteration count > 0");
    s.clampPressure = d.getOrDefault<bool>("clampPressure", true);
    s.clampRounds = d.getCheckOrDefault<int>(
        "clampRounds", 8, [](int v) { return v > 0; }, "a number of solves > 0");
    s.freeSurfaceDensity = d.getCheckOrDefault<double>(
        "freeSurfaceDensity", 0.98, [](double v) { return v > 0 && v <= 1; },
        "a fraction of the rest density in (0, 1]");
    s.densityRelaxation = d.getCheckOrDefault<double>(
        "densityRelaxation", 1.0, [](double v) { return v > 0 && v <= 1; }, "a fraction in (0, 1]");
    s.boundaryPressure = d.getChoiceOrDefault<BoundaryPressure>(
        "boundaryPressure", BoundaryPressure::mirrored,
        {{"mirrored", BoundaryPressure::mirrored}, {"akinci", BoundaryPressure::akinci}});
    settings_ = s;
}

void IncompressibleSphSolver::assemble(const FluidSystem& system,
                                       const std::vector<Real>& rho,
                                       const sph::VectorField& a,
                                       Real dt,
                                       Matrix& A,
                                       std::vector<double>& b,
                                       std::vector<double>& volume) {
    const auto& u = system.fluid().vector("U");
    const Index n = system.size();
    velocity_.resize(static_cast<std::size_t>(n));
    {
        const Real *UX = u.x(), *UY = u.y(), *UZ = u.z();
        const Real *AX = a.x(), *AY = a.y(), *AZ = a.z();
        Real *VX = velocity_.x(), *VY = velocity_.y(), *VZ = velocity_.z();
        parallelFor(0, n, [&](std::int64_t i) {
            VX[i] = UX[i] + dt * AX[i];
            VY[i] = UY[i] + dt * AY[i];
            VZ[i] = UZ[i] + dt * AZ[i];
        });
    }
    // rho* of v* by the continuity equation (the survey's Algorithm 4, line 4).
    system.predictDensities(rho, velocity_, dt, predicted_);
    b.resize(static_cast<std::size_t>(n));
    const double rho0 = system.restDensity();
    // eq. 14 is rho - rho* (the velocity divergence), eq. 15 adds rho0 - rho (the density
    // error), in full or relaxed by alpha (Asai et al. 2012).
    const double alpha =
        settings_.source == Source::densityInvariant ? settings_.densityRelaxation : 0.0;
    parallelFor(0, n, [&](std::int64_t i) {
        b[i] = double(rho[i]) - double(predicted_[i]) + alpha * (rho0 - double(rho[i]));
    });
    const double wallFactor = settings_.boundaryPressure == BoundaryPressure::mirrored ? 2 : 1;
    gradient_ = PressurePoissonMatrix::gradient(system, rho, dt, wallFactor);
    if (settings_.laplacian == Laplacian::iisph) {
        A = PressurePoissonMatrix::divergence(system) * gradient_;
        volume.clear();
    } else {
        A = PressurePoissonMatrix::brookshaw(system, rho, dt, volume);
    }
}

void IncompressibleSphSolver::solvePressure(FluidSystem& system, Real dt) {
    info_ = SolveInfo{};
    auto& fluid = system.fluid();
    const auto& rho = fluid.scalar("rho");
    auto& pField = fluid.scalar("p");
    const auto n = static_cast<Index>(system.size());

    auto t0 = std::chrono::steady_clock::now();
    Matrix A;
    std::vector<double> b, volume;
    assemble(system, rho, fluid.vector("a"), dt, A, b, volume);
    info_.nonZeros = A.nonZeros();

    // Dirichlet particles: rows without any coupling (an isolated particle: nothing pushes
    // it), and for brookshaw the free surface and one particle of each enclosed group.
    std::vector<char>& fixed = fixed_;
    fixed.assign(static_cast<std::size_t>(n), 0);
    const bool brookshaw = settings_.laplacian == Laplacian::brookshaw;
    const double surface = settings_.freeSurfaceDensity * system.restDensity();
    parallelFor(0, n, [&](std::int64_t i) {
        bool coupled = false;
        for (Matrix::InnerIterator it(A, static_cast<Index>(i)); it; ++it) {
            coupled = coupled || (it.col() == i && it.value() != 0);
        }
        fixed[i] = !coupled || (brookshaw && rho[i] < surface) ? kHeld : kFree;
    });
    if (brookshaw) {
        info_.pinned = pinEnclosedGroups(A, rho, fixed);
    }
    // The active set starts where the last step's ended: the particles its pressures (the
    // field p, so that a restarted run starts alike) held at zero start clamped, and the
    // rounds below only correct the few that changed (a column at rest took 6.4 solves a
    // step from an empty set). A field without any pressure (the first step) starts empty.
    if (settings_.clampPressure &&
        std::any_of(pField.begin(), pField.end(), [](Real v) { return v > 0; })) {
        for (Index i = 0; i < n; ++i) {
            if (fixed[i] == kFree && !(pField[i] > 0)) {
                fixed[i] = kClamped;
            }
        }
    }
    // Brookshaw's -diag(V) A is symmetric positive definite; D G is used as it is.
    std::vector<double> scale;
    if (brookshaw) {
        scale.resize(volume.size());
        for (std::size_t i = 0; i < volume.size(); ++i) {
            scale[i] = -volume[i];
        }
    }
    info_.assemblyTime = secondsSince(t0);

    t0 = std::chrono::steady_clock::now();
    std::vector<double> p(pField.begin(), pField.end());
    std::vector<Index> index(static_cast<std::size_t>(n));
    for (int round = 0; round < settings_.clampRounds; ++round) {
        Index unknowns = 0;
        for (Index i = 0; i < n; ++i) {
            index[i] = fixed[i] != kFree ? -1 : unknowns++;
        }
        info_.unknowns = unknowns;
        info_.dirichlet = n - unknowns;
        ++info_.rounds;
        if (unknowns == 0) {
            std::fill(p.begin(), p.end(), 0.0);
            break;
        }
        const Matrix M = reduce(A, index, unknowns, brookshaw ? &scale : nullptr);
        Vector rhs(unknowns), guess(unknowns), x;
        for (Index i = 0; i < n; ++i) {
            if (index[i] >= 0) {
                rhs[index[i]] = (brookshaw ? scale[i] : 1.0) * b[i];
                guess[index[i]] = p[i];
            }
        }
        switch (settings_.linearSolver) {
            case LinearSolver::umfpack: {
                // Named: UMFPACK's solve reads the matrix the factorisation was given again.
                const Eigen::SparseMatrix<double> columns = M;
                Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu;
                lu.compute(columns);
                if (lu.info() != Eigen::Success) {
                    throw Error("ISPH: UMFPACK could not factor the " + std::to_string(unknowns) +
                                "-unknown pressure matrix (singular?)");
                }
                x = lu.solve(rhs);
                break;
            }
            case LinearSolver::cholmod: {
                Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt;
                const Eigen::SparseMatrix<double> columns = M;
                llt.compute(columns);
                if (llt.info() != Eigen::Success) {
                    throw Error("ISPH: CHOLMOD could not factor the " + std::to_string(unknowns) +
                                "-unknown pressure matrix (not positive definite)");
                }
                x = llt.solve(rhs);
                break;
            }
            case LinearSolver::conjugateGradient: {
                Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper> cg;
                cg.setTolerance(settings_.tolerance);
                cg.setMaxIterations(settings_.maxIterations);
                cg.compute(M);
                x = cg.solveWithGuess(rhs, guess);
                info_.iterations += static_cast<int>(cg.iterations());
                break;
            }
            case LinearSolver::biCGSTAB: {
                Eigen::BiCGSTAB<Matrix> bicg;
                bicg.setTolerance(settings_.tolerance);
                bicg.setMaxIterations(settings_.maxIterations);
                bicg.compute(M);
                x = bicg.solveWithGuess(rhs, guess);
                info_.iterations += static_cast<int>(bicg.iterations());
                break;
            }
        }
        const double norm = rhs.norm();
        info_.relativeResidual = norm > 0 ? (M * x - rhs).norm() / norm : 0.0;
        for (Index i = 0; i < n; ++i) {
            p[i] = index[i] >= 0 ? x[index[i]] : 0.0;
        }
        if (!settings_.clampPressure) {
            break;
        }
        // New negative pressures join the clamped set; a clamped particle that the others'
        // pressures leave compressed (rho* + (A p)_i > rho0, i.e. (A p)_i > b_i) leaves it,
        // as IISPH's projected Jacobi would raise its pressure again.
        bool changed = false;
        for (Index i = 0; i < n; ++i) {
            if (index[i] >= 0 && p[i] < 0) {
                fixed[i] = kClamped;
                changed = true;
            } else if (fixed[i] == kClamped) {
                double Ap = 0;
                for (Matrix::InnerIterator it(A, i); it; ++it) {
                    Ap += it.value() * p[it.col()];
                }
                if (Ap > b[i]) {
                    fixed[i] = kFree;
                    changed = true;
                }
            }
        }
        if (!changed) {
            break;
        }
    }
    for (Index i = 0; i < n; ++i) {
        pField[i] = static_cast<Real>(settings_.clampPressure ? std::max(p[i], 0.0) : p[i]);
    }
    info_.solveTime = secondsSince(t0);
}

PressureStats IncompressibleSphSolver::step(FluidSystem& system, Real dt) {
    PressureStats stats;
    auto [rho, p, a] = system.beginDensityStep(stats.neighbourSearchTime);
    auto& fluid = system.fluid();
    system.computeNonPressureAccelerations(rho, a);

    const auto t0 = std::chrono::steady_clock::now();
    solvePressure(system, dt);
    {
        // a_p = G p / dt^2: the gradient the matrix was built from, so the step applies the
        // pressure exactly as the equation assumed.
        const Vector pd = Eigen::Map<const Eigen::Matrix<Real, Eigen::Dynamic, 1>>(
                              p.data(), static_cast<Eigen::Index>(p.size()))
                              .cast<double>();
        const Vector dx = gradient_ * pd;
        const double inv = 1.0 / (double(dt) * dt);
        Real *AX = a.x(), *AY = a.y(), *AZ = a.z();
        parallelFor(0, system.size(), [&](std::int64_t i) {
            AX[i] += static_cast<Real>(inv * dx[3 * i]);
            AY[i] += static_cast<Real>(inv * dx[3 * i + 1]);
            AZ[i] += static_cast<Real>(inv * dx[3 * i + 2]);
        });
    }
    stats.pressureTime = secondsSince(t0);
    // A direct solve counts as one iteration per round, an iterative one its iterations.
    stats.iterations = directSolver(settings_.linearSolver) ? info_.rounds : info_.iterations;

    // The error reached: the density the corrected velocities would give by the continuity
    // equation (what the next step's positions will have, to first order in dt).
    const auto& u = fluid.vector("U");
    {
        const Real *UX = u.x(), *UY = u.y(), *UZ = u.z();
        const Real *AX = a.x(), *AY = a.y(), *AZ = a.z();
        Real *VX = velocity_.x(), *VY = velocity_.y(), *VZ = velocity_.z();
        parallelFor(0, system.size(), [&](std::int64_t i) {
            VX[i] = UX[i] + dt * AX[i];
            VY[i] = UY[i] + dt * AY[i];
            VZ[i] = UZ[i] + dt * AZ[i];
        });
    }
    system.predictDensities(rho, velocity_, dt, predicted_);
    const DensityError err = system.densityError(predicted_);
    stats.avgDensityError = err.average;
    stats.maxDensityError = err.maximum;
    system.integrate(a, dt);
    return stats;
}

std::string IncompressibleSphSolver::describe() const {
    std::ostringstream s;
    s << "ISPH (Algorithm 4): laplacian "
      << (settings_.laplacian == Laplacian::iisph ? "iisph (D G, as IISPH)" : "brookshaw")
      << ", source "
      << (settings_.source == Source::densityInvariant ? "densityInvariant (eq. 15)"
                                                       : "velocityDivergence (eq. 14)")
      << ", " << linearSolverName(settings_.linearSolver);
    if (!directSolver(settings_.linearSolver)) {
        s << " (tolerance " << settings_.tolerance << ", at most " << settings_.maxIterations
          << " iterations)";
    }
    s << ", clampPressure " << (settings_.clampPressure ? "on" : "off");
    if (settings_.laplacian == Laplacian::brookshaw) {
        s << ", free surface below " << settings_.freeSurfaceDensity << " rho0";
    }
    return s.str();
}

}  // namespace spindrift::solvers
