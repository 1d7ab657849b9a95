#pragma once

#include "core/Types.h"
#include "solvers/PairView.h"
#include "sph/VectorField.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace spindrift::solvers {

/// What the two pressure solvers with mirrored walls (DFSPH, IISPH) keep of one neighbour
/// sweep so that their iterations never evaluate a kernel again: m grad W_ij per fluid pair
/// (CSR order, 3 each), and per particle the sum S = A + B of the fluid part
/// A = sum_j m grad W_ij and the walls' part B = sum_b psi_b grad W_ib, kg/m^4.
///
/// Each iteration then needs two sums over a particle's pairs, both here: the pressure
/// term c_i (S_i + B_i) + sum_j c_j m grad W_ij of per-particle coefficients c (DFSPH's
/// kappa / rho, IISPH's dt^2 p / rho^2; the walls' share mirrored, hence S + B), and the
/// divergence v_i . S_i - sum_j v_j . m grad W_ij of a per-particle vector v.
class CachedPairGradients {
public:
    /// One particle's sums while its pairs are visited.
    struct Sums {
        Real ax = 0, ay = 0, az = 0;  ///< A = sum_j m grad W_ij
        Real sq = 0;                  ///< sum_j |m grad W_ij|^2
        Real bx = 0, by = 0, bz = 0;  ///< B = sum_b psi_b grad W_ib
    };

    /// Room for `pairs` fluid pairs and `n` particles.
    void resize(std::size_t pairs, std::size_t n) {
        pair_.resize(3 * pairs);
        sum_.resize(n);
        wall_.resize(n);
    }

    /// What a sweep that fills the cache writes through: raw pointers taken once per sweep,
    /// so the hot loop loads no vector's data pointer per pair. Sweeps in parallel over
    /// particles write disjoint slots and particles.
    class Writer {
    public:
        /// Caches the fluid pair in CSR slot `slot`, g = m grad W_ij, and adds it to s.
        void addFluid(Sums& s, std::int64_t slot, Real gx, Real gy, Real gz) const {
            Real* g = pair_ + 3 * slot;
            g[0] = gx;
            g[1] = gy;
            g[2] = gz;
            s.ax += gx;
            s.ay += gy;
            s.az += gz;
            s.sq += gx * gx + gy * gy + gz * gz;
        }
        /// Adds a wall pair's g = psi_b grad W_ib to s.
        static void addWall(Sums& s, Real gx, Real gy, Real gz) {
            s.bx += gx;
            s.by += gy;
            s.bz += gz;
        }
        /// Stores particle i's S and B. Returns the self term of the mirrored-wall solve,
        /// mirroredWallSelfTerm + sum_j |m grad W_ij|^2, at least `floor`: it tends to zero
        /// for a particle whose neighbours crowd onto it (grad W vanishes at r = 0), and both
        /// solvers divide by it.
        Real store(std::int64_t i, const Sums& s, Real floor) const {
            const Real sx = s.ax + s.bx, sy = s.ay + s.by, sz = s.az + s.bz;
            SX_[i] = sx;
            SY_[i] = sy;
            SZ_[i] = sz;
            BX_[i] = s.bx;
            BY_[i] = s.by;
            BZ_[i] = s.bz;
            return std::max(mirroredWallSelfTerm(sx, sy, sz, s.bx, s.by, s.bz) + s.sq, floor);
        }

    private:
        friend class CachedPairGradients;
        Writer(Real* pair, sph::VectorField& sum, sph::VectorField& wall)
            : pair_(pair)
            , SX_(sum.x())
            , SY_(sum.y())
            , SZ_(sum.z())
            , BX_(wall.x())
            , BY_(wall.y())
            , BZ_(wall.z()) {}
        Real* pair_;
        Real *SX_, *SY_, *SZ_, *BX_, *BY_, *BZ_;
    };
    /// The writer of a sweep (after resize()).
    Writer writer() { return Writer(pair_.data(), sum_, wall_); }

    /// c_i (S_i + B_i) + sum_j c_j m grad W_ij into (ox, oy, oz).
    void pressureTerm(
        const PairView& pv, std::int64_t i, const Real* c, Real& ox, Real& oy, Real& oz) const {
        const Real* G = pair_.data();
        Real sx = 0, sy = 0, sz = 0;
        pv.forFluidSlots(i, [&](std::int64_t s, Index j) {
            const Real cj = c[j];
            sx += cj * G[3 * s];
            sy += cj * G[3 * s + 1];
            sz += cj * G[3 * s + 2];
        });
        const Real ci = c[i];
        ox = ci * (sum_.x()[i] + wall_.x()[i]) + sx;
        oy = ci * (sum_.y()[i] + wall_.y()[i]) + sy;
        oz = ci * (sum_.z()[i] + wall_.z()[i]) + sz;
    }

    /// v_i . S_i - sum_j v_j . m grad W_ij for the vector v(j) -> {x, y, z} (formed on the
    /// fly by the caller where it is a sum of stored fields).
    template <class V>
    Real divergence(const PairView& pv, std::int64_t i, V&& v) const {
        const Real* G = pair_.data();
        Real sum = 0;
        pv.forFluidSlots(i, [&](std::int64_t s, Index j) {
            const auto vj = v(j);
            sum += vj[0] * G[3 * s] + vj[1] * G[3 * s + 1] + vj[2] * G[3 * s + 2];
        });
        const auto vi = v(static_cast<Index>(i));
        return vi[0] * sum_.x()[i] + vi[1] * sum_.y()[i] + vi[2] * sum_.z()[i] - sum;
    }

private:
    std::vector<Real> pair_;
    sph::VectorField sum_;
    sph::VectorField wall_;
};

}  // namespace spindrift::solvers
