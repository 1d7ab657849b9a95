#pragma once

#include "core/Types.h"

#include <numbers>

namespace spindrift::sph {

/// The numbers that make a kernel shape: its keyword, where q ends, and the normalisations
/// of its value and of its gradient (see RadialKernel).
struct KernelShapeConstants {
    const char* typeName;
    double qSupport;
    /// sigma = sigmaNumerator / (sigmaPiMultiple pi), formed in Real at run time as the
    /// kernels always did, so that the normalisations round as before.
    double sigmaNumerator;
    double sigmaPiMultiple;
    double gradScale;
};

/// What every Spindrift kernel shares, around the shape that makes it that kernel: the
/// object owns its support H (= 2h for all of them), measures distances as q = r / L with
/// L = H / qSupport (H for most shapes, h for the cubic spline, as the papers write them),
/// and scales the shape's dimensionless polynomials by normalisations computed once:
///
///     W(r) = Shape::w(q, sigma / L^3),
///     (dW/dr) / r = Shape::gradOverQ(q, gradScale * sigma / L^5),
///
/// both zero for q >= qSupport. A Shape provides `constants` (KernelShapeConstants),
/// `w(q, scale)` = scale w(q) and `gradOverQ(q, scale)` = scale (dw/dq) / q / gradScale, each
/// zero at and beyond qSupport; the shape tests the support and applies the scale inside its
/// branches (callgrind: 1.6% fewer instructions in DFSPH's densest sweep than outside). Everything
/// is inline, so a loop compiled for one kernel costs what a hand-written one does. Units: r in m,
/// W in 1/m^3, gradW in 1/m^4.
template <class Shape>
class RadialKernel {
public:
    static constexpr const char* typeName = Shape::constants.typeName;
    /// Support radius over smoothing length.
    static constexpr Real supportPerH = 2;

    /// `support`: H in m, > 0.
    explicit RadialKernel(Real support)
        : support_(support)
        , invL_(Real(1) / (support / Real(Shape::constants.qSupport)))
        , sigma_(Real(Shape::constants.sigmaNumerator) /
                 (Real(Shape::constants.sigmaPiMultiple) * std::numbers::pi_v<Real>)*invL_ * invL_ *
                 invL_)
        , gradSigma_(Real(Shape::constants.gradScale) * sigma_ * invL_ * invL_) {}

    Real support() const { return support_; }
    Real h() const { return support_ / supportPerH; }

    /// W(r) for a distance r >= 0 (m).
    Real W(Real r) const {
        const Real q = r * invL_;
        return Shape::w(q, sigma_);
    }
    Real W(const Vec3& r) const { return W(r.norm()); }
    /// W(0), the self contribution.
    Real W0() const { return Shape::w(Real(0), sigma_); }

    /// (dW/dr) / r in 1/m^5, so that gradW(r_vec) = gradFactor(|r_vec|) * r_vec.
    Real gradFactor(Real r) const {
        const Real q = r * invL_;
        return Shape::gradOverQ(q, gradSigma_);
    }
    /// grad_i W(x_i - x_j) for r_vec = x_i - x_j (m): odd in r_vec.
    Vec3 gradW(const Vec3& r) const { return gradFactor(r.norm()) * r; }

private:
    Real support_;
    Real invL_;       // 1 / L = qSupport / H
    Real sigma_;      // sigma / L^3
    Real gradSigma_;  // gradScale sigma / L^5
};

}  // namespace spindrift::sph
