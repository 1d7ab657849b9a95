#include "surface/CaseReconstruction.h"

#include "core/Progress.h"
#include "core/Stopwatch.h"
#include "surface/VdbWriter.h"

#include <iomanip>
#include <sstream>

namespace spindrift::surface {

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

CaseReconstruction::CaseReconstruction(const Case& run, Log& log, std::string set)
    : case_(run), log_(log), set_(std::move(set)), rec_(run.appDict("system/surfaceDict")) {
    const Dictionary& dict = run.appDict("system/surfaceDict");
    dict.reportUnused();
    std::string defaults;
    for (const std::string& d : dict.defaultsUsed()) {
        defaults += (defaults.empty() ? "" : ", ") + d;
    }
    if (!defaults.empty()) {
        log_.info("Defaults: ", defaults);
    }
}

void CaseReconstruction::run(const std::vector<Instant>& times) {
    if (times.empty()) {
        throw Error(case_.root().string() + ": no selected time has " + set_ +
                    "/positions (run sphSample and sphSolve first)");
    }
    for (const Instant& t : times) {
        if (case_.timeName(t.value) != t.name) {
            throw Error(case_.timePath(t).string() +
                        ": controlDict's timeFormat/timePrecision spell this time '" +
                        case_.timeName(t.value) + "'; make them match the folder names");
        }
    }
    const SurfaceSettings& s = rec_.settings();
    log_.info("Field ", rec_.field().type(), "  particleRadius ", s.field.particleRadius,
              "  smoothingLength ", s.field.smoothingLength, "  cubeSize ", s.field.cubeSize,
              "  isoValue ", rec_.field().isoValue(), "  times ", times.size());
    Progress progress("sphSurface", static_cast<std::int64_t>(times.size()));
    for (const Instant& t : times) {
        // A running sphSolve's purgeWrite may remove the time meanwhile: skipped, not fatal.
        case_.unlessVanished(t, log_, [&] { runTime(t); });
        progress.advance();
    }
    progress.finish();
}

void CaseReconstruction::runTime(const Instant& t) {
    auto timer = log_.timer("time");
    const SurfaceSettings& settings = rec_.settings();
    const fs::path setDir = case_.setPath(t, set_);
    std::vector<Vec3> positions;
    std::vector<ParticleAttribute> attributes;
    {
        auto read = log_.timer("read");
        positions = readVectorField<Real>(setDir / "positions");
        attributes = readAttributes(settings, setDir, positions.size());
    }
    std::vector<Real> x(positions.size()), y(positions.size()), z(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
        x[i] = positions[i].x();
        y[i] = positions[i].y();
        z[i] = positions[i].z();
    }
    rec_.run(x.data(), y.data(), z.data(), x.size(), attributes, &log_);

    double writeSeconds = 0;
    {
        auto write = log_.timer("write");
        const auto start = SteadyClock::now();
        TimeWriter w = case_.writeTime(t.value, TimeWriter::Existing::addSets);
        const fs::path dir = w.setPath("surface");
        if (settings.writePly) {
            rec_.mesh().save(dir / "surface.ply");
        }
        if (settings.writeObj) {
            rec_.mesh().save(dir / "surface.obj");
        }
        if (settings.writeVdb && rec_.hasBand()) {
            VdbMetadata meta;
            meta.strings = {{"time", t.name}, {"particleSet", set_}};
            meta.numbers = {{"particleRadius", settings.field.particleRadius},
                            {"smoothingLength", settings.field.smoothingLength},
                            {"cubeSize", settings.field.cubeSize}};
            VdbWriter::write(dir / "surface.vdb", rec_.band(), meta);
        }
        w.commit();
        writeSeconds = secondsSince(start);
    }
    const auto& tm = rec_.timings();
    const std::int64_t voxels = rec_.hasBand() ? rec_.band().stats().activeVoxels : 0;
    log_.info("Time = ", t.name, "  particles = ", rec_.particleCount(),
              "  activeVoxels = ", voxels, "  triangles = ", rec_.mesh().triangleCount(), "  sort ",
              seconds(tm.sort), "  field ", seconds(tm.prepare), "  band ", seconds(tm.band),
              "  mesh ", seconds(tm.mesh), "  post ", seconds(tm.post), "  write ",
              seconds(writeSeconds));
}

}  // namespace spindrift::surface
