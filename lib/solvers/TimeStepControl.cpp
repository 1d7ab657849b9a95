#include "solvers/TimeStepControl.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace spindrift::solvers {

TimeStepControl::TimeStepControl(const Dictionary& dict, double fixedDeltaT)
    : fixedDeltaT_(fixedDeltaT) {
    const auto positive = [](double v) { return v > 0 && std::isfinite(v); };
    type_ = dict.getChoiceOrDefault<Type>("type", Type::cfl,
                                          {{"cfl", Type::cfl},
                                           {"fixed", Type::fixed},
                                           {"iterationFeedback", Type::iterationFeedback}});
    cfl_ = dict.getCheckOrDefault<double>("cfl", 0.4, positive, "a positive number");
    maxDeltaT_ = dict.getCheckOrDefault<double>("maxDeltaT", 0.005, positive, "a positive time");
    minDeltaT_ = dict.getCheckOrDefault<double>("minDeltaT", 1e-8, positive, "a positive time");
    if (dict.found("maxIncrease")) {
        maxIncrease_ = dict.getCheck<double>("maxIncrease", positive, "a positive fraction");
    }
    if (type_ == Type::iterationFeedback) {
        // The feedback law needs a bounded growth: 10% per step by default.
        if (maxIncrease_ <= 0) {
            maxIncrease_ = 0.1;
        }
        targetIterations_ = dict.getCheckOrDefault<int>(
            "targetIterations", 4, [](int n) { return n >= 1; }, "an iteration count >= 1");
        exponent_ = dict.getCheckOrDefault<double>("exponent", 0.5, positive, "a positive number");
        maxDecrease_ = dict.getCheckOrDefault<double>(
            "maxDecrease", 0.5, [](double v) { return v > 0 && v < 1; }, "a fraction in (0, 1)");
    }
    if (!positive(fixedDeltaT)) {
        throw Error("controlDict: deltaT: expected a positive time, found " +
                    std::to_string(fixedDeltaT));
    }
}

TimeStepControl::Choice TimeStepControl::next(
    double previousDeltaT, double maxSpeed, double spacing, double nu, double solverLimit) const {
    if (type_ == Type::fixed) {
        return {fixedDeltaT_, "fixed"};
    }
    Choice c{maxDeltaT_, "maxDeltaT"};
    const auto bound = [&c](double dt, const char* why) {
        if (dt < c.deltaT) {
            c = {dt, why};
        }
    };
    // A fluid at rest has no CFL bound; maxDeltaT and the other limits then decide.
    if (maxSpeed > 0) {
        bound(cfl_ * spacing / maxSpeed, "cfl");
    }
    if (nu > 0) {
        bound(0.125 * spacing * spacing / nu, "viscous");
    }
    if (std::isfinite(solverLimit) && solverLimit > 0) {
        bound(solverLimit, "solver");
    }
    if (type_ == Type::iterationFeedback && previousDeltaT > 0) {
        // Before the first count the step stays; afterwards the clamped power law.
        double factor = 1;
        if (lastIterations_ > 0) {
            factor = std::pow(static_cast<double>(targetIterations_) / lastIterations_, exponent_);
            factor = std::clamp(factor, 1 - maxDecrease_, 1 + maxIncrease_);
        }
        bound(previousDeltaT * factor, "iterations");
    }
    if (maxIncrease_ > 0 && previousDeltaT > 0) {
        bound(previousDeltaT * (1 + maxIncrease_), "increase");
    }
    return c;
}

}  // namespace spindrift::solvers
