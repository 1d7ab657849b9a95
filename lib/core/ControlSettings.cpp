#include "core/ControlSettings.h"

#include <cmath>

namespace spindrift {

namespace {

// The keys every application reads: how time folders are named and fields written, and
// the first time (where sphSample writes).
void readOutputKeys(const Dictionary& d, ControlSettings& s) {
    s.startTime = d.getCheckOrDefault<double>(
        "startTime", 0.0, [](double v) { return std::isfinite(v); }, "a time");
    s.writeFormat = d.getChoiceOrDefault<FieldFormat>(
        "writeFormat", FieldFormat::ascii,
        {{"ascii", FieldFormat::ascii}, {"binary", FieldFormat::binary}});
    s.writePrecision = d.getCheckOrDefault<int>(
        "writePrecision", 6, [](int v) { return v >= 1 && v <= 30; }, "1 to 30 digits");
    const TimeFormat format =
        d.getChoiceOrDefault<TimeFormat>("timeFormat", TimeFormat::general,
                                         {{"general", TimeFormat::general},
                                          {"fixed", TimeFormat::fixed},
                                          {"scientific", TimeFormat::scientific}});
    const int precision = d.getCheckOrDefault<int>(
        "timePrecision", 6, [](int v) { return v >= 1 && v <= TimeName::maxPrecision; },
        "1 to 30 digits");
    s.timeName = TimeName(format, precision);
}

}  // namespace

ControlSettings ControlSettings::read(const Dictionary& d) {
    using SF = StartFrom;
    using SA = StopAt;
    using WC = WriteControl;
    const auto positive = [](double v) { return v > 0 && std::isfinite(v); };
    const auto finite = [](double v) { return std::isfinite(v); };

    ControlSettings s;
    if (d.found("application")) {
        d.get<std::string>("application");
    }
    s.startFrom = d.getChoiceOrDefault<SF>("startFrom", SF::latestTime,
                                           {{"firstTime", SF::firstTime},
                                            {"startTime", SF::startTime},
                                            {"latestTime", SF::latestTime}});
    s.stopAt = d.getChoiceOrDefault<SA>("stopAt", SA::endTime,
                                        {{"endTime", SA::endTime},
                                         {"writeNow", SA::writeNow},
                                         {"noWriteNow", SA::noWriteNow},
                                         {"nextWrite", SA::nextWrite}});
    s.endTime = d.getCheck<double>("endTime", finite, "a time");
    s.deltaT = d.getCheck<double>("deltaT", positive, "a positive time");
    s.writeControl = d.getChoiceOrDefault<WC>("writeControl", WC::adjustableRunTime,
                                              {{"timeStep", WC::timeStep},
                                               {"runTime", WC::runTime},
                                               {"adjustableRunTime", WC::adjustableRunTime}});
    if (s.writeControl == WC::timeStep) {
        s.writeInterval = d.getCheck<double>(
            "writeInterval", [](double v) { return v >= 1 && v == std::floor(v); },
            "a whole number of steps");
    } else {
        s.writeInterval = d.getCheck<double>("writeInterval", positive, "a positive time");
    }
    s.purgeWrite = d.getCheckOrDefault<int>(
        "purgeWrite", 0, [](int v) { return v >= 0; }, "a count >= 0");
    readOutputKeys(d, s);
    s.runTimeModifiable = d.getOrDefault<bool>("runTimeModifiable", true);
    return s;
}

ControlSettings ControlSettings::readOutput(const Dictionary* d) {
    ControlSettings s;
    if (d) {
        readOutputKeys(*d, s);
    }
    return s;
}

FieldWriteOptions ControlSettings::fieldWriteOptions() const {
    FieldWriteOptions o;
    o.format = writeFormat;
    o.precision = writePrecision;
    return o;
}

}  // namespace spindrift
