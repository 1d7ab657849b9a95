#pragma once

#include <cstdio>
#include <string>

namespace spindrift {

/// One number spelt with a printf conversion, for messages: formatNumber("%.3g", 0.0004)
/// is "0.0004". `fmt` must hold exactly one floating-point conversion.
inline std::string formatNumber(const char* fmt, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}

}  // namespace spindrift
