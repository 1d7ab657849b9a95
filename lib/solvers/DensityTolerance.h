#pragma once

#include "core/Dictionary.h"

namespace spindrift::solvers {

/// When an iterative pressure solver (PCISPH, LPSPH, PBF, IISPH, DFSPH's density pass)
/// stops: after at least minIterations, once the density error in the chosen norm is
/// below maxDensityError, and after maxIterations at the most. One reader and one set of
/// bounds for all of them; only the default of minIterations is the solver's own.
///
/// Usage (the solver's `pressureSolver` dictionary):
///
/// | key             | meaning                                        | default  |
/// |-----------------|------------------------------------------------|----------|
/// | maxDensityError | tolerance, % of rho0, > 0                      | 0.1      |
/// | errorNorm       | average, maximum                               | average  |
/// | minIterations   | iterations at least, >= 1                      | solver's |
/// | maxIterations   | iterations at most, >= minIterations           | 100      |
struct DensityTolerance {
    double maxDensityError = 0.1;  ///< %
    bool maximumNorm = false;      ///< errorNorm maximum
    int minIterations = 2;
    int maxIterations = 100;

    /// Reads the four keys; the values held are the defaults (set minIterations to the
    /// solver's first). Throws Error naming file:line and key.
    void read(const Dictionary& d);

    /// The error this rule compares with maxDensityError, %.
    double measure(double average, double maximum) const { return maximumNorm ? maximum : average; }
    /// The norm's keyword, for the solver's one-line description.
    const char* normName() const { return maximumNorm ? "maximum" : "average"; }
    /// Whether the values make sense (for settings built in code): an Error naming
    /// `solver` otherwise.
    void check(const char* solver) const;
};

}  // namespace spindrift::solvers
