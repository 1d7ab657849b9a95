#include "geometry/SampleWriter.h"

#include "core/AtomicDirectory.h"
#include "core/FieldIO.h"

#include <numeric>

namespace spindrift::geometry {

void writeSample(const Case& run, const SampleResult& result, Log& log) {
    const auto& fluid = result.fluid;
    std::vector<Vec3> positions(fluid.size()), velocities(fluid.size());
    std::vector<Index> ids(fluid.size()), phases(fluid.size());
    for (std::size_t i = 0; i < fluid.size(); ++i) {
        positions[i] = fluid.positions[i].cast<Real>();
        velocities[i] = fluid.velocities[i].cast<Real>();
        ids[i] = static_cast<Index>(i);
        phases[i] = static_cast<Index>(fluid.phase[i]);
    }
    TimeWriter time = run.writeTime(run.control().startTime);
    time.writeFields("fluid",
                     {Field::vectors("positions", positions), Field::vectors("U", velocities),
                      Field::labels("id", ids), Field::labels("phase", phases)});

    AtomicDirectory boundaries(run.path("constant/boundary"));
    for (const auto& b : result.boundaries) {
        const auto dir = boundaries.path() / b.name;
        std::filesystem::create_directories(dir);
        FieldWriteOptions options = run.writeOptions();
        options.location = "constant/boundary/" + b.name;
        std::vector<Vec3> p(b.particles.size()), n(b.particles.size());
        std::vector<Real> v(b.particles.size());
        for (std::size_t i = 0; i < b.particles.size(); ++i) {
            p[i] = b.particles.positions[i].cast<Real>();
            n[i] = b.particles.normals[i].cast<Real>();
            v[i] = static_cast<Real>(b.particles.volumes[i]);
        }
        writeField(dir / "positions", Field::vectors("positions", p), options);
        writeField(dir / "volume", Field::scalars("volume", v), options);
        writeField(dir / "normals", Field::vectors("normals", n), options);
        b.distance.write(boundaries.path() / (b.name + ".vdb"), "surface");
        b.surface.save(boundaries.path() / (b.name + ".ply"));
    }
    time.commit();
    boundaries.commit();
    result.particleProperties.write(run.path("constant/particleProperties"));
    const std::size_t walls =
        std::accumulate(result.boundaries.begin(), result.boundaries.end(), std::size_t{0},
                        [](std::size_t a, const auto& b) { return a + b.particles.size(); });
    log.info("wrote ", fluid.size(), " fluid particles to ", time.timeName(), "/fluid and ", walls,
             " boundary particles to constant/boundary");
}

}  // namespace spindrift::geometry
