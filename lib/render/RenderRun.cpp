#include "render/RenderRun.h"

#include "core/EditDistance.h"
#include "core/Error.h"
#include "core/Progress.h"
#include "render/CaseRenderer.h"

#include <algorithm>
#include <cstdio>

namespace spindrift::render {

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

}  // namespace

std::vector<const ViewSettings*> selectViews(const RenderSettings& settings,
                                             const std::vector<std::string>& names) {
    std::vector<const ViewSettings*> out;
    if (names.empty()) {
        for (const auto& v : settings.views) {
            out.push_back(&v);
        }
        return out;
    }
    for (const std::string& name : names) {
        const auto it = std::find_if(settings.views.begin(), settings.views.end(),
                                     [&](const ViewSettings& v) { return v.name == name; });
        if (it == settings.views.end()) {
            std::vector<std::string> valid;
            for (const auto& v : settings.views) {
                valid.push_back(v.name);
            }
            throw Error("-view: " + unknownNameMessage(name, valid) + " (views of renderDict)");
        }
        out.push_back(&*it);
    }
    return out;
}

void renderCase(const Case& run,
                const RenderSettings& settings,
                const std::vector<const ViewSettings*>& views,
                const std::vector<Instant>& times,
                Log& log) {
    if (times.empty()) {
        throw Error(run.root().string() +
                    ": no time folder selected (run sphSolve, or check -time)");
    }
    CaseRenderer renderer(run, settings);
    // A running sphSolve's purgeWrite may remove times under this run: each is skipped
    // with a warning (Case::unlessVanished), whether it goes before or while it is drawn.
    std::vector<Instant> present;
    for (const Instant& t : times) {
        if (run.unlessVanished(t, log, [&] { renderer.check(t, views); })) {
            present.push_back(t);
        }
    }
    log.info("Rendering ", present.size(), " time(s) x ", views.size(), " view(s), ",
             settings.options.samples, " samples per pixel");

    StageTimes total;
    Progress progress("sphRender", std::int64_t(present.size() * views.size()));
    for (std::size_t frame = 0; frame < present.size(); ++frame) {
        const Instant& t = present[frame];
        std::vector<ViewResult> results;
        run.unlessVanished(t, log,
                           [&] { results = renderer.render(t, views, std::uint32_t(frame)); });
        for (const auto& r : results) {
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
}

}  // namespace spindrift::render
