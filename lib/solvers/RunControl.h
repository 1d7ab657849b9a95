#pragma once

#include "core/Case.h"
#include "core/ControlSettings.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace spindrift::solvers {

/// The clock of one run: current time, step index, the step size and when to write and
/// stop. Times are doubles; a time within a relative 1e-9 of a write time is snapped onto
/// it, so that folder names and restarts do not depend on rounding.
class RunControl {
public:
    /// Reads `run`'s system/controlDict (Case::dict; with runTimeModifiable,
    /// reReadIfModified() reads it again through Case::refresh). `run` must outlive this.
    /// Throws Error on bad input.
    explicit RunControl(const Case& run);
    /// From settings (tests).
    explicit RunControl(ControlSettings settings);

    const ControlSettings& settings() const { return settings_; }

    /// The time folder to start from, given the case's time folders (sorted, as
    /// listTimeFolders returns them): the first, the latest, or the one named by startTime.
    /// Throws Error when there is none.
    std::string selectStartTime(const std::vector<std::string>& names,
                                const std::vector<double>& values) const;

    /// Sets the clock at the start: time `t` (s) and step index `index` (steps since the
    /// case's first time, for `writeControl timeStep`). Throws Error naming the key when
    /// endTime is before `t`, or not after it on a fresh start (index 0: a restart at
    /// endTime is a finished run), or when writeInterval would write over 100000 folders.
    void start(double t, long index);

    double value() const { return value_; }
    long index() const { return index_; }
    double startValue() const { return startValue_; }
    std::string timeName() const { return settings_.timeName(value_); }
    std::string timeName(double t) const { return settings_.timeName(t); }

    /// Whether another step should be taken.
    bool running() const;

    /// `proposed` (s) shortened so that the step ends on the next write time (with
    /// adjustableRunTime) and never beyond the end time.
    double adjustDeltaT(double proposed) const;

    /// Advances the clock by `deltaT` (s) and decides whether the new time is written.
    void advance(double deltaT);
    /// Whether the time reached by the last advance() is to be written.
    bool writeTime() const { return writeTime_; }
    /// Asks for the current time to be written and the run to stop after this step (a
    /// signal), as `stopAt writeNow`.
    void requestStop(bool write);
    bool stopRequested() const { return stopRequested_; }

    /// When runTimeModifiable and the file changed since it was read, reads it again and
    /// returns true. Bad new contents are an Error (the run keeps its old settings if the
    /// caller catches it).
    bool reReadIfModified();

    /// The folder name of the current time, for writing it. When timePrecision spells it
    /// as the previous time written (or the start time), the precision is raised until the
    /// two differ, as OpenFOAM does, and `widened` says from what to what (else it is left
    /// empty); the raised precision holds for the rest of the run, a controlDict re-read
    /// included.
    std::string writeName(std::string& widened);

    /// Remembers that `name` was written; returns the names to delete for purgeWrite.
    std::vector<std::string> recordWrite(const std::string& name);

    /// The next write time after the current time, s (runTime and adjustableRunTime).
    double nextWriteTime() const;

private:
    void applySettings(ControlSettings s);
    void checkSpan(double t, long index) const;
    [[noreturn]] void failKey(const std::string& key, const std::string& message) const;
    long writeSlot(double t) const;

    const Case* case_ = nullptr;
    ControlSettings settings_;
    double value_ = 0;
    double startValue_ = 0;
    long index_ = 0;
    long startIndex_ = 0;
    bool writeTime_ = false;
    bool stopRequested_ = false;
    bool stopWrites_ = true;
    bool stopNow_ = false;
    std::vector<std::string> written_;
    double lastWrittenValue_ = 0;  ///< the start time, then each time written
    int widenedPrecision_ = 0;     ///< timePrecision raised by writeName; 0: not raised
};

}  // namespace spindrift::solvers
