#include "solvers/PositionBasedFluidSolver.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "core/Stopwatch.h"
#include "solvers/FluidSystem.h"
#include "solvers/PredictiveCorrectiveSolver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <utility>

namespace spindrift::solvers {

namespace {

// The positions at the start of the step, kept as a fluid attribute so that the search's
// reordering of the set on the predicted positions carries them along.
constexpr const char* kStartPositions = "pbfStartPositions";

PositionBasedFluidSolver::Settings readSettings(const Dictionary& d) {
    PositionBasedFluidSolver::Settings s;
    const auto positive = [](double v) { return v > 0 && std::isfinite(v); };
    const auto nonNegative = [](double v) { return v >= 0 && std::isfinite(v); };
    s.read(d);
    s.relaxation =
        d.getCheckOrDefault<double>("relaxation", 1e-4, nonNegative, "a relaxation >= 0");
    s.tensileInstability = d.getOrDefault<bool>("tensileInstability", false);
    s.k = d.getCheckOrDefault<double>("k", 0.1, nonNegative, "a strength >= 0");
    s.n = d.getCheckOrDefault<double>("n", 4.0, positive, "an exponent > 0");
    s.deltaQ = d.getCheckOrDefault<double>(
        "deltaQ", 0.2, [](double v) { return v >= 0 && v < 1; },
        "a fraction of the kernel support in [0, 1)");
    s.xsph = d.getCheckOrDefault<double>(
        "xsph", 0.0, [](double v) { return v >= 0 && v <= 1; }, "a strength in [0, 1]");
    s.vorticity = d.getOrDefault<bool>("vorticity", false);
    s.epsilon = d.getCheckOrDefault<double>("epsilon", 0.01, nonNegative, "a strength >= 0 (m/s)");
    return s;
}

}  // namespace

PositionBasedFluidSolver::PositionBasedFluidSolver(const Settings& settings,
                                                   const FluidSystem& system)
    : settings_(settings) {
    settings_.check("PositionBasedFluidSolver");
    // eq. (11)'s prototype, k dt^2 = rho0^2 / (2 m^2 S), and D0 = (m / rho0)^2 S.
    d0_ = 1 / (2 * PredictiveCorrectiveSolver::prototypeStiffness(
                       system.kernel(), system.settings().spacing, system.settings().mass,
                       system.settings().restDensity));
}

PositionBasedFluidSolver::PositionBasedFluidSolver(const Dictionary& dict,
                                                   const FluidSystem& system)
    : PositionBasedFluidSolver(readSettings(dict), system) {}

std::string PositionBasedFluidSolver::describe() const {
    std::ostringstream s;
    s << "PBF (position based fluids): maxDensityError " << settings_.maxDensityError << "% ("
      << settings_.normName() << "), " << settings_.minIterations << " to "
      << settings_.maxIterations << " iterations, relaxation " << settings_.relaxation
      << " D0 (D0 = " << d0_ << " 1/m^2)";
    if (settings_.tensileInstability) {
        s << ", s_corr k " << settings_.k << " n " << settings_.n << " deltaQ " << settings_.deltaQ
          << " H";
    }
    if (settings_.xsph > 0) {
        s << ", XSPH c " << settings_.xsph;
    }
    if (settings_.vorticity) {
        s << ", vorticity confinement epsilon " << settings_.epsilon << " m/s";
    }
    return s.str();
}

template <class K>
void PositionBasedFluidSolver::multipliers(const K& kernel, const FluidSystem& system) {
    const PairView pv = system.pairs();
    const Real m = pv.mass;
    const Real rho0 = system.restDensity();
    const Real invRho0 = 1 / rho0;
    const Real w0 = kernel.W0();
    const Real cfm = static_cast<Real>(settings_.relaxation * d0_);
    Real* L = lambda_.data();
    Real* R = density_.data();
    parallelFor(0, system.size(), [&](std::int64_t i) {
        Real w = w0;
        Real gx = 0, gy = 0, gz = 0, g2 = 0;
        pv.forFluid(i, [&](const NeighbourPair& ij) {
            const Real r = ij.r();
            w += kernel.W(r);
            const Real f = kernel.gradFactor(r);
            gx += f * ij.dx;
            gy += f * ij.dy;
            gz += f * ij.dz;
            g2 += f * f * r * r;
        });
        Real rho = m * w;
        // grad_i C_i = (m sum_j gradW_ij + sum_b psi_b gradW_ib) / rho0; grad_j C_i =
        // -m gradW_ij / rho0 (eq. 8); walls do not move, so have no gradient of their own.
        gx *= m;
        gy *= m;
        gz *= m;
        if (pv.coupled) {
            pv.forWalls(i, [&](const NeighbourPair& ib) {
                const Real r = ib.r();
                const Real psi = pv.psi[ib.j];
                rho += psi * kernel.W(r);
                const Real f = psi * kernel.gradFactor(r);
                gx += f * ib.dx;
                gy += f * ib.dy;
                gz += f * ib.dz;
            });
        }
        R[i] = rho;
        const Real c = std::max(rho * invRho0 - 1, Real(0));
        const Real sum = (gx * gx + gy * gy + gz * gz + m * m * g2) * invRho0 * invRho0;
        L[i] = c > 0 ? -c / (sum + cfm) : Real(0);
    });
}

template <class K>
void PositionBasedFluidSolver::corrections(const K& kernel, const FluidSystem& system) {
    const PairView pv = system.pairs();
    const Real m = pv.mass;
    const Real invRho0 = 1 / system.restDensity();
    const bool tensile = settings_.tensileInstability && settings_.k > 0;
    const Real wq = kernel.W(static_cast<Real>(settings_.deltaQ) * kernel.support());
    const Real invWq = wq > 0 ? 1 / wq : Real(0);
    const Real kCorr = static_cast<Real>(settings_.k / d0_);
    const Real nCorr = static_cast<Real>(settings_.n);
    const Real* L = lambda_.data();
    Real* sum = lambdaSum_.data();
    Real *DX = delta_.x(), *DY = delta_.y(), *DZ = delta_.z();
    parallelFor(0, system.size(), [&](std::int64_t i) {
        const Real li = L[i];
        sum[i] += li;
        Real sx, sy, sz;
        pv.fluidGradientSum(
            i, kernel, m,
            [&](const NeighbourPair& ij, Real r) {
                Real l = li + L[ij.j];
                if (tensile) {
                    l -= kCorr * std::pow(kernel.W(r) * invWq, nCorr);
                }
                return l;
            },
            sx, sy, sz);
        // Mirrored, lambda_b = lambda_i, as the fluid pairs' lambda_i + lambda_j: with the
        // one-sided term a resting column creeps into lattice-cell walls.
        pv.addMirroredWallGradient(i, kernel, li, sx, sy, sz);
        DX[i] = sx * invRho0;
        DY[i] = sy * invRho0;
        DZ[i] = sz * invRho0;
    });
}

template <class K>
void PositionBasedFluidSolver::vorticity(const K& kernel, FluidSystem& system, Real dt) {
    auto& fluid = system.fluid();
    auto& u = fluid.vector("U");
    const PairView pv = system.pairs();
    const Real m = pv.mass;
    const Real* rho = density_.data();
    const std::int64_t n = system.size();
    omega_.resize(fluid.size());
    scratch_.resize(fluid.size());
    {
        // eq. (15): omega_i = sum_j V_j (v_j - v_i) x gradW_ij.
        const Real *UX = u.x(), *UY = u.y(), *UZ = u.z();
        Real *OX = omega_.x(), *OY = omega_.y(), *OZ = omega_.z();
        Real* mag = scratch_.data();
        parallelFor(0, n, [&](std::int64_t i) {
            Real ox = 0, oy = 0, oz = 0;
            pv.forFluidGradients(i, kernel, [&](const NeighbourPair& ij, Real gradient) {
                const Index j = ij.j;
                const Real f = (m / rho[j]) * gradient;
                const Real vx = UX[j] - UX[i], vy = UY[j] - UY[i], vz = UZ[j] - UZ[i];
                ox += f * (vy * ij.dz - vz * ij.dy);
                oy += f * (vz * ij.dx - vx * ij.dz);
                oz += f * (vx * ij.dy - vy * ij.dx);
            });
            OX[i] = ox;
            OY[i] = oy;
            OZ[i] = oz;
            mag[i] = std::sqrt(ox * ox + oy * oy + oz * oz);
        });
    }
    // eq. (16): eta = grad |omega| (the difference form, zero for uniform vorticity),
    // N = eta / |eta|, a = epsilon N x omega.
    const Real *OX = omega_.x(), *OY = omega_.y(), *OZ = omega_.z();
    const Real* mag = scratch_.data();
    Real *UX = u.x(), *UY = u.y(), *UZ = u.z();
    const Real scale = dt * static_cast<Real>(settings_.epsilon);
    parallelFor(0, n, [&](std::int64_t i) {
        Real ex = 0, ey = 0, ez = 0;
        pv.forFluidGradients(i, kernel, [&](const NeighbourPair& ij, Real gradient) {
            const Index j = ij.j;
            const Real f = (m / rho[j]) * (mag[j] - mag[i]) * gradient;
            ex += f * ij.dx;
            ey += f * ij.dy;
            ez += f * ij.dz;
        });
        const Real len = std::sqrt(ex * ex + ey * ey + ez * ez);
        if (!(len > 0)) {
            return;
        }
        const Real s = scale / len;
        // Only velocities change here and each particle writes its own: no race.
        UX[i] += s * (ey * OZ[i] - ez * OY[i]);
        UY[i] += s * (ez * OX[i] - ex * OZ[i]);
        UZ[i] += s * (ex * OY[i] - ey * OX[i]);
    });
}

template <class K>
void PositionBasedFluidSolver::xsph(const K& kernel, FluidSystem& system) {
    auto& fluid = system.fluid();
    auto& u = fluid.vector("U");
    const PairView pv = system.pairs();
    const Real m = pv.mass;
    const Real* rho = density_.data();
    const Real c = static_cast<Real>(settings_.xsph);
    delta_.resize(fluid.size());
    const Real *UX = u.x(), *UY = u.y(), *UZ = u.z();
    Real *DX = delta_.x(), *DY = delta_.y(), *DZ = delta_.z();
    // eq. (17): v_i += c sum_j V_j (v_j - v_i) W_ij, from the velocities before the sweep.
    parallelFor(0, system.size(), [&](std::int64_t i) {
        Real sx = 0, sy = 0, sz = 0;
        pv.forFluid(i, [&](const NeighbourPair& ij) {
            const Index j = ij.j;
            const Real w = (m / rho[j]) * kernel.W(ij.r());
            sx += w * (UX[j] - UX[i]);
            sy += w * (UY[j] - UY[i]);
            sz += w * (UZ[j] - UZ[i]);
        });
        DX[i] = UX[i] + c * sx;
        DY[i] = UY[i] + c * sy;
        DZ[i] = UZ[i] + c * sz;
    });
    std::swap(u, delta_);
}

PressureStats PositionBasedFluidSolver::step(FluidSystem& system, Real dt) {
    PressureStats stats;
    auto& fluid = system.fluid();
    const std::int64_t count = system.size();
    const std::size_t n = fluid.size();
    const Vec3 g = system.gravity();
    {
        // v* = v + dt g, x* = x + dt v*; the start positions kept for v = (x* - x) / dt.
        auto& start = fluid.addVector(kStartPositions, Vec3::Zero(), false);
        auto& x = fluid.positions();
        auto& u = fluid.vector("U");
        Real *X = x.x(), *Y = x.y(), *Z = x.z();
        Real *UX = u.x(), *UY = u.y(), *UZ = u.z();
        Real *SX = start.x(), *SY = start.y(), *SZ = start.z();
        parallelFor(0, count, [&](std::int64_t i) {
            SX[i] = X[i];
            SY[i] = Y[i];
            SZ[i] = Z[i];
            UX[i] += dt * g.x();
            UY[i] += dt * g.y();
            UZ[i] += dt * g.z();
            X[i] += dt * UX[i];
            Y[i] += dt * UY[i];
            Z[i] += dt * UZ[i];
        });
    }
    stats.neighbourSearchTime = system.updateNeighbours();
    const auto t0 = std::chrono::steady_clock::now();
    lambda_.resize(n);
    lambdaSum_.assign(n, Real(0));
    density_.resize(n);
    delta_.resize(n);
    const Real rho0 = system.restDensity();
    DensityError err;
    int done = 0;
    while (true) {
        std::visit([&](const auto& k) { multipliers(k, system); }, system.kernel());
        err = PredictiveCorrectiveSolver::densityError(density_, rho0);
        const double measured = settings_.measure(err.average, err.maximum);
        if ((done >= settings_.minIterations && measured <= settings_.maxDensityError) ||
            done >= settings_.maxIterations) {
            break;
        }
        std::visit([&](const auto& k) { corrections(k, system); }, system.kernel());
        auto& x = fluid.positions();
        Real *X = x.x(), *Y = x.y(), *Z = x.z();
        const Real *DX = delta_.x(), *DY = delta_.y(), *DZ = delta_.z();
        parallelFor(0, count, [&](std::int64_t i) {
            X[i] += DX[i];
            Y[i] += DY[i];
            Z[i] += DZ[i];
        });
        ++done;
    }
    stats.iterations = std::max(done, 1);
    stats.avgDensityError = err.average;
    stats.maxDensityError = err.maximum;

    {
        // v = (x* - x) / dt.
        const auto& start = fluid.vector(kStartPositions);
        const auto& x = fluid.positions();
        auto& u = fluid.vector("U");
        const Real *X = x.x(), *Y = x.y(), *Z = x.z();
        const Real *SX = start.x(), *SY = start.y(), *SZ = start.z();
        Real *UX = u.x(), *UY = u.y(), *UZ = u.z();
        const Real invDt = 1 / dt;
        parallelFor(0, count, [&](std::int64_t i) {
            UX[i] = (X[i] - SX[i]) * invDt;
            UY[i] = (Y[i] - SY[i]) * invDt;
            UZ[i] = (Z[i] - SZ[i]) * invDt;
        });
    }
    // The non-pressure accelerations other than gravity (already in x*) change the
    // velocity only, as PBF's viscosity does.
    auto& a = fluid.vector("a");
    system.computeNonPressureAccelerations(density_, a);
    {
        auto& u = fluid.vector("U");
        Real *UX = u.x(), *UY = u.y(), *UZ = u.z();
        Real *AX = a.x(), *AY = a.y(), *AZ = a.z();
        parallelFor(0, count, [&](std::int64_t i) {
            AX[i] -= g.x();
            AY[i] -= g.y();
            AZ[i] -= g.z();
            UX[i] += dt * AX[i];
            UY[i] += dt * AY[i];
            UZ[i] += dt * AZ[i];
        });
    }
    if (settings_.vorticity && settings_.epsilon > 0) {
        std::visit([&](const auto& k) { vorticity(k, system, dt); }, system.kernel());
    }
    if (settings_.xsph > 0) {
        std::visit([&](const auto& k) { xsph(k, system); }, system.kernel());
    }
    auto& rho = fluid.scalar("rho");
    std::copy(density_.begin(), density_.end(), rho.begin());
    if (!system.fluidModels().empty()) {
        const models::FluidView view = system.view();
        for (const auto& model : system.fluidModels()) {
            model->correctVelocities(view, rho, fluid.vector("U"));
        }
    }
    {
        // The equivalent pressure (see the header): p_i = -rho0 sum_k lambda_i^k / dt^2.
        auto& p = fluid.scalar("p");
        const Real scale = -rho0 / (dt * dt);
        const Real* sum = lambdaSum_.data();
        parallelFor(0, count, [&](std::int64_t i) { p[i] = scale * sum[i]; });
    }
    stats.pressureTime = secondsSince(t0);
    return stats;
}

}  // namespace spindrift::solvers
