#pragma once

#include "core/Dictionary.h"
#include "core/FieldIO.h"
#include "core/TimeName.h"

namespace spindrift {

/// The time loop of `system/controlDict`, with OpenFOAM's keys and meanings (ESI v1912
/// `Time`): where to start, when to stop, when to write, how time folders are named, and
/// `runTimeModifiable` (the file is re-read when its modification time changes, the new
/// values taking effect at the next step).
///
/// Usage (`system/controlDict`):
///
/// | key               | meaning                                                | default    |
/// |-------------------|--------------------------------------------------------|------------|
/// | startFrom         | firstTime, startTime, latestTime                       | latestTime |
/// | startTime         | where `startFrom startTime` starts, s                  | 0          |
/// | stopAt            | endTime, writeNow, noWriteNow, nextWrite               | endTime    |
/// | endTime           | s, after the start time (sphSolve)                     | required   |
/// | deltaT            | first step, s (every step: `timeStep { type fixed; }`) | required   |
/// | writeControl      | timeStep, runTime, adjustableRunTime                   | adjustable |
/// | writeInterval     | steps (timeStep) or s; at most 100000 folders to endTime | required |
/// | purgeWrite        | keep the newest N times this run wrote; 0 all          | 0          |
/// | writeFormat       | ascii, binary                                          | ascii      |
/// | writePrecision    | significant digits of ascii fields                     | 6          |
/// | timeFormat        | general, fixed, scientific                             | general    |
/// | timePrecision     | digits of time folder names                            | 6          |
/// | runTimeModifiable | re-read this file when it changes                      | true       |
///
/// Write times of `runTime` and `adjustableRunTime` are the multiples of writeInterval
/// counted from time 0, not from the start time as in OpenFOAM, so that a run restarted
/// from any written time (a `writeNow` time too) writes the same times as one that was
/// never stopped. `adjustableRunTime` shortens steps so that each write time is hit
/// exactly (OpenFOAM's Time::adjustDeltaT: the remaining interval split into equal steps).
/// The end time is always written (except after `noWriteNow`). `adjustable` above is
/// adjustableRunTime.
///
/// This is the one reader of controlDict: every application names and writes time folders
/// through it (Case::control()), and sphSolve's run loop reads the rest. writeFormat
/// defaults to ascii, as in OpenFOAM; the tutorials ask for binary.
struct ControlSettings {
    enum class StartFrom { firstTime, startTime, latestTime };
    enum class StopAt { endTime, writeNow, noWriteNow, nextWrite };
    enum class WriteControl { timeStep, runTime, adjustableRunTime };

    StartFrom startFrom = StartFrom::latestTime;
    double startTime = 0;
    StopAt stopAt = StopAt::endTime;
    double endTime = 0;
    double deltaT = 0;
    WriteControl writeControl = WriteControl::adjustableRunTime;
    double writeInterval = 0;
    int purgeWrite = 0;
    FieldFormat writeFormat = FieldFormat::ascii;
    int writePrecision = 6;
    TimeName timeName;
    bool runTimeModifiable = true;

    /// Reads and validates every key (an Error names file:line, key, expected and found);
    /// endTime, deltaT and writeInterval are required. Unknown keys are left for the
    /// caller's reportUnused().
    static ControlSettings read(const Dictionary& controlDict);
    /// Only what names and writes time folders (writeFormat, writePrecision, timeFormat,
    /// timePrecision, and startTime, where sphSample writes), with the same checks and
    /// defaults; the run keys keep their defaults
    /// and are not required. `controlDict` may be null (a case without one).
    static ControlSettings readOutput(const Dictionary* controlDict);

    /// writeFormat and writePrecision as field files take them.
    FieldWriteOptions fieldWriteOptions() const;
};

}  // namespace spindrift
