#pragma once

#include <numbers>

namespace spindrift::cubicSpline {

/// The cubic spline kernel (Monaghan 1992; the M4 B-spline of Monaghan & Lattanzio 1985),
/// the one formula of it that the solver (sph::CubicSplineKernel) and the surface fields
/// (surface::CubicSplineShape, on SIMD lanes) both evaluate, as the survey writes it
/// (Ihmsen et al. 2014, eq. 5):
///
///     W(r) = 3 / (2 pi h^3) f(q),  q = r / h,
///     f(q) = 2/3 - q^2 + q^3 / 2   for q < 1,
///            (2 - q)^3 / 6         for 1 <= q < 2,   0 beyond.
///
/// In support units (H = 2h, q_H = r / H, as splashsurf writes it) the same function is
/// W = 8 / (pi H^3) w(q_H) with w(q_H) = 3/2 f(2 q_H), whose pieces (supportInner,
/// supportOuter) are f's with the factors folded in: the surface fields sum them on SIMD
/// lanes for every lattice vertex, where two multiplies per lane more cost 12% more
/// instructions in the colour field's sum (callgrind). core/CubicSpline_test checks that the two
/// forms agree. Unit integral. The pieces are templates over the number type T and its scalar S, so
/// that a SIMD type uses them as they are.

/// 3 / (2 pi): W(r) = normalisation / h^3 * f(r / h), as numerator and multiple of pi (the
/// solver forms the quotient in its own precision).
inline constexpr double normalisationNumerator = 3;
inline constexpr double normalisationPiMultiple = 2;
inline constexpr double normalisation =
    normalisationNumerator / (normalisationPiMultiple * std::numbers::pi);

/// The inner piece, for q < 1.
template <class T, class S = T>
T inner(T q) {
    return S(2) / 3 - q * q + S(0.5) * q * q * q;
}
/// The outer piece as a function of t = 2 - q, for 1 <= q < 2 (zero at t = 0).
template <class T, class S = T>
T outer(T t) {
    return t * t * t * (S(1) / 6);
}

/// scale * f(q) for a scalar q >= 0 (the scale applied inside each branch: a caller's
/// normalisation costs no select between computed pieces).
template <class T>
T f(T q, T scale = T(1)) {
    if (q < 1) {
        return scale * inner(q);
    }
    if (q < 2) {
        return scale * outer(T(2) - q);
    }
    return T(0);
}

/// scale * (df/dq) / q for a scalar q >= 0: -2 + 3/2 q inside, -(2 - q)^2 / (2q) outside,
/// zero beyond 2; finite at q = 0 (df/dq vanishes there linearly).
template <class T>
T gradOverQ(T q, T scale = T(1)) {
    if (q < 1) {
        return scale * (T(-2) + T(1.5) * q);
    }
    if (q < 2) {
        const T t = 2 - q;
        return scale * (-T(0.5) * t * t / q);
    }
    return T(0);
}

/// w's inner piece in support units, 1 + 6 q^2 (q - 1) = 3/2 inner(2q), for q <= 1/2.
template <class T, class S = T>
T supportInner(T q) {
    return S(1) + S(6) * (q * q) * (q - S(1));
}
/// w's outer piece in support units as a function of t = 1 - q, 2 t^3 = 3/2 outer(2t), for
/// 1/2 < q <= 1.
template <class T, class S = T>
T supportOuter(T t) {
    return S(2) * (t * t * t);
}
/// w(q) = 3/2 f(2q) for a scalar q >= 0 (zero at and beyond 1).
template <class T>
T supportW(T q) {
    const T t = q < 1 ? 1 - q : T(0);
    return q <= T(0.5) ? supportInner(q) : supportOuter(t);
}

}  // namespace spindrift::cubicSpline
