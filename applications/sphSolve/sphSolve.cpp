// sphSolve: advances the fluid particles of a case in time (lib/solvers/Simulation).
#include "core/Args.h"
#include "core/AtomicDirectory.h"
#include "core/Case.h"
#include "core/CaseLock.h"
#include "core/Log.h"
#include "models/FluidModel.h"
#include "solvers/Simulation.h"

#include <utility>

int main(int argc, char* argv[]) {
    using namespace spindrift;
    Args args(argc, argv, "sphSolve",
              "Advance the fluid particles in time with the pressure solver of "
              "system/sphSolution (or -dict FILE), writing time folders as "
              "system/controlDict says");
    args.noTimeOptions();
    return runApplication(args, [&] {
        Log log(args);
        Case run(args);
        const CaseLock lock(run.root(), "sphSolve", &log);  // one sphSolve per case
        removeStaleTemporaries(run.root());  // what killed runs left half-written or half-removed
        solvers::Simulation::installSignalHandlers();
        solvers::Simulation simulation(std::move(run), log, &models::fluidModels());
        const int status = simulation.run();
        log.end();
        return status;
    });
}
