#include "solvers/PredictiveCorrectiveSolver.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "core/Stopwatch.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <utility>

namespace spindrift::solvers {

namespace {

// Particles per block of the deterministic error sum: large enough that the sequential
// sum over the blocks costs nothing, small enough to spread over the threads.
constexpr std::int64_t kErrorBlock = 2048;

}  // namespace

DensityError PredictiveCorrectiveSolver::densityError(std::span<const Real> rho, Real restDensity) {
    const auto n = static_cast<std::int64_t>(rho.size());
    const std::int64_t blocks = (n + kErrorBlock - 1) / kErrorBlock;
    struct Block {
        double sum = 0;
        Real max = 0;
    };
    std::vector<Block> partial(static_cast<std::size_t>(blocks));
    parallelFor(0, blocks, [&](std::int64_t b) {
        Block acc;
        const std::int64_t end = std::min(n, (b + 1) * kErrorBlock);
        for (std::int64_t i = b * kErrorBlock; i < end; ++i) {
            const Real e = std::max(rho[static_cast<std::size_t>(i)] - restDensity, Real(0));
            acc.sum += e;
            acc.max = std::max(acc.max, e);
        }
        partial[static_cast<std::size_t>(b)] = acc;
    });
    double sum = 0;
    Real mx = 0;
    for (const Block& b : partial) {
        sum += b.sum;
        mx = std::max(mx, b.max);
    }
    DensityError e;
    if (n > 0) {
        e.average = 100.0 * sum / (static_cast<double>(n) * restDensity);
        e.maximum = 100.0 * static_cast<double>(mx) / restDensity;
    }
    return e;
}

double PredictiveCorrectiveSolver::prototypeStiffness(const sph::Kernel& kernel,
                                                      double spacing,
                                                      double mass,
                                                      double restDensity) {
    return std::visit(
        [&](const auto& k) {
            const double H = k.support();
            const int reach = static_cast<int>(std::ceil(H / spacing));
            Vec3d sumGrad = Vec3d::Zero();
            double sumGrad2 = 0;
            for (int a = -reach; a <= reach; ++a) {
                for (int b = -reach; b <= reach; ++b) {
                    for (int c = -reach; c <= reach; ++c) {
                        const Vec3d x = spacing * Vec3d(a, b, c);
                        const double r = x.norm();
                        if (r == 0 || r >= H) {
                            continue;
                        }
                        const Vec3d g = static_cast<double>(k.gradFactor(static_cast<Real>(r))) * x;
                        sumGrad += g;
                        sumGrad2 += g.squaredNorm();
                    }
                }
            }
            const double denominator = sumGrad.squaredNorm() + sumGrad2;
            if (!(denominator > 0)) {
                throw Error("PCISPH: the kernel support " + std::to_string(H) +
                            " m holds no lattice neighbour at spacing " + std::to_string(spacing) +
                            " m");
            }
            // eq. (11): beta = 2 dt^2 m^2 / rho0^2, k = -1 / (beta (-|sum|^2 - sum |.|^2)).
            return restDensity * restDensity / (2 * mass * mass * denominator);
        },
        kernel);
}

PredictiveCorrectiveSolver::PredictiveCorrectiveSolver(const Settings& settings,
                                                       const FluidSystem& system)
    : settings_(settings)
    , prototypeK_(prototypeStiffness(system.kernel(),
                                     system.settings().spacing,
                                     system.settings().mass,
                                     system.settings().restDensity)) {
    settings_.check("PredictiveCorrectiveSolver");
}

namespace {

PredictiveCorrectiveSolver::Settings readSettings(const Dictionary& d,
                                                  PredictiveCorrectiveSolver::Stiffness s) {
    PredictiveCorrectiveSolver::Settings out;
    out.stiffness = s;
    out.read(d);
    return out;
}

}  // namespace

PredictiveCorrectiveSolver::PredictiveCorrectiveSolver(const Dictionary& dict,
                                                       const FluidSystem& system,
                                                       Stiffness stiffness)
    : PredictiveCorrectiveSolver(readSettings(dict, stiffness), system) {}

std::string PredictiveCorrectiveSolver::type() const {
    return settings_.stiffness == Stiffness::prototype ? "PCISPH" : "LPSPH";
}

std::string PredictiveCorrectiveSolver::describe() const {
    std::ostringstream s;
    s << type() << " (iterative EOS, Algorithm 3): maxDensityError " << settings_.maxDensityError
      << "% (" << settings_.normName() << "), " << settings_.minIterations << " to "
      << settings_.maxIterations << " iterations, ";
    if (settings_.stiffness == Stiffness::prototype) {
        s << "prototype stiffness k dt^2 = " << prototypeK_ << " m^2 (eq. 11)";
    } else {
        s << "local Poisson stiffness per particle (eq. 12)";
    }
    return s.str();
}

template <class K>
void PredictiveCorrectiveSolver::localStiffness(const K& kernel,
                                                const FluidSystem& system,
                                                Real dt) {
    const PairView pv = system.pairs();
    // The rest volume m / rho0: an SPH density's deficit at a free surface is missing
    // neighbours, not a larger particle.
    const Real volume = system.mass() / system.restDensity();
    const Real H = kernel.support();
    const Real invH = 1 / H;
    const Real inv4pi = Real(0.25) / std::numbers::pi_v<Real>;
    const Real invDt2 = 1 / (dt * dt);
    k_.resize(system.fluid().size());
    parallelFor(0, system.size(), [&](std::int64_t i) {
        // The particle's own sphere, where G is singular: int_0^a (1/r - 1/H) r^2 dr.
        const Real a = std::cbrt(Real(3) * volume * inv4pi);
        Real sum = std::max(a * a * Real(0.5) - a * a * a * invH / 3, Real(0));
        Real fluidSum = 0;
        pv.forFluid(i, [&](const NeighbourPair& ij) {
            const Real r = ij.r();
            if (r > 0) {
                fluidSum += 1 / r - invH;
            }
        });
        sum += inv4pi * volume * fluidSum;
        if (pv.coupled) {
            Real wallSum = 0;
            pv.forWalls(i, [&](const NeighbourPair& ib) {
                const Real r = ib.r();
                if (r > 0) {
                    wallSum += pv.volume[ib.j] * (1 / r - invH);
                }
            });
            sum += inv4pi * wallSum;
        }
        k_[i] = sum * invDt2;
    });
}

template <class K>
void PredictiveCorrectiveSolver::predictDensities(const K& kernel, const FluidSystem& system) {
    // The current lists over the predicted positions.
    const PairView pv = system.pairs().withPositions(positionPredicted_.x(), positionPredicted_.y(),
                                                     positionPredicted_.z());
    Real* out = rhoPredicted_.data();
    parallelFor(0, system.size(), [&](std::int64_t i) { out[i] = pv.density(i, kernel); });
}

PressureStats PredictiveCorrectiveSolver::step(FluidSystem& system, Real dt) {
    PressureStats stats;
    [[maybe_unused]] auto [rho, p, a] = system.beginDensityStep(stats.neighbourSearchTime);
    auto& fluid = system.fluid();
    const std::size_t n = fluid.size();
    const std::int64_t count = system.size();
    const Real rho0 = system.restDensity();

    system.computeNonPressureAccelerations(rho, accelerationNonPressure_);
    const auto start = std::chrono::steady_clock::now();

    if (settings_.stiffness == Stiffness::prototype) {
        k_.assign(n, static_cast<Real>(prototypeK_ / (double(dt) * double(dt))));
    } else {
        std::visit([&](const auto& k) { localStiffness(k, system, dt); }, system.kernel());
    }
    std::fill(p.begin(), p.end(), Real(0));
    restDensities_.assign(n, rho0);
    acceleration_.resize(n);
    velocityPredicted_.resize(n);
    positionPredicted_.resize(n);
    rhoPredicted_.resize(n);

    const auto& x = fluid.positions();
    const auto& u = fluid.vector("U");
    const Real *X = x.x(), *Y = x.y(), *Z = x.z();
    const Real *UX = u.x(), *UY = u.y(), *UZ = u.z();
    const Real *NX = accelerationNonPressure_.x(), *NY = accelerationNonPressure_.y(),
               *NZ = accelerationNonPressure_.z();
    Real *AX = acceleration_.x(), *AY = acceleration_.y(), *AZ = acceleration_.z();
    Real *VX = velocityPredicted_.x(), *VY = velocityPredicted_.y(), *VZ = velocityPredicted_.z();
    Real *PX = positionPredicted_.x(), *PY = positionPredicted_.y(), *PZ = positionPredicted_.z();
    Real* P = p.data();
    const Real* kk = k_.data();
    const Real* rs = rhoPredicted_.data();

    DensityError err;
    int iterations = 0;
    double best = std::numeric_limits<double>::infinity();
    bool restored = false;
    while (true) {
        // a = a_nonp + a_p(p), then v* = v + dt a, x* = x + dt v*.
        parallelFor(0, count, [&](std::int64_t i) {
            AX[i] = NX[i];
            AY[i] = NY[i];
            AZ[i] = NZ[i];
        });
        if (iterations > 0) {  // the first prediction has p = 0
            system.addPressureAccelerations(p, restDensities_, acceleration_);
        }
        parallelFor(0, count, [&](std::int64_t i) {
            VX[i] = UX[i] + dt * AX[i];
            VY[i] = UY[i] + dt * AY[i];
            VZ[i] = UZ[i] + dt * AZ[i];
            PX[i] = X[i] + dt * VX[i];
            PY[i] = Y[i] + dt * VY[i];
            PZ[i] = Z[i] + dt * VZ[i];
        });
        std::visit([&](const auto& k) { predictDensities(k, system); }, system.kernel());
        ++iterations;
        err = densityError(rhoPredicted_, rho0);
        const double measured = settings_.measure(err.average, err.maximum);
        if (restored ||
            (iterations >= settings_.minIterations && measured <= settings_.maxDensityError)) {
            break;
        }
        if (measured < best) {
            best = measured;
            bestPressure_.assign(p.begin(), p.end());
        }
        if (iterations >= settings_.maxIterations) {
            // Out of iterations: end in the pressure of the smallest error seen, not the last
            // one (where an iteration that stopped converging has wound the pressure up).
            if (!(measured > best)) {
                break;
            }
            std::copy(bestPressure_.begin(), bestPressure_.end(), p.begin());
            restored = true;
            continue;
        }
        // The signed error, so that an overshoot lowers the pressure again; p >= 0 keeps
        // the free surface from pulling (no tensile pressures).
        parallelFor(0, count, [&](std::int64_t i) {
            P[i] = std::max(P[i] + kk[i] * (rs[i] - rho0), Real(0));
        });
    }
    stats.iterations = iterations;
    stats.avgDensityError = err.average;
    stats.maxDensityError = err.maximum;

    // End in the state that was checked: the predicted one (swapped in, not copied).
    // Models that correct velocities (XSPH) need the integrator's order (velocity,
    // correction, position) instead.
    std::swap(fluid.vector("a"), acceleration_);
    std::swap(rho, rhoPredicted_);
    if (system.fluidModels().empty()) {
        std::swap(fluid.positions(), positionPredicted_);
        std::swap(fluid.vector("U"), velocityPredicted_);
    } else {
        system.integrate(fluid.vector("a"), dt);
    }
    stats.pressureTime = secondsSince(start);
    return stats;
}

}  // namespace spindrift::solvers
