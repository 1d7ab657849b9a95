// sphSample: geometry into particles. Reads system/sampleDict (lib/geometry/SampleScene) and
// constant/fluidProperties, writes 0/fluid/{positions,U,id,phase},
// constant/boundary/<name>/{positions,volume,normals} (plus <name>.vdb and <name>.ply, its
// distance grid and surface) and constant/particleProperties.
#include "core/Args.h"
#include "core/Case.h"
#include "core/CaseLock.h"
#include "core/Log.h"
#include "geometry/SampleScene.h"
#include "geometry/SampleWriter.h"

int main(int argc, char* argv[]) {
    using namespace spindrift;
    Args args(
        argc, argv, "sphSample",
        "Sample the geometry of system/sampleDict into fluid particles (0/fluid) and boundary "
        "particles (constant/boundary)");
    args.noTimeOptions();
    return runApplication(args, [&] {
        Log log(args);
        Case run(args);
        // sphSample rewrites what sphSolve reads and writes (0/, constant/): it holds
        // sphSolve's lock, so that neither runs on the case while the other does.
        const CaseLock lock(run.root(), "sphSolve", &log, "sphSample");
        const Dictionary& sampleDict = run.appDict("system/sampleDict");
        const FluidProperties fluidProperties = run.fluidProperties();
        const Vec3d g = run.gravity(&log);  // orients oceans

        // Everything is read and checked, then sampled, before anything is written.
        geometry::SampleResult result;
        {
            auto timer = log.timer("read");
            const geometry::SampleScene scene(sampleDict, fluidProperties, g, run.root());
            timer.stop();
            result = scene.sample(log);
        }

        auto timer = log.timer("write");
        geometry::writeSample(run, result, log);
        timer.stop();
        log.end();
    });
}
