// sphToVTK: writes the particle sets and surface meshes of a case for ParaView, as OpenFOAM's
// foamToVTK (lib/geometry/VtkExport).
#include "core/Args.h"
#include "core/Case.h"
#include "core/Log.h"
#include "geometry/VtkExport.h"

int main(int argc, char* argv[]) {
    using namespace spindrift;
    Args args(argc, argv, "sphToVTK",
              "Write every particle set of the selected times (each folder <time>/<set>/ with "
              "a positions field) and of constant/boundary/ to VTK/ as XML .vtp and legacy "
              "binary .vtk files, all fields as point arrays, with a VTK/<set>.pvd series per "
              "set (as foamToVTK). Surface meshes <time>/surface/<name>.ply become polygon "
              "sets 'surface' (surface.ply) or 'surface_<name>', their vertex attributes "
              "point arrays.");
    args.addFlag("noZero", "leave out the 0 folder");
    args.addFlag("noBoundary", "leave out constant/boundary/");
    args.addOption("fields", "LIST", "write only these fields, e.g. '(U rho)' (positions always)");
    args.addOption("format", "WORD",
                   "vtp (XML, with the .pvd series), vtk (legacy binary) or both (default)");
    return runApplication(args, [&] {
        Log log(args);
        const Case run(args);
        geometry::VtkExport::Options options;
        const std::string format = args.getOrDefault<std::string>("format", "both");
        if (format != "both" && format != "vtp" && format != "vtk") {
            throw Error("-format: expected vtp, vtk or both, found '" + format + "'");
        }
        options.vtp = format != "vtk";
        options.vtk = format != "vtp";
        if (args.found("fields")) {
            options.fields = geometry::parseFieldList(args.get("fields"));
        }
        options.boundary = !args.found("noBoundary");
        std::vector<Instant> times = run.selectedTimes(args, log);
        if (args.found("noZero")) {
            std::erase_if(times, [](const Instant& t) { return t.value == 0.0; });
        }
        geometry::VtkExport(run, log, options).run(times);
        log.end();
    });
}
