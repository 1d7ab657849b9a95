// sphRender: ray traces the surfaces, volumes and particles of each selected time of a case
// into postProcessing/sphRender/<view>/<view>_<time>.png, as system/renderDict describes
// (lib/render/RenderRun).
#include "core/Args.h"
#include "core/Case.h"
#include "core/Error.h"
#include "core/Log.h"
#include "render/RenderRun.h"

#include <sstream>

int main(int argc, char* argv[]) {
    using namespace spindrift;
    Args args(argc, argv, "sphRender",
              "Ray trace the surfaces, volumes and particles of each time into PNG images");
    args.addOption("view", "NAMES", "render only these views of renderDict (comma-separated)");
    return runApplication(args, [&] {
        Log log(args);
        const Case run(args);
        if (!args.found("dict") && !run.found("system/renderDict")) {
            throw Error(run.path("system/renderDict").string() +
                        ": no such file (copy the annotated etc/renderDict and set its views)");
        }
        const render::RenderSettings settings =
            render::RenderSettings::read(run.appDict("system/renderDict"));
        std::vector<std::string> names;
        std::stringstream list(args.getOrDefault<std::string>("view", ""));
        for (std::string name; std::getline(list, name, ',');) {
            names.push_back(name);
        }
        const auto views = render::selectViews(settings, names);
        render::renderCase(run, settings, views, run.selectedTimes(args, log), log);
        log.end();
    });
}
