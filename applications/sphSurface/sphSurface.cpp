// sphSurface: the fluid's surface at each selected time, as a mesh, a level set and a density
// volume (<time>/surface/), from the particles sphSolve wrote (<time>/fluid/).
#include "core/Args.h"
#include "core/Case.h"
#include "core/Log.h"
#include "surface/CaseReconstruction.h"

int main(int argc, char* argv[]) {
    using namespace spindrift;
    Args args(argc, argv, "sphSurface",
              "Reconstruct the fluid surface of each selected time from its particles "
              "(<time>/<set>/positions, and U for the mesh's vertex velocities) with the "
              "settings of system/surfaceDict, and write <time>/surface/: surface.ply (binary, "
              "normals and attributes), surface.obj when asked, and surface.vdb with the level "
              "set `surface` and the fog volume `density`. Each time's folder appears whole or "
              "not at all.");
    args.addOption("set", "NAME", "the particle set to reconstruct (default: fluid)");
    return runApplication(args, [&] {
        Log log(args);
        const Case run(args);
        const std::string set = args.getOrDefault<std::string>("set", "fluid");
        surface::CaseReconstruction reconstruction(run, log, set);  // every setting checked
        reconstruction.run(run.selectedTimes(args, log, set));
        log.end();
    });
}
