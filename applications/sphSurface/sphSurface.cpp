// sphSurface: the fluid's surface at each selected time, as a mesh, a level set and a density
// volume (<time>/surface/), from the particles sphSolve wrote (<time>/fluid/).
#include "core/Args.h"
#include "core/Case.h"
#include "core/Log.h"
#include "core/Progress.h"
#include "core/Stopwatch.h"
#include "surface/MeshCheck.h"
#include "surface/SurfaceReconstruction.h"
#include "surface/VdbWriter.h"

#include <cstdio>
#include <iomanip>
#include <sstream>

using namespace spindrift;
using namespace spindrift::surface;
namespace fs = std::filesystem;

namespace {

std::string seconds(double s) {
    std::ostringstream o;
    o << std::fixed << std::setprecision(s < 10 ? 3 : 1) << s << " s";
    return o.str();
}

// The particle attributes to carry onto the mesh: those surfaceDict names (each must exist),
// or U when the set has it.
std::vector<ParticleAttribute> readAttributes(const SurfaceSettings& settings,
                                              const fs::path& setDir,
                                              std::size_t particles) {
    std::vector<std::string> names = settings.attributes;
    if (settings.defaultAttributes && fs::exists(setDir / "U")) {
        names = {"U"};
    }
    std::vector<ParticleAttribute> out;
    for (const std::string& name : names) {
        const Field f = readField(setDir / name);
        if (f.type() == FieldType::label) {
            throw Error((setDir / name).string() +
                        ": mesh/attributes: expected a scalarField or "
                        "vectorField, found a labelField");
        }
        if (f.size() != particles) {
            throw Error((setDir / name).string() + ": " + std::to_string(f.size()) +
                        " values for " + std::to_string(particles) + " positions");
        }
        out.push_back({name, f.components(), f.values<float>()});
    }
    return out;
}

}  // namespace

int main(int argc, char* argv[]) {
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
        const Dictionary& dict = run.appDict("system/surfaceDict");
        SurfaceReconstruction rec(dict);
        // Every setting is checked before any time is read or written.
        dict.reportUnused();
        std::string defaults;
        for (const std::string& d : dict.defaultsUsed()) {
            defaults += (defaults.empty() ? "" : ", ") + d;
        }
        if (!defaults.empty()) {
            log.info("Defaults: ", defaults);
        }
        const SurfaceSettings& settings = rec.settings();
        const std::string set = args.getOrDefault<std::string>("set", "fluid");

        const TimeSelector select = TimeSelector::fromArgs(args);
        const std::vector<Instant> all = run.times();
        std::vector<Instant> times;
        for (const Instant& t : select(all)) {
            if (fs::exists(run.setPath(t, set) / "positions")) {
                times.push_back(t);
            }
        }
        for (double missing : select.unmatched(all)) {
            log.warning("no time folder matches -time value ", missing);
        }
        if (times.empty()) {
            throw Error(run.root().string() + ": no selected time has " + set +
                        "/positions (run sphSample and sphSolve first)");
        }
        for (const Instant& t : times) {
            if (run.timeName(t.value) != t.name) {
                throw Error(run.timePath(t).string() +
                            ": controlDict's timeFormat/timePrecision "
                            "spell this time '" +
                            run.timeName(t.value) + "'; make them match the folder names");
            }
        }
        log.info("Field ", rec.field().type(), "  particleRadius ", settings.field.particleRadius,
                 "  smoothingLength ", settings.field.smoothingLength, "  cubeSize ",
                 settings.field.cubeSize, "  isoValue ", rec.field().isoValue(), "  times ",
                 times.size());

        Progress progress("sphSurface", static_cast<std::int64_t>(times.size()));
        for (const Instant& t : times) {
            auto timer = log.timer("time");
            const fs::path setDir = run.setPath(t, set);
            std::vector<Vec3> positions;
            std::vector<ParticleAttribute> attributes;
            {
                auto read = log.timer("read");
                positions = readVectorField<Real>(setDir / "positions");
                attributes = readAttributes(settings, setDir, positions.size());
            }
            std::vector<Real> x(positions.size()), y(positions.size()), z(positions.size());
            for (std::size_t i = 0; i < positions.size(); ++i) {
                x[i] = positions[i].x();
                y[i] = positions[i].y();
                z[i] = positions[i].z();
            }
            rec.run(x.data(), y.data(), z.data(), x.size(), attributes, &log);

            double writeSeconds = 0;
            {
                auto write = log.timer("write");
                const auto start = std::chrono::steady_clock::now();
                TimeWriter w = run.writeTime(t.value);
                const fs::path dir = w.setPath("surface");
                if (settings.writePly) {
                    rec.mesh().save(dir / "surface.ply");
                }
                if (settings.writeObj) {
                    rec.mesh().save(dir / "surface.obj");
                }
                if (settings.writeVdb && rec.hasBand()) {
                    VdbMetadata meta;
                    meta.strings = {{"time", t.name}, {"particleSet", set}};
                    meta.numbers = {{"particleRadius", settings.field.particleRadius},
                                    {"smoothingLength", settings.field.smoothingLength},
                                    {"cubeSize", settings.field.cubeSize}};
                    VdbWriter::write(dir / "surface.vdb", rec.band(), meta);
                }
                w.commit();
                writeSeconds = secondsSince(start);
            }
            const auto& tm = rec.timings();
            const std::int64_t voxels = rec.hasBand() ? rec.band().stats().activeVoxels : 0;
            log.info("Time = ", t.name, "  particles = ", rec.particleCount(),
                     "  activeVoxels = ", voxels, "  triangles = ", rec.mesh().triangleCount(),
                     "  sort ", seconds(tm.sort), "  field ", seconds(tm.prepare), "  band ",
                     seconds(tm.band), "  mesh ", seconds(tm.mesh), "  post ", seconds(tm.post),
                     "  write ", seconds(writeSeconds));
            progress.advance();
        }
        progress.finish();
        log.end();
    });
}
