#pragma once

#include <chrono>

namespace spindrift {

/// Wall time of the logs' timings, solverInfo's `wallTime` and the benchmarks' figures:
/// steady, so a clock change during a run never makes a step take negative time.
using SteadyClock = std::chrono::steady_clock;

/// Seconds of wall time since `start`.
inline double secondsSince(SteadyClock::time_point start) {
    return std::chrono::duration<double>(SteadyClock::now() - start).count();
}

}  // namespace spindrift
