#pragma once

#include "core/Case.h"
#include "core/Types.h"
#include "sph/Kernel.h"
#include "sph/NeighbourSearch.h"
#include "whitewater/DiffuseParticles.h"
#include "whitewater/FoamSettings.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace spindrift {
class Args;
class Log;
}  // namespace spindrift

namespace spindrift::whitewater {

/// What a whole run did, for the log's last lines and the benchmark.
struct WhitewaterStats {
    std::int64_t generated = 0;
    std::int64_t removed = 0;
    std::int64_t advected = 0;  ///< sum over steps of the particles moved in the step
    double advectSeconds = 0;   ///< wall time in DiffuseAdvection::advance
    /// CPU time of the process (all threads) in DiffuseAdvection::advance: on a shared
    /// machine the wall time counts the waits for a core, this does not.
    double advectCpuSeconds = 0;
    int threads = 1;
    std::array<std::int64_t, 3> last{0, 0, 0};  ///< spray, foam, bubbles at the last time
};

/// sphFoam's run (Ihmsen, Akinci, Akinci and Teschner 2012): walks the fluid time folders
/// of a case in order and writes `<t>/whitewater/{positions,U,type,lifetime,id}` for each.
///
/// Steps are as large as the interval between two written fluid times, split into
/// `subSteps` equal sub-steps when asked; the fluid inside an interval is interpolated
/// linearly between the two written times, particle by particle (FluidFrame::interpolate).
/// Each (sub-)step from t to t + dt: new particles from the fluid at t (DiffuseGenerator),
/// then every particle classified and moved with the fluid at t + dt (DiffuseAdvection),
/// then removals (DiffuseRemoval). The first selected time has no whitewater (an empty set
/// is written); every later one has what the steps up to it made. A fluid time that a
/// running sphSolve's purgeWrite removes during the run is skipped with a warning: the step
/// then spans from the time before it to the time after, and nothing is written into it.
///
/// Inputs: the fluid's `positions` and `U` (id when present, to match particles between
/// times; rho and p are not needed), `constant/g`, the particle spacing and volume
/// (`constant/particleProperties`), the rest density (`constant/fluidProperties`), the
/// kernel (`system/sphSchemes`), and system/foamDict (FoamSettings; foamDict keys override
/// the case's spacing, support and density). Everything is read and checked before any
/// output is opened. Writes are atomic per time (TimeWriter); counts per type per time go
/// to the log and to `postProcessing/sphFoam/foamInfo.dat`.
class WhitewaterSimulation {
public:
    /// Reads and checks every input; `times` are the fluid times to walk (selected by
    /// -time / -latestTime in the application).
    WhitewaterSimulation(const Case& run, Log& log, std::vector<Instant> times);
    /// The same from the application's arguments.
    WhitewaterSimulation(const Case& run, Log& log, const Args& args);

    /// Runs every step and writes every time. Returns the totals.
    WhitewaterStats run();

    const FoamSettings& settings() const { return settings_; }
    const std::vector<Instant>& times() const { return times_; }
    Real particleSpacing() const { return spacing_; }
    Real particleMass() const { return mass_; }
    const Vec3& gravity() const { return gravity_; }

    /// The header lines of foamInfo.dat.
    static const char* infoHeader();

private:
    void readInputs();

    const Case& case_;
    Log& log_;
    std::vector<Instant> times_;
    std::size_t vanished_ = 0;  ///< times listed that were gone when looked at
    FoamSettings settings_;
    Real spacing_ = 0;
    Real mass_ = 0;
    Vec3 gravity_ = Vec3::Zero();
    std::optional<sph::Kernel> kernel_;
    sph::NeighbourSearchSettings searchSettings_;
};

}  // namespace spindrift::whitewater
