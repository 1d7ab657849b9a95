#include "solvers/ImplicitIncompressibleSolver.h"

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

// The walls push with the fluid particle's own pressure mirrored onto them, p_b = p_i, in
// the symmetric form of the fluid pairs: -m psi_b 2 p_i / rho_i^2 grad W_ib (FluidSystem's
// mirror, Akinci et al. 2012 with p_b = p_i). With wall volumes of a lattice cell this
// balances a resting column's weight at the wall layer; the one-sided form (eq. 10, psi_b
// p_i / rho_i^2 once, as SPlisHSPlasH has it) pushes with half of that, and a column on such
// walls creeps into them and never settles (1.8 m/s late in the conformance column). So
// d_ii = -dt^2 / rho_i^2 (A + 2B) (A, B the fluid and wall sums of m grad W, psi grad W),
// and the continuity sum is still A + B: a_ii = -dt^2 / rho_i^2 ((A + 2B) . (A + B) + sum_j
// |m grad W_ij|^2). That vanishes or turns positive for a particle whose fluid sum opposes
// and outweighs its wall sum, and dividing by it blew the 50k dam break up; the Jacobi
// update divides by the larger of it and the one-sided value |A + B|^2 + ..., which only
// shortens the step where the two differ and leaves the converged pressure alone.

}  // namespace

ImplicitIncompressibleSolver::ImplicitIncompressibleSolver(Settings settings)
    : settings_(settings) {}

ImplicitIncompressibleSolver::ImplicitIncompressibleSolver(const Dictionary& d,
                                                           const FluidSystem& system) {
    (void)system;
    settings_.read(d);
    settings_.omega = d.getCheckOrDefault<double>(
        "omega", 0.5, [](double v) { return v > 0 && v <= 1; }, "a relaxation 0 < omega <= 1");
    settings_.warmStart = d.getOrDefault<bool>("warmStart", true);
    settings_.clampPressure = d.getOrDefault<bool>("clampPressure", true);
}

template <class K>
void ImplicitIncompressibleSolver::setUp(const K& k, FluidSystem& system, Real dt) {
    auto& fluid = system.fluid();
    const PairView pv = system.pairs();
    const Real *UX = pv.UX, *UY = pv.UY, *UZ = pv.UZ;
    const auto& a = fluid.vector("a");
    const Real *AX = a.x(), *AY = a.y(), *AZ = a.z();
    const Real* rho = fluid.scalar("rho").data();
    Real* p = fluid.scalar("p").data();
    const Real m = pv.mass;
    const Real dt2 = dt * dt;
    const Real warm = settings_.warmStart ? Real(0.5) : Real(0);
    const Real floor = Real(0.25) * system.latticeGradientSum();
    const std::size_t n = fluid.size();
    gradients_.resize(system.search().fluidNeighbours().indices().size(), n);
    const CachedPairGradients::Writer cache = gradients_.writer();
    D_.resize(n);
    aii_.resize(n);
    rhoAdv_.resize(n);
    w_.resize(n);
    wp_.resize(n);
    pNext_.resize(n);
    wpNext_.resize(n);
    excess_.resize(n);
    parallelFor(0, system.size(), [&](std::int64_t i) {
        // v_adv = v + dt a_nonp, formed on the fly rather than stored.
        const Real ui = UX[i] + dt * AX[i], vi = UY[i] + dt * AY[i], wi = UZ[i] + dt * AZ[i];
        CachedPairGradients::Sums sums;
        Real div = 0;  // sum_j m (v_i - v_j) . grad W_ij
        pv.forFluidGradients(i, k, [&](const NeighbourPair& ij, Real gradient) {
            const Index j = ij.j;
            const Real f = m * gradient;
            const Real gx = f * ij.dx, gy = f * ij.dy, gz = f * ij.dz;
            cache.addFluid(sums, ij.slot, gx, gy, gz);
            div += (ui - UX[j] - dt * AX[j]) * gx + (vi - UY[j] - dt * AY[j]) * gy +
                   (wi - UZ[j] - dt * AZ[j]) * gz;
        });
        if (pv.coupled) {
            pv.forWallGradients(i, k, [&](const NeighbourPair& ib, Real gradient) {
                const Index b = ib.j;
                const Real f = pv.psi[b] * gradient;
                const Real gx = f * ib.dx, gy = f * ib.dy, gz = f * ib.dz;
                CachedPairGradients::Writer::addWall(sums, gx, gy, gz);
                div += (ui - pv.BUX[b]) * gx + (vi - pv.BUY[b]) * gy + (wi - pv.BUZ[b]) * gz;
            });
        }
        const Real ri = rho[i];
        const Real wi2 = dt2 / (ri * ri);
        // a_ii = sum_j m (d_ii - d_ji) . grad W_ij + sum_b psi_b d_ii . grad W_ib with
        // d_ii = -dt^2 / rho_i^2 (A + 2B), d_ji = dt^2 m / rho_i^2 grad W_ij (IISPH eq. 12),
        // at least its one-sided value (see the top of this file), bounded away from zero
        // for the Jacobi update that divides by it.
        aii_[i] = -wi2 * cache.store(i, sums, floor);
        rhoAdv_[i] = ri + dt * div;
        w_[i] = wi2;
        const Real p0 = warm * p[i];
        p[i] = p0;
        wp_[i] = wi2 * p0;
    });
}

void ImplicitIncompressibleSolver::displacements(const FluidSystem& system) {
    const PairView pv = system.pairs();
    Real *OX = D_.x(), *OY = D_.y(), *OZ = D_.z();
    parallelFor(0, system.size(), [&](std::int64_t i) {
        // D_i = d_ii p_i + sum_j d_ij p_j = -(w_i p_i (A + 2B)_i + sum_j w_j p_j m grad
        // W_ij) with w = dt^2 / rho^2 (IISPH eq. 9), the walls' term mirrored.
        Real sx, sy, sz;
        gradients_.pressureTerm(pv, i, wp_.data(), sx, sy, sz);
        OX[i] = -sx;
        OY[i] = -sy;
        OZ[i] = -sz;
    });
}

void ImplicitIncompressibleSolver::densitiesAndPressures(const FluidSystem& system) {
    const PairView pv = system.pairs();
    const Real* p = system.fluid().scalar("p").data();
    const Real *OX = D_.x(), *OY = D_.y(), *OZ = D_.z();
    const Real rho0 = system.restDensity();
    const Real omega = static_cast<Real>(settings_.omega);
    const bool clamp = settings_.clampPressure;
    parallelFor(0, system.size(), [&](std::int64_t i) {
        // rho_i = rho_adv,i + sum_j m (D_i - D_j) . grad W_ij + sum_b psi_b D_i . grad W_ib:
        // the continuity equation with the pressure displacements (a_ii p_i + sum_i of
        // IISPH eq. 13 in one expression).
        const Real rhoNew = rhoAdv_[i] + gradients_.divergence(pv, i, [&](Index j) {
            return std::array<Real, 3>{OX[j], OY[j], OZ[j]};
        });
        const Real residual = rho0 - rhoNew;
        excess_[i] = clamp ? std::max(-residual, Real(0)) : std::abs(residual);
        const Real aii = aii_[i];
        // a_ii is negative for any particle with neighbours; a lone particle has no
        // pressure to solve for.
        Real next = aii < 0 ? p[i] + omega * residual / aii : Real(0);
        if (clamp) {
            next = std::max(next, Real(0));
        }
        pNext_[i] = next;
        wpNext_[i] = w_[i] * next;
    });
}

PressureStats ImplicitIncompressibleSolver::step(FluidSystem& system, Real dt) {
    PressureStats stats;
    auto [rho, p, a] = system.beginDensityStep(stats.neighbourSearchTime);
    system.computeNonPressureAccelerations(rho, a);

    const auto t0 = std::chrono::steady_clock::now();
    std::visit([&](const auto& k) { setUp(k, system, dt); }, system.kernel());
    const double tolerance = settings_.maxDensityError;
    DensityError err;
    int iterations = 0;
    for (;;) {
        displacements(system);
        densitiesAndPressures(system);
        ++iterations;
        err = system.relativeError(excess_);
        const double norm = settings_.measure(err.average, err.maximum);
        if ((norm <= tolerance && iterations >= settings_.minIterations) ||
            iterations >= settings_.maxIterations) {
            break;
        }
        // Jacobi: every particle's next pressure came from the same iterate.
        p.swap(pNext_);
        wp_.swap(wpNext_);
    }
    // p holds the pressures whose density error was measured, and D their dt^2 a_p.
    const Real inv = 1 / (dt * dt);
    {
        Real *AX = a.x(), *AY = a.y(), *AZ = a.z();
        const Real *OX = D_.x(), *OY = D_.y(), *OZ = D_.z();
        parallelFor(0, system.size(), [&](std::int64_t i) {
            AX[i] += inv * OX[i];
            AY[i] += inv * OY[i];
            AZ[i] += inv * OZ[i];
        });
    }
    stats.pressureTime = secondsSince(t0);
    stats.iterations = iterations;
    stats.avgDensityError = err.average;
    stats.maxDensityError = err.maximum;
    system.integrate(a, dt);
    return stats;
}

std::string ImplicitIncompressibleSolver::describe() const {
    std::ostringstream s;
    s << "IISPH (relaxed Jacobi, omega " << settings_.omega << "), " << settings_.normName()
      << " density error <= " << settings_.maxDensityError << "%, " << settings_.minIterations
      << " to " << settings_.maxIterations << " iterations, warm start "
      << (settings_.warmStart ? "on" : "off") << ", pressure clamping "
      << (settings_.clampPressure ? "on" : "off");
    return s.str();
}

}  // namespace spindrift::solvers
