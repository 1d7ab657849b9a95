#pragma once

#include "core/Dictionary.h"
#include "core/Registry.h"
#include "core/Types.h"

#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace spindrift::solvers {

class FluidSystem;

/// What one step of a pressure solver reports.
struct PressureStats {
    int iterations = 1;              ///< solver iterations (1 for the non-iterative SESPH)
    double avgDensityError = 0;      ///< %, of the density the solver worked with
    double maxDensityError = 0;      ///< %
    double neighbourSearchTime = 0;  ///< s
    double pressureTime = 0;         ///< s: computing pressures and pressure forces
};

/// One time step of an SPH fluid: the interface every pressure solver implements, so that
/// SESPH (the survey's Algorithms 1 and 2) and the incompressible solvers of issue 5
/// (PCISPH, PBF, IISPH, DFSPH, ISPH, ...) are entries of one registry, selected by
/// `pressureSolver { type SESPH; ... }` in system/sphSolution.
///
/// A solver owns the whole step, because the solvers order it differently (DFSPH corrects
/// divergence after moving the particles, PBF works on positions): it updates the
/// neighbours, computes densities into the fluid's `rho` and pressures into `p`, and
/// advances positions and velocities by dt with the FluidSystem's building blocks. The
/// run (Simulation) handles everything around it: time-step choice, moving walls, checks,
/// writing.
///
/// A new solver: a class deriving from PressureSolver in lib/solvers/<Name>.{h,cpp} and one
/// `r.add("<Name>", ...)` line in lib/solvers/Register.cpp. State a solver keeps between
/// steps (a warm-start pressure, DFSPH's stiffness factors) belongs in fluid attributes
/// added with `write = true`: they are written with the time folder and read back with
/// the fluid on a restart, so the restarted run continues bit for bit.
class PressureSolver {
public:
    virtual ~PressureSolver() = default;

    /// The keyword (`SESPH`, ...).
    virtual std::string type() const = 0;

    /// Advances `system` by `dt` (s).
    virtual PressureStats step(FluidSystem& system, Real dt) = 0;

    /// The largest step this solver is stable with (s), given the current state; infinity
    /// when only the CFL condition applies (incompressible solvers).
    virtual double maxDeltaT(const FluidSystem& system) const {
        (void)system;
        return std::numeric_limits<double>::infinity();
    }

    /// A one-line description for the log (`SESPH: tait k = 1e5, gamma = 7`).
    virtual std::string describe() const { return type(); }

    /// Whether the solver carries phases of different rest densities
    /// (FluidSystem::multiphase): its pressure accelerations go through the system's,
    /// which scale by each particle's density ratio. Solvers that form their own pressure
    /// equations on one mass do not, and are refused such a case.
    virtual bool carriesDensityRatios() const { return false; }
};

/// The pressure solvers by keyword; creators receive the `pressureSolver` dictionary and
/// the system they will advance (for its rest density, spacing, kernel).
using PressureSolverRegistry = Registry<PressureSolver, const FluidSystem&>;
PressureSolverRegistry& pressureSolvers();

/// Adds the solvers of lib/solvers to `registry` (done once by pressureSolvers()).
void registerPressureSolvers(PressureSolverRegistry& registry);

}  // namespace spindrift::solvers
