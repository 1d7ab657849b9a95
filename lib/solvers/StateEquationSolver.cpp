#include "solvers/StateEquationSolver.h"

#include "core/Parallel.h"
#include "core/Stopwatch.h"
#include "solvers/FluidSystem.h"

#include <chrono>
#include <cmath>
#include <sstream>

namespace spindrift::solvers {

namespace {}  // namespace

std::unique_ptr<EquationOfState> StateEquationSolver::readEquationOfState(const Dictionary& d,
                                                                          double rho0) {
    enum class Type { tait, linear, linearRatio };
    const Type type = d.getChoiceOrDefault<Type>(
        "type", Type::tait,
        {{"tait", Type::tait}, {"linear", Type::linear}, {"linearRatio", Type::linearRatio}});
    const bool clamp = d.getOrDefault<bool>("clampNegative", true);
    const double gamma =
        type == Type::tait
            ? d.getCheckOrDefault<double>(
                  "gamma", 7.0, [](double v) { return v > 0 && v <= 15; },
                  "an exponent in (0, 15] (7 for water; (rho/rho0)^gamma overflows past it)")
            : 1.0;
    const bool hasK = d.found("k");
    const bool hasC = d.found("soundSpeed");
    if (hasK == hasC) {
        throw Error::at(d.location(hasK ? "soundSpeed" : ""), d.scopedKey("k"),
                        hasK ? "expected either k or soundSpeed, found both"
                             : "expected the stiffness k or the soundSpeed, found neither");
    }
    double k = 0;
    if (hasK) {
        // Pressures of k times a density ratio must stay far inside single precision.
        k = d.getCheck<double>(
            "k", [](double v) { return v > 0 && v <= 1e15; }, "a stiffness in (0, 1e15] Pa");
    } else {
        // Ten times water's real sound speed; SPH wants ten times the flow's speed, and a
        // larger c only shrinks the acoustic time step toward nothing.
        const double c = d.getCheck<double>(
            "soundSpeed", [](double v) { return v > 0 && v <= 1.5e4; },
            "a speed in (0, 15000] m/s");
        k = type == Type::tait ? rho0 * c * c / gamma
                               : (type == Type::linear ? c * c : rho0 * c * c);
    }
    const auto r0 = static_cast<Real>(rho0);
    const auto kr = static_cast<Real>(k);
    if (type == Type::tait) {
        return std::make_unique<TaitEquationOfState>(r0, kr, static_cast<Real>(gamma), clamp);
    }
    return std::make_unique<LinearEquationOfState>(r0, kr, clamp,
                                                   type == Type::linear
                                                       ? LinearEquationOfState::Form::absolute
                                                       : LinearEquationOfState::Form::ratio);
}

StateEquationSolver::StateEquationSolver(std::unique_ptr<EquationOfState> eos,
                                         bool splitting,
                                         double acousticCfl)
    : eos_(std::move(eos)), splitting_(splitting), acousticCfl_(acousticCfl) {}

StateEquationSolver::StateEquationSolver(const Dictionary& dict, const FluidSystem& system) {
    splitting_ = dict.getOrDefault<bool>("splitting", false);
    acousticCfl_ = dict.getCheckOrDefault<double>(
        "acousticCfl", 0.4, [](double v) { return v > 0 && std::isfinite(v); }, "a number > 0");
    const Dictionary* e = dict.findDict("equationOfState");
    if (!e) {
        throw Error::at(dict.location(), dict.scopedKey("equationOfState"),
                        "expected a dictionary { type tait; k ...; }, found nothing");
    }
    eos_ = readEquationOfState(*e, system.settings().restDensity);
}

PressureStats StateEquationSolver::step(FluidSystem& system, Real dt) {
    PressureStats stats;
    auto [rho, p, a] = system.beginDensityStep(stats.neighbourSearchTime);
    auto& fluid = system.fluid();

    if (!splitting_) {
        // Algorithm 1: p from the current density, all forces at once.
        // The pressure force shares its sweep over the pairs with viscosity; the sweep is
        // counted as pressure time in full.
        const auto t0 = std::chrono::steady_clock::now();
        eos_->pressures(rho, p);
        system.scaleByPhaseDensity(p);
        system.computeAccelerations(rho, p, a);
        stats.pressureTime += secondsSince(t0);
    } else {
        // Algorithm 2: v* = v + dt a_nonp, rho* from the continuity equation with v*,
        // p(rho*), then v = v* + dt a_p (done by integrating a_nonp + a_p).
        system.computeNonPressureAccelerations(rho, a);
        const auto t0 = std::chrono::steady_clock::now();
        const auto& u = fluid.vector("U");
        predictedVelocity_.resize(fluid.size());
        {
            const Real *UX = u.x(), *UY = u.y(), *UZ = u.z();
            const Real *AX = a.x(), *AY = a.y(), *AZ = a.z();
            Real *VX = predictedVelocity_.x(), *VY = predictedVelocity_.y(),
                 *VZ = predictedVelocity_.z();
            parallelFor(0, system.size(), [&](std::int64_t i) {
                VX[i] = UX[i] + dt * AX[i];
                VY[i] = UY[i] + dt * AY[i];
                VZ[i] = UZ[i] + dt * AZ[i];
            });
        }
        system.predictDensities(rho, predictedVelocity_, dt, predictedDensity_);
        eos_->pressures(predictedDensity_, p);
        system.scaleByPhaseDensity(p);
        system.addPressureAccelerations(p, rho, a);
        stats.pressureTime += secondsSince(t0);
    }
    const DensityError err = system.densityError(rho);
    stats.avgDensityError = err.average;
    stats.maxDensityError = err.maximum;
    system.integrate(a, dt);
    return stats;
}

double StateEquationSolver::maxDeltaT(const FluidSystem& system) const {
    return acousticCfl_ * system.spacing() / (eos_->soundSpeed() + system.maxSpeed());
}

std::string StateEquationSolver::describe() const {
    std::ostringstream s;
    s << "SESPH (" << (splitting_ ? "Algorithm 2, splitting" : "Algorithm 1") << "), "
      << eos_->type() << " equation of state";
    s << " " << eos_->describeStiffness();
    s << ", speed of sound " << eos_->soundSpeed() << " m/s";
    return s.str();
}

}  // namespace spindrift::solvers
