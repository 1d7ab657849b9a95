#include "core/Progress.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <unistd.h>

namespace spindrift {

Progress::Clock Progress::steadyClock() {
    return [] {
        const auto now = std::chrono::steady_clock::now().time_since_epoch();
        return std::chrono::duration<double>(now).count();
    };
}

Progress::Progress(std::string label, std::int64_t total)
    : Progress(std::move(label), total, std::cerr, isatty(STDERR_FILENO) != 0) {}

Progress::Progress(
    std::string label, std::int64_t total, std::ostream& out, bool terminal, Clock clock)
    : label_(std::move(label))
    , total_(std::max<std::int64_t>(total, 0))
    , out_(out)
    , terminal_(terminal)
    , clock_(std::move(clock))
    , start_(clock_()) {}

Progress::~Progress() {
    if (std::uncaught_exceptions() > uncaught_) {
        std::lock_guard lock(mutex_);
        if (!finished_ && terminal_ && lastDraw_ > -1e30) {
            out_ << '\n';
            out_.flush();
        }
        finished_ = true;
        return;
    }
    finish();
}

std::string Progress::formatSeconds(double seconds) {
    char buffer[64];
    if (!(seconds >= 0) || !std::isfinite(seconds)) {
        return "?";
    }
    if (seconds < 60) {
        std::snprintf(buffer, sizeof buffer, "%.1f s", seconds);
    } else if (seconds < 3600) {
        const long s = std::lround(seconds);
        std::snprintf(buffer, sizeof buffer, "%ld min %02ld s", s / 60, s % 60);
    } else {
        const long m = std::lround(seconds / 60);
        std::snprintf(buffer, sizeof buffer, "%ld h %02ld min", m / 60, m % 60);
    }
    return buffer;
}

void Progress::advance(std::int64_t n) {
    const std::int64_t done = done_.fetch_add(n) + n;
    if (terminal_) {
        // Workers must not queue up behind the one drawing: whoever finds the lock taken
        // skips this report.
        std::unique_lock lock(mutex_, std::try_to_lock);
        if (lock.owns_lock() && !finished_ && clock_() - lastDraw_ >= 0.1) {
            report(done, false);
        }
        return;
    }
    std::lock_guard lock(mutex_);
    if (!finished_) {
        report(done, false);
    }
}

void Progress::finish() {
    std::lock_guard lock(mutex_);
    if (finished_) {
        return;
    }
    report(std::max(done_.load(), total_), true);
    finished_ = true;
}

void Progress::report(std::int64_t done, bool final) {
    done = std::min(done, total_);
    const double fraction = total_ > 0 ? static_cast<double>(done) / total_ : 1.0;
    const double now = clock_();
    const double elapsed = now - start_;
    const double eta = done > 0 ? elapsed * (1.0 - fraction) / fraction : -1.0;
    // Integer percent: 100.0 * (30 / 100.0) is 29.999999999999996, which would floor to 29.
    const int percent = total_ > 0 ? static_cast<int>(done * 100 / total_) : 100;
    std::ostringstream s;
    if (terminal_) {
        constexpr int width = 20;
        const int filled = static_cast<int>(std::floor(width * fraction));
        s << '\r' << label_ << " [" << std::string(filled, '#') << std::string(width - filled, ' ')
          << "] ";
        char pct[8];
        std::snprintf(pct, sizeof pct, "%3d%%", percent);
        s << pct << "  " << done << "/" << total_ << "  " << formatSeconds(elapsed);
        if (!final) {
            s << "  ETA " << formatSeconds(eta);
        }
        s << "   ";  // covers the tail of a longer previous draw
        if (final) {
            s << '\n';
        }
        lastDraw_ = now;
    } else {
        const int decile = percent / 10;
        if (!final && decile <= lastDecile_) {
            return;
        }
        if (final && lastDecile_ >= 10) {
            return;
        }
        lastDecile_ = final ? 10 : decile;
        s << label_ << ": " << (final ? 100 : decile * 10) << "% (" << done << "/" << total_
          << "), " << formatSeconds(elapsed) << " elapsed";
        if (!final && decile < 10) {
            s << ", ETA " << formatSeconds(eta);
        }
        s << '\n';
    }
    out_ << s.str();
    out_.flush();
}

}  // namespace spindrift
