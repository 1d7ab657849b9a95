#include "core/TimeName.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace spindrift {

TimeName::TimeName(TimeFormat format, int precision) : format_(format), precision_(precision) {
    if (precision < 1 || precision > maxPrecision) {
        throw Error("timePrecision: expected an integer from 1 to " + std::to_string(maxPrecision) +
                    ", found " + std::to_string(precision));
    }
}

std::string TimeName::operator()(double t) const {
    if (t == 0.0) {
        t = 0.0;  // folds -0 into 0: a folder "-0" would sort and select like 0 yet look odd
    }
    const char* pattern = "%.*g";
    if (format_ == TimeFormat::fixed) {
        pattern = "%.*f";
    } else if (format_ == TimeFormat::scientific) {
        pattern = "%.*e";
    }
    char buffer[512];
    const int n = std::snprintf(buffer, sizeof buffer, pattern, precision_, t);
    return std::string(buffer, n > 0 ? static_cast<std::size_t>(n) : 0);
}

std::optional<double> TimeName::parse(std::string_view name) {
    if (name.empty()) {
        return std::nullopt;
    }
    const char* first = name.data();
    const char* last = name.data() + name.size();
    if (*first == '+') {
        ++first;  // from_chars rejects a leading '+', which strtod (and OpenFOAM) accept
    }
    double value = 0.0;
    const auto [end, ec] = std::from_chars(first, last, value);
    if (ec != std::errc{} || end != last || !std::isfinite(value)) {
        return std::nullopt;
    }
    return value;
}

}  // namespace spindrift
