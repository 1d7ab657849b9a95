#pragma once

#include "core/Dictionary.h"
#include "core/Types.h"

#include <string>
#include <vector>

namespace spindrift {

/// One phase of the fluid: what `constant/fluidProperties` says about it.
struct Phase {
    std::string name;
    double rho0 = 1000;     ///< rest density, kg/m^3
    double nu = 0;          ///< kinematic viscosity, m^2/s
    SourceLocation rho0At;  ///< where rho0 and nu were read, for errors that name them
    SourceLocation nuAt;
};

/// `constant/fluidProperties`: the fluid's phases, in the order of the values of the
/// `phase` particle field (0, 1, ...), as OpenFOAM's multiphase transportProperties list
/// them. This is the one reader of that file: Case::fluidProperties() for every
/// application.
///
/// ```
/// phases (water);
/// water
/// {
///     rho0    1000;       // rest density, kg/m^3
///     nu      1e-6;       // kinematic viscosity, m^2/s
/// }
/// ```
/// A single-phase case may instead give `rho0` and `nu` at the top level (the phase is
/// then called `fluid`). `nu` accepts OpenFOAM's dimensioned form
/// `nu [0 2 -1 0 0 0 0] 1e-6;`.
///
/// | key     | meaning                                          | required | default |
/// |---------|--------------------------------------------------|----------|---------|
/// | phases  | phase names, in `phase` field order              | no       | (fluid) |
/// | rho0    | rest density, kg/m^3, in [0.001, 1e6]            | yes      |         |
/// | nu      | kinematic viscosity, m^2/s, >= 0                 | no       | 0       |
class FluidProperties {
public:
    FluidProperties() = default;
    /// Reads and validates `dict` (the caller reports unused keys).
    explicit FluidProperties(const Dictionary& dict);

    const std::vector<Phase>& phases() const { return phases_; }
    /// The phase of `phase` field value `i`; an Error naming the value when out of range.
    const Phase& phase(Index i) const;

    /// The rest density all phases share, for what treats the fluid as one (sphFoam's
    /// particle mass, unless foamDict gives restDensity); phases of different rho0 are an
    /// Error naming the file, line and key. sphSolve gives each phase its own.
    double restDensity() const;

    /// For tests and programs that build cases in code.
    void addPhase(Phase p) { phases_.push_back(std::move(p)); }

private:
    std::vector<Phase> phases_;
};

}  // namespace spindrift
