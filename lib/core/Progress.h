#pragma once

#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <iostream>
#include <mutex>
#include <string>

namespace spindrift {

/// Progress of a long loop, as pbrt's ProgressReporter: on a terminal a bar redrawn in place
/// with `\r` (at most ten times a second), otherwise (a log file) a line at every 10%, so
/// that `log.sphSolve` stays short. Each report has the elapsed time and the estimated time
/// left, extrapolated linearly from the rate so far.
///
/// ```cpp
/// Progress progress("sphSurface", times.size());
/// parallelFor(0, n, [&](std::int64_t i) { work(i); progress.advance(); });
/// progress.finish();
/// ```
/// Terminal: `sphSurface [##########          ]  50%  6/12  3.1 s  ETA 3.1 s`.
/// Log file: `sphSurface: 50% (6/12), 3.1 s elapsed, ETA 3.1 s`.
/// advance() may be called from worker threads.
class Progress {
public:
    /// Seconds from an arbitrary origin; replaceable for tests.
    using Clock = std::function<double()>;

    /// Reports to stderr, as a bar when stderr is a terminal.
    Progress(std::string label, std::int64_t total);
    /// Reports to `out`, as a bar when `terminal`; `clock` gives the time in seconds.
    Progress(std::string label,
             std::int64_t total,
             std::ostream& out,
             bool terminal,
             Clock clock = steadyClock());
    /// Calls finish(), unless an exception is unwinding the stack: the work did not finish,
    /// so nothing claims 100% before the error line (a drawn bar's line is ended).
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    /// Adds `n` units of work done.
    void advance(std::int64_t n = 1);
    /// Reports 100% (when not reported yet) and ends the bar's line. Idempotent.
    void finish();

    std::int64_t done() const { return done_.load(); }
    std::int64_t total() const { return total_; }

    /// "3.1 s", "2 min 05 s", "1 h 02 min": the times of the reports.
    static std::string formatSeconds(double seconds);
    /// The clock of the default constructor (std::chrono::steady_clock, s).
    static Clock steadyClock();

private:
    void report(std::int64_t done, bool final);

    std::string label_;
    std::int64_t total_;
    std::ostream& out_;
    bool terminal_;
    Clock clock_;
    double start_;
    std::atomic<std::int64_t> done_{0};
    std::mutex mutex_;
    int lastDecile_ = 0;       ///< log mode: the last 10% step reported
    double lastDraw_ = -1e30;  ///< terminal mode: when the bar was last drawn
    bool finished_ = false;
    int uncaught_ = std::uncaught_exceptions();  ///< at construction: unwinding when more
};

}  // namespace spindrift
