#pragma once

#include "core/Types.h"

#include <cmath>
#include <cstdint>

namespace spindrift::solvers {

/// One neighbour pair (i, j) of a sweep: j (a fluid index, or a wall index b for the wall
/// pairs), its slot in the CSR list (for per-pair arrays such as cached gradients), and
/// x_ij = x_i - x_j (m) with its squared length r2 (m^2).
struct NeighbourPair {
    std::int64_t slot;  ///< index into the list's indices(), the pair's place in CSR order
    Index j;
    Real dx, dy, dz;  ///< x_i - x_j, m
    Real r2;          ///< |x_ij|^2, m^2
    /// |x_ij|, m (call once and keep it where a pair needs several kernel terms).
    Real r() const { return std::sqrt(r2); }
};

/// What the pair sweeps of FluidSystem and of the pressure solvers read, as raw pointers
/// into the structure-of-arrays fields and the CSR neighbour lists (NeighbourSearch's
/// fluid-fluid and fluid-wall lists), with the loops over a particle's neighbours as
/// inline templates. Got from FluidSystem::pairs(); valid until the lists are rebuilt,
/// the fluid is reordered or resized, or the walls move. A plain value: copying it copies
/// pointers only.
///
/// Every helper visits a particle's neighbours in the order of its list, so a sweep that
/// sums in the callback gives the same bits as the open-coded loop over the same list.
///
/// ```
/// // D rho_i / Dt = sum_j m (v_i - v_j) . grad W_ij (the fluid part of the continuity
/// // equation; FluidSystem::predictDensities() adds the walls)
/// const PairView pv = system.pairs();
/// parallelFor(0, system.size(), [&](std::int64_t i) {
///     Real sum = 0;
///     pv.forFluidGradients(i, k, [&](const NeighbourPair& ij, Real g) {
///         const Index j = ij.j;
///         sum += g * ((pv.UX[i] - pv.UX[j]) * ij.dx + (pv.UY[i] - pv.UY[j]) * ij.dy +
///                     (pv.UZ[i] - pv.UZ[j]) * ij.dz);
///     });
///     rate[i] = pv.mass * sum;
/// });
/// ```
struct PairView {
    const Real *X = nullptr, *Y = nullptr, *Z = nullptr;     ///< fluid positions, m
    const Real *UX = nullptr, *UY = nullptr, *UZ = nullptr;  ///< fluid velocities, m/s
    const std::int64_t* fluidOffsets = nullptr;              ///< size() + 1 CSR offsets
    const Index* fluidIndices = nullptr;                     ///< fluid neighbours

    /// Whether there are wall particles; the wall arrays below are null when not.
    bool walls = false;
    /// Whether the walls add to density and pressure (FluidSystem::boundaryCoupled()).
    bool coupled = false;
    const std::int64_t* wallOffsets = nullptr;                  ///< size() + 1 CSR offsets
    const Index* wallIndices = nullptr;                         ///< wall neighbours b
    const Real *BX = nullptr, *BY = nullptr, *BZ = nullptr;     ///< wall positions, m
    const Real *BUX = nullptr, *BUY = nullptr, *BUZ = nullptr;  ///< wall velocities, m/s
    const Real* psi = nullptr;                                  ///< rho0 V_b, kg
    const Real* volume = nullptr;                               ///< V_b, m^3

    Real mass = 0;  ///< fluid particle mass, kg

    /// Calls f(slot, j) for each fluid neighbour j of i: for sweeps over per-pair arrays
    /// that need no geometry.
    template <class F>
    void forFluidSlots(std::int64_t i, F&& f) const {
        const std::int64_t end = fluidOffsets[i + 1];
        for (std::int64_t s = fluidOffsets[i]; s < end; ++s) {
            f(s, fluidIndices[s]);
        }
    }

    /// Calls f(const NeighbourPair&) for each fluid neighbour j of i, x_ij = x_i - x_j.
    template <class F>
    void forFluid(std::int64_t i, F&& f) const {
        forList(i, fluidOffsets, fluidIndices, X, Y, Z, f);
    }

    /// Calls f(const NeighbourPair&) for each wall neighbour b of i (NeighbourPair::j = b),
    /// x_ib = x_i - x_b. Only where `walls` is set.
    template <class F>
    void forWalls(std::int64_t i, F&& f) const {
        forList(i, wallOffsets, wallIndices, BX, BY, BZ, f);
    }

    /// forFluid() that hands f the kernel's gradFactor = (dW/dr)/r (1/m^5) at |x_ij| too,
    /// f(const NeighbourPair&, gradFactor), so that grad W_ij = gradFactor x_ij.
    template <class K, class F>
    void forFluidGradients(std::int64_t i, const K& k, F&& f) const {
        forFluid(i, [&](const NeighbourPair& p) { f(p, k.gradFactor(p.r())); });
    }

    /// forWalls() with the kernel's gradFactor as forFluidGradients() (psi_b not applied).
    template <class K, class F>
    void forWallGradients(std::int64_t i, const K& k, F&& f) const {
        forWalls(i, [&](const NeighbourPair& p) { f(p, k.gradFactor(p.r())); });
    }

    /// rho_i = m (W(0) + sum_j W_ij) + sum_b psi_b W_ib (kg/m^3; Akinci et al. 2012, eq. 4),
    /// the wall term only where `coupled`, summed in list order.
    template <class K>
    Real density(std::int64_t i, const K& k) const {
        Real sum = k.W0();
        forFluid(i, [&](const NeighbourPair& ij) { sum += k.W(ij.r()); });
        Real value = mass * sum;
        if (coupled) {
            forWalls(i, [&](const NeighbourPair& ib) { value += psi[ib.j] * k.W(ib.r()); });
        }
        return value;
    }

    /// scale sum_j c_ij grad W_ij over the fluid neighbours of i, into (sx, sy, sz), where
    /// c_ij = coefficient(pair, r_ij) (r_ij in m) is evaluated once per pair before the
    /// kernel gradient; summed in list order, then scaled.
    template <class K, class C>
    void fluidGradientSum(std::int64_t i,
                          const K& k,
                          Real scale,
                          C&& coefficient,
                          Real& sx,
                          Real& sy,
                          Real& sz) const {
        Real x = 0, y = 0, z = 0;
        forFluid(i, [&](const NeighbourPair& ij) {
            const Real r = ij.r();
            const Real f = coefficient(ij, r) * k.gradFactor(r);
            x += f * ij.dx;
            y += f * ij.dy;
            z += f * ij.dz;
        });
        sx = x * scale;
        sy = y * scale;
        sz = z * scale;
    }

    /// sum_b psi_b grad W_ib (kg/m^4) over the wall neighbours of i, into (sx, sy, sz):
    /// the walls' share of the density gradient, summed in list order.
    template <class K>
    void wallGradientSum(std::int64_t i, const K& k, Real& sx, Real& sy, Real& sz) const {
        Real x = 0, y = 0, z = 0;
        forWallGradients(i, k, [&](const NeighbourPair& ib, Real gradient) {
            const Real f = psi[ib.j] * gradient;
            x += f * ib.dx;
            y += f * ib.dy;
            z += f * ib.dz;
        });
        sx = x;
        sy = y;
        sz = z;
    }

    /// Adds 2 c_i sum_b psi_b grad W_ib to (sx, sy, sz): the walls' term of a symmetric pair
    /// sum (c_i + c_b) grad W_ib with the particle's own c mirrored onto the walls (c_b = c_i;
    /// Akinci et al. 2012 keep c_i once), so that a wall acts as fluid of the same value
    /// would. c: p_i / rho_i^2 for a pressure force, lambda_i for PBF's corrections. Nothing
    /// is added where the walls are not coupled or c_i is 0.
    template <class K>
    void addMirroredWallGradient(
        std::int64_t i, const K& k, Real c, Real& sx, Real& sy, Real& sz) const {
        if (!coupled || c == 0) {
            return;
        }
        Real bx, by, bz;
        wallGradientSum(i, k, bx, by, bz);
        sx += 2 * c * bx;
        sy += 2 * c * by;
        sz += 2 * c * bz;
    }

    /// The same view with the fluid positions taken from (PX, PY, PZ) instead (e.g.
    /// predicted positions over the current lists).
    PairView withPositions(const Real* PX, const Real* PY, const Real* PZ) const {
        PairView v = *this;
        v.X = PX;
        v.Y = PY;
        v.Z = PZ;
        return v;
    }

private:
    // x_i from the fluid positions, the neighbours' from (NX, NY, NZ): the fluid's or the
    // walls'.
    template <class F>
    void forList(std::int64_t i,
                 const std::int64_t* offsets,
                 const Index* indices,
                 const Real* NX,
                 const Real* NY,
                 const Real* NZ,
                 F& f) const {
        const Real xi = X[i], yi = Y[i], zi = Z[i];
        const std::int64_t end = offsets[i + 1];
        for (std::int64_t s = offsets[i]; s < end; ++s) {
            const Index j = indices[s];
            const Real dx = xi - NX[j], dy = yi - NY[j], dz = zi - NZ[j];
            f(NeighbourPair{s, j, dx, dy, dz, dx * dx + dy * dy + dz * dz});
        }
    }
};

/// The self term of a pressure solve whose walls get the fluid particle's pressure mirrored,
/// (A + 2B) . (A + B) with S = A + B the fluid-and-wall gradient sum and B the walls' share
/// (IISPH's a_ii, DFSPH's alpha), taken at least at the one-sided |S|^2: the exact term
/// vanishes for a particle whose fluid sum opposes and outweighs its wall sum, and the
/// solves divide by it. Units of |S|^2.
inline Real mirroredWallSelfTerm(Real sx, Real sy, Real sz, Real bx, Real by, Real bz) {
    const Real oneSided = sx * sx + sy * sy + sz * sz;
    const Real mirrored = oneSided + bx * sx + by * sy + bz * sz;
    return mirrored > oneSided ? mirrored : oneSided;
}

}  // namespace spindrift::solvers
