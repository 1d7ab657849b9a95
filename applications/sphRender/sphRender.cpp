// sphRender: ray traces the surfaces, volumes and particles of each selected time of a case
// into postProcessing/sphRender/<view>/<view>_<time>.png, as system/renderDict describes.

#include "core/Args.h"
#include "core/Case.h"
#include "core/Error.h"
#include "core/Log.h"
#include "core/Progress.h"
#include "render/CaseRenderer.h"
#include "render/RenderSettings.h"

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

using namespace spindrift;

namespace {

std::string seconds(double s) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g s", s);
    return text;
}

/// "12.3 M" style rate.
std::string formatRate(double perSecond) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g M", perSecond / 1e6);
    return text;
}

/// The views named by `-view a,b` (all when not given); an unknown name lists the valid ones.
std::vector<const render::ViewSettings*> selectViews(const render::RenderSettings& s,
                                                     const Args& args) {
    std::vector<const render::ViewSettings*> out;
    if (!args.found("view")) {
        for (const auto& v : s.views) {
            out.push_back(&v);
        }
        return out;
    }
    std::stringstream list(args.get("view"));
    std::string name;
    while (std::getline(list, name, ',')) {
        const render::ViewSettings* found = nullptr;
        for (const auto& v : s.views) {
            found = v.name == name ? &v : found;
        }
        if (!found) {
            std::string valid;
            for (const auto& v : s.views) {
                valid += (valid.empty() ? "" : ", ") + v.name;
            }
            throw Error("-view: unknown view '" + name + "'; renderDict has: " + valid);
        }
        out.push_back(found);
    }
    return out;
}

}  // namespace

int main(int argc, char* argv[]) {
    Args args(argc, argv, "sphRender",
              "Ray trace the surfaces, volumes and particles of each time into PNG images");
    args.addOption("view", "NAMES", "render only these views of renderDict (comma-separated)");
    return runApplication(args, [&] {
        Log log(args);
        Case run(args);
        if (!args.found("dict") && !run.found("system/renderDict")) {
            throw Error(run.path("system/renderDict").string() +
                        ": no such file (copy the annotated etc/renderDict and set its views)");
        }
        const render::RenderSettings settings =
            render::RenderSettings::read(run.appDict("system/renderDict"));
        const auto views = selectViews(settings, args);
        const auto times = run.selectedTimes(args);
        if (times.empty()) {
            throw Error(run.root().string() +
                        ": no time folder selected (run sphSolve, or check -time)");
        }
        render::CaseRenderer renderer(run, settings);
        // Every input of every frame is checked before the first image is written.
        for (const Instant& t : times) {
            renderer.check(t, views);
        }
        log.info("Rendering ", times.size(), " time(s) x ", views.size(), " view(s), ",
                 settings.options.samples, " samples per pixel");

        render::StageTimes total;
        Progress progress("sphRender", std::int64_t(times.size() * views.size()));
        for (std::size_t frame = 0; frame < times.size(); ++frame) {
            const Instant& t = times[frame];
            for (const auto& r : renderer.render(t, views, std::uint32_t(frame))) {
                const auto& s = r.times;
                const double rays =
                    double(r.stats.cameraRays + r.stats.secondaryRays + r.stats.shadowRays);
                log.info("Time = ", t.name, "  view ", r.view, "  triangles ", r.triangles,
                         "  particles ", r.particles, "  load ", seconds(s.load), "  bvh ",
                         seconds(s.bvh), "  surface ", seconds(s.surface), "  volume ",
                         seconds(s.volume), "  particles ", seconds(s.particles), "  write ",
                         seconds(s.write), "  ",
                         formatRate(rays / std::max(1e-9, s.surface + s.volume)), " rays/s  ",
                         r.stats.volumeSamples > 0
                             ? formatRate(double(r.stats.volumeSamples)) + " volume samples  "
                             : std::string(),
                         "-> ", r.file.string());
                total.load += s.load;
                total.bvh += s.bvh;
                total.surface += s.surface;
                total.volume += s.volume;
                total.particles += s.particles;
                total.write += s.write;
                progress.advance();
            }
        }
        progress.finish();
        for (const auto* v : views) {
            renderer.writeSequence(v->name);
        }
        log.info("Stages: load ", seconds(total.load), ", bvh ", seconds(total.bvh), ", surface ",
                 seconds(total.surface), ", volume ", seconds(total.volume), ", particles ",
                 seconds(total.particles), ", write ", seconds(total.write));
        log.end();
    });
}
