// sphFront: the surge front of a dam break at each selected time (the leading edge of the
// fluid along a direction, spray left out), written to postProcessing/sphFront/front.dat.
#include "core/Args.h"
#include "core/AtomicFile.h"
#include "core/Case.h"
#include "core/Error.h"
#include "core/FieldIO.h"
#include "core/Log.h"
#include "sph/SurgeFront.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace spindrift;
namespace fs = std::filesystem;

namespace {

Vec3d parseVector(const Args& args, const std::string& option, const std::string& fallback) {
    const std::string text = args.getOrDefault<std::string>(option, fallback);
    try {
        const Dictionary d = Dictionary::parse("value " + text + ";", "-" + option);
        const Vec3d v = d.get<Vec3d>("value");
        d.markUsed();
        return v;
    } catch (const Error&) {
        throw Error("-" + option + ": expected a vector '(x y z)', found '" + text + "'");
    }
}

std::string vectorText(const Vec3d& v) {
    std::ostringstream s;
    s << '(' << v.x() << ' ' << v.y() << ' ' << v.z() << ')';
    return s.str();
}

}  // namespace

int main(int argc, char* argv[]) {
    Args args(argc, argv, "sphFront",
              "Write the surge front of the fluid at each selected time (the largest distance "
              "along -direction from -origin over particles with at least -minNeighbours "
              "neighbours within -radius spacings) to postProcessing/sphFront/front.dat");
    args.addOption("direction", "VECTOR", "along which the front runs; default '(1 0 0)'");
    args.addOption("origin", "POINT", "where the distance is 0 (the back wall); default '(0 0 0)'");
    args.addOption("minNeighbours", "N",
                   "neighbours a particle needs to count, so that spray is left out; default 4");
    args.addOption("radius", "SPACINGS",
                   "neighbourhood radius in particle spacings (constant/particleProperties); "
                   "default 2");
    args.addOption("set", "NAME", "the particle set; default fluid");
    return runApplication(args, [&] {
        Log log(args);
        const Case run(args);
        const Vec3d direction = parseVector(args, "direction", "(1 0 0)");
        const Vec3d origin = parseVector(args, "origin", "(0 0 0)");
        const int minNeighbours = args.getOrDefault<int>("minNeighbours", 4);
        const double radiusSpacings = args.getOrDefault<double>("radius", 2.0);
        const std::string set = args.getOrDefault<std::string>("set", "fluid");
        const Dictionary& particles = run.dict("constant/particleProperties");
        const double spacing = particles.getCheck<double>(
            "particleSpacing", [](double v) { return v > 0 && std::isfinite(v); },
            "a spacing > 0 (m)");
        particles.markUsed();
        if (!(radiusSpacings > 0)) {
            throw Error("-radius: expected a number of spacings > 0, found " + args.get("radius"));
        }
        const sph::SurgeFront front(direction, origin, radiusSpacings * spacing, minNeighbours);

        const std::vector<Instant> times = run.selectedTimes(args, log, set);
        if (times.empty()) {
            throw Error(run.path("").string() + ": no selected time folder has " + set +
                        "/positions");
        }
        log.info("Front    : along ", vectorText(front.direction()), " from ", vectorText(origin),
                 ", particles with >= ", minNeighbours, " neighbours within ", front.radius(),
                 " m");

        const fs::path dir = run.path("postProcessing/sphFront");
        fs::create_directories(dir);
        const fs::path file = dir / "front.dat";
        AtomicFile atomic(file);
        const fs::path& staging = atomic.path();
        {
            std::ofstream out(staging, std::ios::trunc);
            if (!out) {
                throw Error(staging.string() + ": cannot write");
            }
            out << "# Surge front of set " << set << ": max (x - origin) . direction over "
                << "particles with >= " << minNeighbours << " neighbours within " << front.radius()
                << " m\n"
                << "# direction " << vectorText(front.direction()) << "  origin "
                << vectorText(origin) << '\n'
                << "# Time front\n"
                << "# [s] [m]\n";
            for (const Instant& t : times) {
                const std::vector<Vec3> x =
                    readVectorField<Real>(run.setPath(t, set) / "positions");
                sph::VectorField positions;
                positions.resize(x.size());
                for (std::size_t i = 0; i < x.size(); ++i) {
                    positions.set(i, x[i]);
                }
                const sph::SurgeFront::Result r = front.measure(positions);
                if (r.particle < 0) {
                    log.warning("time ", t.name, ": none of the ", x.size(),
                                " particles has enough neighbours; no front written");
                    continue;
                }
                char line[96];
                std::snprintf(line, sizeof line, "%.10g %.8g\n", t.value, r.front);
                out << line;
                log.info("Time = ", t.name, "  front = ", r.front, " m  (", r.counted, " of ",
                         x.size(), " particles counted)");
            }
            if (!out.flush()) {
                throw Error(staging.string() + ": write failed");
            }
        }
        atomic.commit();
        log.info("Written ", file.string());
        log.end();
    });
}
