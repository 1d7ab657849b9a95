#include "solvers/DivergenceFreeSolver.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "core/Stopwatch.h"
#include "solvers/FluidSystem.h"

#include <array>
#include <chrono>
#include <cmath>
#include <sstream>

namespace spindrift::solvers {

namespace {

// The walls push with the fluid particle's own stiffness mirrored onto them, in the
// symmetric form of the fluid pairs: dv_i gets -dt sum_b psi_b 2 q_i grad W_ib
// (FluidSystem's mirror; ImplicitIncompressibleSolver.cpp says why the one-sided form of
// Akinci et al. 2012, eq. 10, lets a resting column creep into lattice-cell walls). The
// continuity sum stays A + B (A, B the sums of m grad W_ij and psi_b grad W_ib), and
// alpha's denominator (A + 2B) . (A + B) + sum_j |m grad W_ij|^2 is taken at least at its
// one-sided value |A + B|^2 + ...: it vanishes for particles whose fluid sum opposes and
// outweighs their wall sum, and a particle of the 50k dam break then left at 90 m/s.

}  // namespace

DivergenceFreeSolver::DivergenceFreeSolver(Settings settings) : settings_(settings) {}

DivergenceFreeSolver::DivergenceFreeSolver(const Dictionary& d, const FluidSystem& system) {
    (void)system;
    const auto positive = [](double v) { return v > 0 && std::isfinite(v); };
    settings_.read(d);
    settings_.divergenceFree = d.getOrDefault<bool>("divergenceFree", true);
    settings_.maxDivergenceError =
        d.getCheckOrDefault<double>("maxDivergenceError", 0.1, positive, "a tolerance > 0 (%)");
    settings_.minIterationsV = d.getCheckOrDefault<int>(
        "minIterationsV", 1, [](int v) { return v >= 0; }, "an iteration count >= 0");
    settings_.maxIterationsV = d.getCheckOrDefault<int>(
        "maxIterationsV", 100, [&](int v) { return v >= std::max(settings_.minIterationsV, 1); },
        "an iteration count >= max(minIterationsV, 1)");
    settings_.warmStart = d.getOrDefault<bool>("warmStart", true);
}

void DivergenceFreeSolver::markNearMovingWalls(const FluidSystem& system, bool reset) {
    const PairView pv = system.pairs();
    const std::int64_t n = system.size();
    nearMoving_.resize(static_cast<std::size_t>(n));
    if (reset) {
        std::fill(nearMoving_.begin(), nearMoving_.end(), 0);
    }
    if (!pv.walls) {
        return;
    }
    const Index* body = system.boundary().label("body").data();
    const std::vector<Motion>& motions = system.bodyMotions();
    std::vector<unsigned char> moving(motions.size());
    for (std::size_t b = 0; b < motions.size(); ++b) {
        moving[b] = motions[b].moving();
    }
    parallelFor(0, n, [&](std::int64_t i) {
        unsigned char near = 0;
        pv.forWalls(i, [&](const NeighbourPair& ib) { near |= moving[body[ib.j]]; });
        nearMoving_[i] |= near;
    });
}

template <class K>
void DivergenceFreeSolver::prepare(const K& k, FluidSystem& system, const unsigned char* only) {
    auto& fluid = system.fluid();
    const PairView pv = system.pairs();
    Real* rho = fluid.scalar("rho").data();
    const Real m = pv.mass;
    const Real w0 = k.W0();
    const Real floor = Real(0.25) * system.latticeGradientSum();
    const std::size_t n = fluid.size();
    gradients_.resize(system.search().fluidNeighbours().indices().size(), n);
    const CachedPairGradients::Writer cache = gradients_.writer();
    wallRate_.resize(n);
    alpha_.resize(n);
    rate_.resize(n);
    q_.resize(n);
    kappaSum_.resize(n);
    excess_.resize(n);
    parallelFor(0, system.size(), [&](std::int64_t i) {
        if (only && !only[i]) {
            return;  // nothing it sums has changed since the last prepare
        }
        const Real ui = pv.UX[i], vi = pv.UY[i], wi = pv.UZ[i];
        CachedPairGradients::Sums sums;
        Real w = w0;   // sum_j W_ij, j = i included
        Real div = 0;  // sum_j m (v_i - v_j) . grad W_ij
        pv.forFluid(i, [&](const NeighbourPair& ij) {
            const Index j = ij.j;
            const Real r = ij.r();
            w += k.W(r);
            const Real f = m * k.gradFactor(r);
            const Real gx = f * ij.dx, gy = f * ij.dy, gz = f * ij.dz;
            cache.addFluid(sums, ij.slot, gx, gy, gz);
            div += (ui - pv.UX[j]) * gx + (vi - pv.UY[j]) * gy + (wi - pv.UZ[j]) * gz;
        });
        Real density = m * w;
        Real wall = 0;  // sum_b psi_b v_b . grad W_ib
        if (pv.coupled) {
            pv.forWalls(i, [&](const NeighbourPair& ib) {
                const Index b = ib.j;
                const Real r = ib.r();
                density += pv.psi[b] * k.W(r);
                const Real f = pv.psi[b] * k.gradFactor(r);
                const Real gx = f * ib.dx, gy = f * ib.dy, gz = f * ib.dz;
                CachedPairGradients::Writer::addWall(sums, gx, gy, gz);
                wall += pv.BUX[b] * gx + pv.BUY[b] * gy + pv.BUZ[b] * gz;
            });
        }
        wallRate_[i] = wall;
        rho[i] = density;
        // eq. (12) [BK17]
        alpha_[i] = density / cache.store(i, sums, floor);
        rate_[i] = div + ui * sums.bx + vi * sums.by + wi * sums.bz - wall;
    });
    prepared_ = true;
    preparedFor_ = &system;
    preparedChanges_ = system.particleChanges();
    preparedUpdate_ = system.search().updates();
}

template <bool Predicted>
void DivergenceFreeSolver::densityRates(const FluidSystem& system, Real dt) {
    const PairView pv = system.pairs();
    const Real *UX = pv.UX, *UY = pv.UY, *UZ = pv.UZ;
    const auto& a = system.fluid().vector("a");
    const Real *AX = a.x(), *AY = a.y(), *AZ = a.z();
    // Predicted: the velocities v* + dt a_p of the density solve, formed on the fly.
    const Real h = Predicted ? dt : Real(0);
    parallelFor(0, system.size(), [&](std::int64_t i) {
        // D rho_i / Dt = sum_j m (v_i - v_j) . grad W_ij + sum_b psi_b (v_i - v_b) . grad
        // W_ib = v_i . sumGrad_i - sum_j v_j . m grad W_ij - wallRate_i.
        rate_[i] = gradients_.divergence(pv, i, [&](Index j) {
            return std::array<Real, 3>{UX[j] + h * AX[j], UY[j] + h * AY[j], UZ[j] + h * AZ[j]};
        }) - wallRate_[i];
    });
}

template <bool Predicted>
void DivergenceFreeSolver::correctVelocities(FluidSystem& system, Real dt) {
    auto& fluid = system.fluid();
    // Predicted: the correction goes into the acceleration (v* = v + dt a stays implicit);
    // else into the velocities.
    auto& target = Predicted ? fluid.vector("a") : fluid.vector("U");
    Real *TX = target.x(), *TY = target.y(), *TZ = target.z();
    const PairView pv = system.pairs();
    const Real scale = Predicted ? Real(1) : dt;
    parallelFor(0, system.size(), [&](std::int64_t i) {
        // dv_i = -dt (sum_j m (q_i + q_j) grad W_ij + sum_b psi_b 2 q_i grad W_ib), q =
        // kappa / rho (eqs. 9 and 14 [BK17], the walls' term mirrored).
        Real sx, sy, sz;
        gradients_.pressureTerm(pv, i, q_.data(), sx, sy, sz);
        TX[i] -= scale * sx;
        TY[i] -= scale * sy;
        TZ[i] -= scale * sz;
    });
}

void DivergenceFreeSolver::densitySolve(FluidSystem& system, Real dt, PressureStats& stats) {
    auto& fluid = system.fluid();
    const Real* rho = fluid.scalar("rho").data();
    Real* stored = fluid.scalar("kappa").data();
    const Real rho0 = system.restDensity();
    const Real inv2 = 1 / (dt * dt);
    const std::int64_t n = system.size();
    if (settings_.warmStart) {
        // Half the last step's stiffness (Bender and Koschier 2017, section 4.4).
        parallelFor(0, n, [&](std::int64_t i) {
            const Real kappa = Real(0.5) * stored[i] * inv2;
            kappaSum_[i] = kappa;
            q_[i] = kappa / rho[i];
        });
        correctVelocities<true>(system, dt);
    } else {
        std::fill(kappaSum_.begin(), kappaSum_.end(), Real(0));
    }
    int iterations = 0;
    DensityError err;
    for (;;) {
        densityRates<true>(system, dt);
        // rho* = rho + dt D rho / Dt, its compression, and the next stiffness in one pass.
        parallelFor(0, n, [&](std::int64_t i) {
            const Real e = std::max(rho[i] + dt * rate_[i] - rho0, Real(0));
            excess_[i] = e;
            q_[i] = e * inv2 * alpha_[i] / rho[i];
        });
        err = system.relativeError(excess_);
        const double norm = settings_.measure(err.average, err.maximum);
        if ((norm <= settings_.maxDensityError && iterations >= settings_.minIterations) ||
            iterations >= settings_.maxIterations) {
            break;
        }
        parallelFor(0, n, [&](std::int64_t i) { kappaSum_[i] += q_[i] * rho[i]; });
        correctVelocities<true>(system, dt);
        ++iterations;
    }
    Real* p = fluid.scalar("p").data();
    parallelFor(0, n, [&](std::int64_t i) {
        stored[i] = kappaSum_[i] * dt * dt;
        p[i] = kappaSum_[i] * rho[i];
    });
    stats.iterations = iterations;
    stats.avgDensityError = err.average;
    stats.maxDensityError = err.maximum;
}

void DivergenceFreeSolver::divergenceSolve(FluidSystem& system, Real dt) {
    auto& fluid = system.fluid();
    const Real* rho = fluid.scalar("rho").data();
    Real* stored = fluid.scalar("kappaV").data();
    const Real inv = 1 / dt;
    const std::int64_t n = system.size();
    if (settings_.warmStart) {
        parallelFor(0, n, [&](std::int64_t i) {
            const Real kappa = Real(0.5) * stored[i] * inv;
            kappaSum_[i] = kappa;
            q_[i] = kappa / rho[i];
        });
        correctVelocities<false>(system, dt);
        densityRates<false>(system, dt);
    } else {
        std::fill(kappaSum_.begin(), kappaSum_.end(), Real(0));
    }
    int iterations = 0;
    DensityError err;
    for (;;) {
        // Only compression counts: a free surface's particles may move apart.
        parallelFor(0, n, [&](std::int64_t i) {
            const Real e = std::max(rate_[i], Real(0));
            excess_[i] = e;
            q_[i] = e * inv * alpha_[i] / rho[i];
        });
        err = system.relativeError(excess_);
        const double perStep = err.average * dt;
        if ((perStep <= settings_.maxDivergenceError && iterations >= settings_.minIterationsV) ||
            iterations >= settings_.maxIterationsV) {
            break;
        }
        parallelFor(0, n, [&](std::int64_t i) { kappaSum_[i] += q_[i] * rho[i]; });
        correctVelocities<false>(system, dt);
        densityRates<false>(system, dt);
        ++iterations;
    }
    // p: the divergence solve's pressure impulse joins the density solve's, as both
    // together hold the fluid against gravity.
    Real* p = fluid.scalar("p").data();
    parallelFor(0, n, [&](std::int64_t i) {
        stored[i] = kappaSum_[i] * dt;
        p[i] += kappaSum_[i] * rho[i];
    });
    divergenceIterations_ = iterations;
    divergenceError_ = err.average * dt;
}

PressureStats DivergenceFreeSolver::step(FluidSystem& system, Real dt) {
    PressureStats stats;
    auto& fluid = system.fluid();
    if (!fluid.has("kappa")) {
        fluid.addScalar("kappa");
    }
    if (!fluid.has("kappaV")) {
        fluid.addScalar("kappaV");
    }
    // The previous step's end left lists, densities and alpha of these positions, unless
    // this is the first step or particles came or went since (then the lists are rebuilt,
    // without reordering), the walls moved since (then only the fluid-wall lists are), or
    // someone rebuilt the lists since (and may have reordered the fluid).
    if (!prepared_ || preparedFor_ != &system || preparedChanges_ != system.particleChanges()) {
        stats.neighbourSearchTime += system.refreshNeighbours();
        std::visit([&](const auto& k) { prepare(k, system); }, system.kernel());
    } else if (system.hasMovingBoundaries()) {
        // Only the walls moved since those lists (the bodies step after the fluid): their
        // pairs afresh, and the densities and factors of the particles near a moving wall,
        // before or after it moved; the others' sums are as the last prepare left them
        // (their densityRates come afresh in the density solve).
        markNearMovingWalls(system, true);
        stats.neighbourSearchTime += system.refreshWallNeighbours();
        markNearMovingWalls(system, false);
        std::visit([&](const auto& k) { prepare(k, system, nearMoving_.data()); }, system.kernel());
    } else if (preparedUpdate_ != system.search().updates()) {
        std::visit([&](const auto& k) { prepare(k, system); }, system.kernel());
    }
    auto& rho = fluid.scalar("rho");
    auto& a = fluid.vector("a");
    system.computeNonPressureAccelerations(rho, a);

    auto t0 = std::chrono::steady_clock::now();
    densitySolve(system, dt, stats);
    stats.pressureTime += secondsSince(t0);
    system.integrate(a, dt);

    // Particles born and deleted at the step's end join the lists built now, which the
    // next step starts from.
    system.applyParticleChanges();
    stats.neighbourSearchTime += system.updateNeighbours();
    t0 = std::chrono::steady_clock::now();
    std::visit([&](const auto& k) { prepare(k, system); }, system.kernel());
    if (settings_.divergenceFree) {
        divergenceSolve(system, dt);
    } else {
        divergenceIterations_ = 0;
        divergenceError_ = 0;
    }
    stats.pressureTime += secondsSince(t0);
    return stats;
}

std::string DivergenceFreeSolver::describe() const {
    std::ostringstream s;
    s << "DFSPH: density solve to " << settings_.maxDensityError << "% " << settings_.normName()
      << " (" << settings_.minIterations << " to " << settings_.maxIterations << " iterations)";
    if (settings_.divergenceFree) {
        s << ", divergence solve to " << settings_.maxDivergenceError << "% per step ("
          << settings_.minIterationsV << " to " << settings_.maxIterationsV << " iterations)";
    } else {
        s << ", no divergence solve";
    }
    s << ", warm start " << (settings_.warmStart ? "on" : "off");
    return s.str();
}

}  // namespace spindrift::solvers
