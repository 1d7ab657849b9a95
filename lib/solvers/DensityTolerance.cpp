#include "solvers/DensityTolerance.h"

#include <cmath>

namespace spindrift::solvers {

void DensityTolerance::read(const Dictionary& d) {
    maxDensityError = d.getCheckOrDefault<double>(
        "maxDensityError", maxDensityError, [](double v) { return v > 0 && std::isfinite(v); },
        "a tolerance > 0 (% of rho0)");
    maximumNorm = d.getChoiceOrDefault<bool>("errorNorm", maximumNorm,
                                             {{"average", false}, {"maximum", true}});
    minIterations = d.getCheckOrDefault<int>(
        "minIterations", minIterations, [](int v) { return v >= 1; }, "an iteration count >= 1");
    maxIterations = d.getCheckOrDefault<int>(
        "maxIterations", maxIterations, [&](int v) { return v >= minIterations; },
        "an iteration count >= minIterations (" + std::to_string(minIterations) + ")");
}

void DensityTolerance::check(const char* solver) const {
    if (!(maxDensityError > 0) || minIterations < 1 || maxIterations < minIterations) {
        throw Error(std::string(solver) +
                    ": expected maxDensityError > 0 and 1 <= minIterations <= maxIterations");
    }
}

}  // namespace spindrift::solvers
