#include "sph/FrontHistory.h"

#include "core/AtomicFile.h"
#include "core/Error.h"
#include "core/FieldIO.h"
#include "sph/VectorField.h"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace spindrift::sph {

namespace fs = std::filesystem;

namespace {

std::string vectorText(const Vec3d& v) {
    std::ostringstream s;
    s << '(' << v.x() << ' ' << v.y() << ' ' << v.z() << ')';
    return s.str();
}

}  // namespace

void writeFrontHistory(const Case& run,
                       const SurgeFront& front,
                       const std::string& set,
                       const std::vector<Instant>& times,
                       Log& log) {
    if (times.empty()) {
        throw Error(run.path("").string() + ": no selected time folder has " + set + "/positions");
    }
    log.info("Front    : along ", vectorText(front.direction()), " from ",
             vectorText(front.origin()), ", particles with >= ", front.minNeighbours(),
             " neighbours within ", front.radius(), " m");

    const fs::path dir = run.path("postProcessing/sphFront");
    fs::create_directories(dir);
    const fs::path file = dir / "front.dat";
    AtomicFile atomic(file);
    {
        std::ofstream out(atomic.path(), std::ios::trunc);
        if (!out) {
            throw Error(file.string() + ": cannot write");
        }
        out << "# Surge front of set " << set << ": max (x - origin) . direction over "
            << "particles with >= " << front.minNeighbours() << " neighbours within "
            << front.radius() << " m\n"
            << "# direction " << vectorText(front.direction()) << "  origin "
            << vectorText(front.origin()) << '\n'
            << "# Time front\n"
            << "# [s] [m]\n";
        for (const Instant& t : times) {
            // A running sphSolve's purgeWrite may remove the time meanwhile: skipped with a
            // warning (Case::unlessVanished), as every reader of a case does.
            run.unlessVanished(t, log, [&] {
                const std::vector<Vec3> x =
                    readVectorField<Real>(run.setPath(t, set) / "positions");
                VectorField positions;
                positions.resize(x.size());
                for (std::size_t i = 0; i < x.size(); ++i) {
                    positions.set(i, x[i]);
                }
                const SurgeFront::Result r = front.measure(positions);
                if (r.particle < 0) {
                    log.warning("time ", t.name, ": none of the ", x.size(),
                                " particles has enough neighbours; no front written");
                    return;
                }
                char line[96];
                std::snprintf(line, sizeof line, "%.10g %.8g\n", t.value, r.front);
                out << line;
                log.info("Time = ", t.name, "  front = ", r.front, " m  (", r.counted, " of ",
                         x.size(), " particles counted)");
            });
        }
        if (!out.flush()) {
            throw Error(file.string() + ": write failed");
        }
    }
    atomic.commit();
    log.info("Written ", file.string());
}

}  // namespace spindrift::sph
