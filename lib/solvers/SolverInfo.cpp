#include "solvers/SolverInfo.h"

#include "core/Error.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>

namespace spindrift::solvers {

const char* SolverInfo::header() {
    return "Time deltaT particles avgDensityError maxDensityError iterations neighbourSearch "
           "pressure wallTime leaked maxSpeed clockTime created removed";
}

SolverInfo::SolverInfo(const std::filesystem::path& caseDir, const std::string& startTimeName) {
    const std::filesystem::path dir = caseDir / "postProcessing" / "sphSolve" / startTimeName;
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    path_ = dir / "solverInfo.dat";
    out_.open(path_, std::ios::out | std::ios::trunc);
    if (ec || !out_) {
        throw Error(path_.string() + ": cannot create the solver record");
    }
    out_ << "# " << header() << '\n' << "# [s] [s] [] [%] [%] [] [s] [s] [s] [] [m/s] [s] [] []\n";
    out_.flush();
}

std::string SolverInfo::write(const StepStats& s) {
    // %.10g keeps the time exact enough to tell steps of 1e-6 s apart at t = 1000 s.
    char line[320];
    std::snprintf(line, sizeof line,
                  "%.10g %.6e %ld %.6e %.6e %d %.6e %.6e %.6e %ld %.6e %.6e %ld %ld\n", s.time,
                  s.deltaT, s.particles, s.avgDensityError, s.maxDensityError, s.iterations,
                  s.neighbourSearchTime, s.pressureTime, s.wallTime, s.leaked, s.maxSpeed,
                  s.clockTime, s.created, s.removed);
    errno = 0;
    out_ << line;
    out_.flush();
    if (out_ || failed_) {
        return {};
    }
    failed_ = true;
    return errno != 0 ? std::strerror(errno) : "the write failed";
}

}  // namespace spindrift::solvers
