#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace spindrift::solvers {

/// What one step did, for the log line and `solverInfo.dat`.
struct StepStats {
    double time = 0;                 ///< s, at the end of the step
    double deltaT = 0;               ///< s
    long particles = 0;              ///< fluid particles
    double avgDensityError = 0;      ///< mean of max(rho - rho0, 0) / rho0, percent
    double maxDensityError = 0;      ///< largest max(rho - rho0, 0) / rho0, percent
    int iterations = 0;              ///< pressure solver iterations (1 for SESPH)
    double neighbourSearchTime = 0;  ///< s of wall time
    double pressureTime = 0;         ///< s of wall time in the pressure solver
    double wallTime = 0;             ///< s of wall time of the whole step
    double clockTime = 0;            ///< s of wall time since the run started
    long leaked = 0;                 ///< fluid particles outside the walls after the step
    double maxSpeed = 0;             ///< m/s
    long created = 0;                ///< fluid particles the emitters made in the step
    long removed = 0;                ///< fluid particles that left in the step (sinks, bubbles)
};

/// `postProcessing/sphSolve/<startTime>/solverInfo.dat`: one line per step, whitespace
/// separated, a `#` header naming the columns with their units, as OpenFOAM's
/// function-object files (so gnuplot, numpy.loadtxt and pandas read it directly):
///
/// ```
/// # Time deltaT particles avgDensityError maxDensityError iterations neighbourSearch
///   pressure wallTime leaked maxSpeed clockTime created removed    (one line in the file)
/// # [s] [s] [] [%] [%] [] [s] [s] [s] [] [m/s] [s] [] []
/// ```
/// A restarted run writes to the folder of its own start time, as OpenFOAM does, so that
/// the record of the first run is kept. Each line is flushed, so the file can be followed
/// while the run goes on.
class SolverInfo {
public:
    /// Creates the folder and the file (truncating one left by an earlier run from the same
    /// start time). Throws Error when it cannot.
    SolverInfo(const std::filesystem::path& caseDir, const std::string& startTimeName);

    /// Appends the step's row. Returns the system's reason ("No space left on device") the
    /// first time a row cannot be written, so that the caller can say so once; "" else. The
    /// record is the run's diary, not its result: a full disk stops the run at the next
    /// time folder, with that folder's error.
    std::string write(const StepStats& s);

    const std::filesystem::path& path() const { return path_; }

    /// The column names, in order.
    static const char* header();

private:
    std::filesystem::path path_;
    std::ofstream out_;
    bool failed_ = false;
};

}  // namespace spindrift::solvers
