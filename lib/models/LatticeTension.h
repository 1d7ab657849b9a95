#pragma once

#include <cmath>

namespace spindrift::models {

/// The surface tension per unit strength of a pair force of potential u (u(r) = int_r^H
/// phi, zero from the range H on) between the points of the simple cubic lattice of spacing
/// d: the work to part it along a plane, 2 sigma per area,
///
///     sigma / s = -(1 / (2 d^3)) sum_{lattice r, r_z > 0} u(|r|) r_z
///
/// whose continuum limit is Kirkwood and Buff's (pi n^2 / 8) int r^4 u' dr. sphSample fills
/// regions with that lattice, so a pair-force model calibrated by it holds sigma where the
/// particles start.
template <class Potential>
double latticeTensionPerStrength(const Potential& u, double range, double spacing) {
    const int n = static_cast<int>(std::ceil(range / spacing));
    double sum = 0;
    for (int a = -n; a <= n; ++a) {
        for (int b = -n; b <= n; ++b) {
            for (int c = 1; c <= n; ++c) {
                const double r = spacing * std::sqrt(double(a * a + b * b + c * c));
                if (r < range) {
                    sum += u(r) * spacing * c;
                }
            }
        }
    }
    return -sum / (2 * spacing * spacing * spacing);
}

}  // namespace spindrift::models
