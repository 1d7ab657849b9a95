#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace spindrift::solvers::test {

/// The bulk of a resting column in a square tank [0, W]^2 (fluid on a lattice of spacing d,
/// kernel support 2d) with the hydrostatic pressure each of its particles must carry, for
/// checking a solver's time-averaged pressures. The bulk is the particles whose mean position
/// (by id) lies in a square window of the middle lattice columns, one support and half a
/// spacing from the side walls, taken in slabs of two layers' worth by mean height from the
/// top (two, because the collocated pressure of the incompressible solvers carries an
/// odd-even mode from layer to layer that exerts no force: the null space of the SPH
/// pressure gradient). Each particle's reference is g times the mass of the window's
/// particles above it (itself half) over the window's area: unlike rho0 g times a depth,
/// this force balance holds however the particles settle (the walls' first layers may move
/// in, a column re-pack), since at rest no stress but pressure carries the weight. Slabs
/// within two supports of the floor or of the free surface are left out: the walls' and the
/// surface's density deficits reach into the first support. Calls f(slab, {(id, p_ref)})
/// for each slab (0 at the top) and returns how many it checked.
template <class F>
int forHydrostaticSlabs(const std::vector<double>& meanX,
                        const std::vector<double>& meanY,
                        const std::vector<double>& meanZ,
                        double W,
                        double d,
                        double rho0,
                        double g,
                        F&& f) {
    const double support = 2 * d;
    const double lo = support + d / 2, hi = W - support - d / 2;
    std::vector<std::size_t> window;
    for (std::size_t k = 0; k < meanY.size(); ++k) {
        if (meanX[k] > lo && meanX[k] < hi && meanZ[k] > lo && meanZ[k] < hi) {
            window.push_back(k);
        }
    }
    std::sort(window.begin(), window.end(),
              [&](std::size_t a, std::size_t b) { return meanY[a] > meanY[b]; });
    const auto columns = static_cast<std::size_t>(std::lround((hi - lo) / d));
    const std::size_t perLayer = columns * columns, perSlab = 2 * perLayer;
    if (perLayer == 0 || window.size() < perLayer) {
        return 0;
    }
    double top = 0;
    for (std::size_t r = 0; r < perLayer; ++r) {
        top += meanY[window[r]];
    }
    top = top / double(perLayer) + d / 2;
    const double cellMass = rho0 * d * d * d, area = (hi - lo) * (hi - lo);
    int count = 0;
    for (std::size_t first = 0; first + perSlab <= window.size(); first += perSlab) {
        std::vector<std::pair<std::size_t, double>> slab;
        double height = 0;
        for (std::size_t r = first; r < first + perSlab; ++r) {
            slab.push_back({window[r], g * cellMass * (double(r) + 0.5) / area});
            height += meanY[window[r]] / double(perSlab);
        }
        if (height < 2 * support || top - height < 2 * support) {
            continue;
        }
        f(first / perSlab, slab);
        ++count;
    }
    return count;
}

}  // namespace spindrift::solvers::test
