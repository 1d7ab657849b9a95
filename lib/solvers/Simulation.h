#pragma once

#include "core/Case.h"
#include "core/Dictionary.h"
#include "core/FluidProperties.h"
#include "core/Log.h"
#include "solvers/FluidSystem.h"
#include "solvers/ParticleSources.h"
#include "solvers/RigidBodies.h"
#include "solvers/PressureSolver.h"
#include "solvers/RunControl.h"
#include "solvers/SolverInfo.h"
#include "solvers/TimeStepControl.h"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace spindrift::solvers {

/// One run of sphSolve on a case, read through Case (`-dict FILE` stands for
/// system/sphSolution): reads and validates everything first (controlDict,
/// sphSchemes, sphSolution, fluidProperties, g, particleProperties, the walls in
/// constant/boundary and the fluid of the start time), then advances the fluid in time with
/// the chosen pressure solver, writing time folders as controlDict says.
///
/// Per step: re-read controlDict if it changed (runTimeModifiable), choose dt (CFL,
/// solver and write-time bounds), place moving walls, step, check for blow-ups (a NaN or a
/// particle faster than `maxSpeed` stops the run with the particle and step named; nothing
/// is written, so the last written time stays intact) and leaks (more than
/// `maxLeakedFraction` of the fluid behind the walls is a blow-up too), log one line, append to
/// `postProcessing/sphSolve/<startTime>/solverInfo.dat`, write when due.
///
/// A written time folder holds `fluid/` (positions, U, rho, p, id, phase and every other
/// written attribute), the world positions of moving walls in `<wall>/`, and
/// `uniform/time` (the exact time, the step index and the step size, as OpenFOAM's), so
/// that a run restarted from it continues exactly as the uninterrupted run would have:
/// with binary fields (or ascii with writePrecision >= 9 for float, 17 for double) the two
/// write the same fields, bit for bit.
///
/// `system/sphSolution`:
///
/// | key            | meaning                                             | default |
/// |----------------|-----------------------------------------------------|---------|
/// | pressureSolver | the solver and its settings (`type SESPH; ...`)     | required |
/// | timeStep       | TimeStepControl's dictionary                        | cfl defaults |
/// | maxSpeed       | blow-up limit, m/s (L: the size of the case)        | 20 sqrt(2 g L) |
/// | maxLeakedFraction | blow-up limit of the fluid behind walls, in [0, 1] | 0.05 |
class Simulation {
public:
    /// Reads the case. `log` receives the set-up report and the per-step lines. `models`:
    /// where the `models` entries of system/sphSchemes are looked up (sphSolve passes
    /// lib/models' fluidModels(); without it, a case that lists models is an Error). Throws
    /// Error (file, line, key) on bad input; nothing has been written then.
    Simulation(Case run, Log& log, const models::FluidModelRegistry* models = nullptr);
    /// The case at `caseDir`.
    Simulation(const std::filesystem::path& caseDir,
               Log& log,
               const models::FluidModelRegistry* models = nullptr)
        : Simulation(Case(caseDir), log, models) {}
    ~Simulation();
    Simulation(const Simulation&) = delete;  // control_ points into case_
    Simulation& operator=(const Simulation&) = delete;

    /// Runs to the end (or until stopped); returns the exit status (0). Throws Error when
    /// the run blows up.
    int run();

    FluidSystem& system() { return *system_; }
    RunControl& control() { return control_; }
    const std::string& startTimeName() const { return startName_; }

    /// Makes SIGINT and SIGTERM finish the current step, write that time and stop (exit 0).
    static void installSignalHandlers();
    /// Whether a stop was asked for by a signal (or requestStop()).
    static bool stopSignalled();
    /// As if a signal arrived (tests).
    static void requestStop();

    /// Writes the current state as time folder `name` now (atomically).
    void writeTime(const std::string& name);

private:
    void readCase(const models::FluidModelRegistry* models);
    // The fluid models listed in sphSchemes' `models`, created (and told the phases)
    // before the system, whose phases they may make dispersed.
    std::vector<std::unique_ptr<models::FluidModel>> createModels(
        const Dictionary& schemes, const models::FluidModelRegistry* models) const;
    void logSetup();
    double chooseDeltaT();

    Case case_;
    Log& log_;
    RunControl control_;
    TimeStepControl timeStep_;
    FluidProperties fluidProperties_;
    std::unique_ptr<FluidSystem> system_;
    ParticleSources sources_;
    std::unique_ptr<RigidBodies> rigid_;
    ParticleSources::Change stepChange_;  ///< what the sources did in this step
    double stepEnd_ = 0;                  ///< s, the time the step in progress ends at
    std::unique_ptr<PressureSolver> solver_;
    std::unique_ptr<SolverInfo> info_;
    std::vector<std::string> bodyNames_;
    std::string startName_;
    double proposedDeltaT_ = 0;  ///< the step before write-time adjustment (restart state)
    double speedLimit_ = 0;
    double leakLimit_ = 0.05;
    std::string limitedBy_;
};

}  // namespace spindrift::solvers
