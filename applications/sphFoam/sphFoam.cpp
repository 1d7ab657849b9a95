// sphFoam: spray, foam and air bubbles on top of a finished fluid simulation (Ihmsen,
// Akinci, Akinci and Teschner 2012), read from the fluid time folders sphSolve wrote.
#include "core/Args.h"
#include "core/Case.h"
#include "core/CaseLock.h"
#include "core/Log.h"
#include "whitewater/WhitewaterSimulation.h"

#include <iomanip>
#include <sstream>

int main(int argc, char* argv[]) {
    using namespace spindrift;
    Args args(argc, argv, "sphFoam",
              "Generate and advect diffuse particles (spray, foam, bubbles) over the fluid "
              "time folders of a case, writing <t>/whitewater as system/foamDict says");
    return runApplication(args, [&] {
        Log log(args);
        const Case run(args);
        // One sphFoam per case: two would interleave whitewater of different histories.
        const CaseLock lock(run.root(), "sphFoam", &log);
        whitewater::WhitewaterSimulation simulation(run, log, args);
        const whitewater::WhitewaterStats stats = simulation.run();
        const double rate = stats.advectSeconds > 0
                                ? double(stats.advected) / (stats.advectSeconds * stats.threads)
                                : 0.0;
        const double cpuRate =
            stats.advectCpuSeconds > 0 ? double(stats.advected) / stats.advectCpuSeconds : 0.0;
        std::ostringstream r, c;
        r << std::setprecision(3) << rate;
        c << std::setprecision(3) << cpuRate;
        log.info("Diffuse  : ", stats.generated, " made, ", stats.removed, " removed, ",
                 stats.advected, " particle-steps advected in ", stats.advectSeconds,
                 " s = ", r.str(), " per second per core (", stats.threads, " threads); ",
                 stats.advectCpuSeconds, " s of CPU = ", c.str(), " per CPU-second");
        log.end();
    });
}
