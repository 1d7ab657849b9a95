#pragma once

#include "core/Types.h"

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

/// A vector spelt "(x y z)", each component with the conversion `fmt`:
/// formatVector("%g", Vec3d(0, 1.5, -2)) is "(0 1.5 -2)".
inline std::string formatVector(const char* fmt, const Vec3d& v) {
    std::string s(1, '(');
    s += formatNumber(fmt, v.x());
    s += ' ';
    s += formatNumber(fmt, v.y());
    s += ' ';
    s += formatNumber(fmt, v.z());
    s += ')';
    return s;
}

}  // namespace spindrift
