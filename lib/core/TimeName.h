#pragma once

#include "core/Error.h"

#include <optional>
#include <string>
#include <string_view>

namespace spindrift {

/// controlDict `timeFormat`: how a time value is spelt as a folder name.
enum class TimeFormat {
    general,     ///< `%g` with timePrecision significant digits: 0.04, 1e-05, 12.5
    fixed,       ///< `%f` with timePrecision decimals: 0.040000
    scientific,  ///< `%e` with timePrecision decimals: 4.000000e-02
};

/// Spells time values as time folder names, as OpenFOAM's `Time::timeName` (ESI v1912,
/// Time.C): the value written through a stream whose floatfield is `timeFormat` and whose
/// precision is `timePrecision`; `general` (the default, precision 6) is C's `%g`.
///
/// ```cpp
/// TimeName names(TimeFormat::general, 6);
/// names(0.04);            // "0.04"
/// names(1.0 / 3.0);       // "0.333333"
/// TimeName::parse("0.04") // 0.04; parse("constant") is empty
/// ```
class TimeName {
public:
    /// general, precision 6 (OpenFOAM's defaults).
    TimeName() = default;
    /// Throws Error unless 1 <= precision <= maxPrecision.
    TimeName(TimeFormat format, int precision);

    /// The folder name of time `t` (s). -0 is spelt "0".
    std::string operator()(double t) const;

    TimeFormat format() const { return format_; }
    int precision() const { return precision_; }

    /// The time a folder name stands for, when the whole name reads as a finite number
    /// ("0", "0.04", "1e-05", "-1"); empty for "constant", "0.orig", ".0.1.tmp", "1e999".
    static std::optional<double> parse(std::string_view name);

    /// The largest precision accepted; 17 significant digits already round-trip a double.
    static constexpr int maxPrecision = 30;

private:
    TimeFormat format_ = TimeFormat::general;
    int precision_ = 6;
};

}  // namespace spindrift
