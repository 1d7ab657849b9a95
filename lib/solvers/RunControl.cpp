#include "solvers/RunControl.h"

#include "core/FormatNumber.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <system_error>

namespace spindrift::solvers {

namespace {

// Times are O(1) s and steps O(1e-4) s; 1e-9 relative is far below any step and far above
// the rounding of a sum of a few million doubles.
double tolerance(double t) {
    return 1e-9 * std::max(1.0, std::abs(t));
}

}  // namespace

namespace {
const std::string controlDictFile = "system/controlDict";
}  // namespace

RunControl::RunControl(const Case& run) : case_(&run) {
    const Dictionary& d = run.dict(controlDictFile);
    ControlSettings s = ControlSettings::read(d);
    d.reportUnused();
    applySettings(s);
}

RunControl::RunControl(ControlSettings settings) {
    applySettings(settings);
}

void RunControl::applySettings(ControlSettings s) {
    if (widenedPrecision_ > s.timeName.precision()) {
        s.timeName = TimeName(s.timeName.format(), widenedPrecision_);
    }
    settings_ = s;
    using SA = ControlSettings::StopAt;
    if (s.stopAt == SA::writeNow || s.stopAt == SA::noWriteNow) {
        stopRequested_ = true;
        stopWrites_ = s.stopAt == SA::writeNow;
    }
}

std::string RunControl::selectStartTime(const std::vector<std::string>& names,
                                        const std::vector<double>& values) const {
    using SF = ControlSettings::StartFrom;
    if (names.empty()) {
        throw Error("no time folders to start from (run sphSample first)");
    }
    switch (settings_.startFrom) {
        case SF::firstTime:
            return names.front();
        case SF::latestTime:
            return names.back();
        case SF::startTime:
            for (std::size_t i = 0; i < names.size(); ++i) {
                if (std::abs(values[i] - settings_.startTime) <=
                    1e-6 * std::max(std::abs(values[i]), std::abs(settings_.startTime))) {
                    return names[i];
                }
            }
            {
                std::string list;
                for (const std::string& n : names) {
                    list += (list.empty() ? "" : " ") + n;
                }
                throw Error("controlDict: startTime: no time folder for " +
                            settings_.timeName(settings_.startTime) + "; the case has " + list);
            }
    }
    return names.back();
}

void RunControl::start(double t, long index) {
    checkSpan(t, index);
    value_ = t;
    lastWrittenValue_ = t;
    startValue_ = t;
    index_ = index;
    startIndex_ = index;
    writeTime_ = false;
}

void RunControl::failKey(const std::string& key, const std::string& message) const {
    if (case_) {
        throw Error::at(case_->dict(controlDictFile).location(key), key, message);
    }
    throw Error(controlDictFile + ": " + key + ": " + message);
}

void RunControl::checkSpan(double t, long index) const {
    const double end = settings_.endTime;
    const bool restart = index > 0;
    const bool ends = settings_.stopAt == ControlSettings::StopAt::endTime;
    if (ends && (end < t - tolerance(t) || (!restart && end <= t + tolerance(t)))) {
        failKey("endTime", "expected a time after the start time " + timeName(t) + ", found " +
                               formatNumber("%.9g", end) +
                               (restart ? " (the run restarts from time " + timeName(t) + ")"
                                        : " (nothing would be computed)"));
    }
    // Every time folder holds every field: past this many, ls, sphListTimes and ParaView's
    // series are unusable and the disk fills with copies of one flow.
    constexpr double maxFolders = 100000;
    if (settings_.writeControl != ControlSettings::WriteControl::timeStep && end > t) {
        const double folders = (end - t) / settings_.writeInterval;
        if (folders > maxFolders) {
            failKey("writeInterval",
                    "expected at most " + formatNumber("%.0f", maxFolders) + " time folders from " +
                        timeName(t) + " to endTime " + formatNumber("%.9g", end) + ", found " +
                        formatNumber("%.3g", settings_.writeInterval) + ", which writes " +
                        formatNumber("%.3g", folders) + " (raise writeInterval)");
        }
    }
}

bool RunControl::running() const {
    if (stopNow_) {
        return false;
    }
    return value_ < settings_.endTime - tolerance(settings_.endTime);
}

long RunControl::writeSlot(double t) const {
    return static_cast<long>(std::floor((t + tolerance(t)) / settings_.writeInterval));
}

double RunControl::nextWriteTime() const {
    if (settings_.writeControl == ControlSettings::WriteControl::timeStep) {
        return std::numeric_limits<double>::infinity();
    }
    return static_cast<double>(writeSlot(value_) + 1) * settings_.writeInterval;
}

double RunControl::adjustDeltaT(double proposed) const {
    // The remaining interval split into equal steps no longer than `proposed`, so that the
    // target is hit without a sliver of a last step (OpenFOAM's Time::adjustDeltaT).
    const auto split = [](double remaining, double dt) {
        const double steps = remaining / dt - 1e-9;
        if (steps > 1e9) {
            return dt;
        }
        const double n = std::floor(steps) + 1;
        return std::min(dt, remaining / n);
    };
    double dt = proposed;
    if (settings_.writeControl == ControlSettings::WriteControl::adjustableRunTime) {
        const double toWrite = nextWriteTime() - value_;
        if (toWrite > tolerance(value_)) {
            dt = split(toWrite, dt);
        }
    }
    const double toEnd = settings_.endTime - value_;
    if (toEnd > tolerance(value_) && dt > toEnd - tolerance(value_)) {
        dt = toEnd;
    }
    return dt;
}

void RunControl::advance(double deltaT) {
    using WC = ControlSettings::WriteControl;
    using SA = ControlSettings::StopAt;
    const double previous = value_;
    value_ += deltaT;
    ++index_;
    writeTime_ = false;
    if (settings_.writeControl == WC::timeStep) {
        writeTime_ = index_ % static_cast<long>(settings_.writeInterval) == 0;
    } else {
        const double target =
            static_cast<double>(writeSlot(previous) + 1) * settings_.writeInterval;
        if (std::abs(value_ - target) <= tolerance(target)) {
            value_ = target;
        }
        writeTime_ = writeSlot(value_) > writeSlot(previous);
    }
    if (std::abs(value_ - settings_.endTime) <= tolerance(settings_.endTime)) {
        value_ = settings_.endTime;
    }
    if (value_ >= settings_.endTime - tolerance(settings_.endTime)) {
        writeTime_ = true;
    }
    if (settings_.stopAt == SA::nextWrite && writeTime_) {
        stopNow_ = true;
    }
    if (stopRequested_) {
        stopNow_ = true;
        writeTime_ = stopWrites_;
    }
}

void RunControl::requestStop(bool write) {
    stopRequested_ = true;
    stopWrites_ = write;
}

bool RunControl::reReadIfModified() {
    if (!case_ || !settings_.runTimeModifiable || !case_->refresh(controlDictFile)) {
        return false;
    }
    const Dictionary& d = case_->dict(controlDictFile);
    ControlSettings s = ControlSettings::read(d);
    d.reportUnused();
    applySettings(s);
    return true;
}

std::string RunControl::writeName(std::string& widened) {
    widened.clear();
    const int from = settings_.timeName.precision();
    std::string name = timeName(value_);
    if (value_ == lastWrittenValue_) {
        return name;  // writing the start time again (stopAt writeNow at once)
    }
    // A name must tell this time from the one before and read back as it: rounded by less
    // than a tenth of the gap between them, so that no folder bears a later time's name.
    const double gap = std::abs(value_ - lastWrittenValue_);
    const auto misleads = [&](const std::string& n) {
        const std::optional<double> read = TimeName::parse(n);
        return n == timeName(lastWrittenValue_) || !read || std::abs(*read - value_) > 0.1 * gap;
    };
    while (misleads(name) && settings_.timeName.precision() < 17) {
        // 17 significant digits tell any two doubles apart.
        settings_.timeName =
            TimeName(settings_.timeName.format(), settings_.timeName.precision() + 1);
        name = timeName(value_);
    }
    if (settings_.timeName.precision() != from) {
        widenedPrecision_ = settings_.timeName.precision();
        widened = "timePrecision raised from " + std::to_string(from) + " to " +
                  std::to_string(widenedPrecision_) + " to name time " + name + " apart from " +
                  timeName(lastWrittenValue_) + " (it was '" +
                  TimeName(settings_.timeName.format(), from)(value_) + "', and " +
                  timeName(lastWrittenValue_) + " was '" +
                  TimeName(settings_.timeName.format(), from)(lastWrittenValue_) +
                  "'); raise timePrecision in system/controlDict to choose";
    }
    if (misleads(name)) {
        throw Error("time " + formatNumber("%.17g", value_) +
                    " s spells as the time written before it, '" + name +
                    "', or rounds to another time, at any timePrecision; the times are too close "
                    "to write apart");
    }
    lastWrittenValue_ = value_;
    return name;
}

std::vector<std::string> RunControl::recordWrite(const std::string& name) {
    written_.push_back(name);
    std::vector<std::string> purge;
    const auto keep = static_cast<std::size_t>(settings_.purgeWrite);
    while (keep > 0 && written_.size() > keep) {
        purge.push_back(written_.front());
        written_.erase(written_.begin());
    }
    return purge;
}

}  // namespace spindrift::solvers
