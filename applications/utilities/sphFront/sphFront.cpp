// sphFront: the surge front of a dam break at each selected time (the leading edge of the
// fluid along a direction, spray left out), written to postProcessing/sphFront/front.dat.
#include "core/Args.h"
#include "core/Case.h"
#include "core/Error.h"
#include "core/Log.h"
#include "sph/FrontHistory.h"

#include <cmath>

using namespace spindrift;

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
        const double spacing = run.particleProperties().spacing();
        if (!(radiusSpacings > 0)) {
            throw Error("-radius: expected a number of spacings > 0, found " + args.get("radius"));
        }
        const sph::SurgeFront front(direction, origin, radiusSpacings * spacing, minNeighbours);

        sph::writeFrontHistory(run, front, set, run.selectedTimes(args, log, set), log);
        log.end();
    });
}
