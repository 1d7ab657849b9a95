#include "sph/Kernel.h"

#include "core/Dictionary.h"
#include "core/Error.h"
#include "sph/GradientCorrection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace spindrift::sph {
namespace {

// The smoothing lengths every identity is checked at: float must neither under- nor
// overflow in the normalisation (1/h^3, 1/h^5) from millimetres to kilometres.
const double smoothingLengths[] = {1e-3, 1e-1, 1, 1e3};

template <class K>
class KernelTest : public ::testing::Test {};

using Kernels = ::testing::Types<CubicSplineKernel,
                                 WendlandC2Kernel,
                                 WendlandC4Kernel,
                                 Poly6Kernel,
                                 SpikyKernel,
                                 Poly6SpikyKernel>;
// Each typed test named by the kernel's keyword (KernelTest/cubicSpline.IntegratesToOne).
struct KernelName {
    template <class K>
    static std::string GetName(int) {
        return K::typeName;
    }
};
TYPED_TEST_SUITE(KernelTest, Kernels, KernelName);

// Offsets (in lattice spacings) of a cubic lattice block big enough for the support.
std::vector<Vec3d> latticeOffsets(int half) {
    std::vector<Vec3d> out;
    for (int i = -half; i <= half; ++i) {
        for (int j = -half; j <= half; ++j) {
            for (int k = -half; k <= half; ++k) {
                out.emplace_back(i, j, k);
            }
        }
    }
    return out;
}

TYPED_TEST(KernelTest, VanishesAtAndBeyondSupport) {
    for (double h : smoothingLengths) {
        const TypeParam k(static_cast<Real>(2 * h));
        const Real H = k.support();
        EXPECT_FLOAT_EQ(k.h(), static_cast<Real>(h));
        for (Real r :
             {H, std::nextafter(H, Real(2) * H), Real(1.001) * H, Real(2) * H, Real(1e3) * H}) {
            EXPECT_EQ(k.W(r), Real(0)) << "h = " << h << ", r/H = " << r / H;
            EXPECT_EQ(k.gradFactor(r), Real(0)) << "h = " << h;
            const Vec3 rv(r, 0, 0);
            EXPECT_EQ(k.gradW(rv), Vec3::Zero()) << "h = " << h;
        }
        // just inside the support the value is positive and small: continuity at H
        const Real inside = k.W(Real(0.999) * H);
        EXPECT_GT(inside, Real(0));
        EXPECT_LT(inside, Real(1e-4) * k.W0()) << "h = " << h;
    }
}

TYPED_TEST(KernelTest, NonNegativeAndW0IsTheCentre) {
    for (double h : smoothingLengths) {
        const TypeParam k(static_cast<Real>(2 * h));
        EXPECT_EQ(k.W(Real(0)), k.W0());
        for (int s = 0; s <= 3000; ++s) {
            const Real r = k.support() * Real(s) / 2000;
            EXPECT_GE(k.W(r), Real(0)) << "h = " << h << ", r = " << r;
        }
    }
}

// Integral of W over R^3 by composite Simpson on 4 pi r^2 W(r) over [0, H]; 4000
// intervals put the cubic spline's knot at h = H/2 on an interval boundary, so each
// panel integrates a polynomial (of degree <= 9) with an error far below float rounding.
TYPED_TEST(KernelTest, IntegratesToOne) {
    for (double h : smoothingLengths) {
        const TypeParam k(static_cast<Real>(2 * h));
        const double H = k.support();
        const int n = 4000;
        double sum = 0;
        for (int s = 0; s <= n; ++s) {
            const double r = H * s / n;
            const double f =
                4 * std::numbers::pi * r * r * static_cast<double>(k.W(static_cast<Real>(r)));
            sum += f * (s == 0 || s == n ? 1 : (s % 2 == 1 ? 4 : 2));
        }
        const double integral = sum * (H / n) / 3;
        // Each float W(r) has a relative rounding of a few 1e-7 (and r itself is rounded to
        // float): 1e-5 is well above that and well below any wrong constant.
        EXPECT_NEAR(integral, 1.0, 1e-5) << "h = " << h;
    }
}

TYPED_TEST(KernelTest, GradientIsOddAndRadial) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (double h : smoothingLengths) {
        const TypeParam k(static_cast<Real>(2 * h));
        EXPECT_EQ(k.gradW(Vec3::Zero()), Vec3::Zero()) << "h = " << h;
        for (int s = 0; s < 200; ++s) {
            const Vec3 r = (Vec3d(u(rng), u(rng), u(rng)) * k.support()).template cast<Real>();
            const Vec3 g = k.gradW(r);
            // exactly odd: gradFactor depends on |r| only, and |-r| == |r| in float
            EXPECT_EQ(k.gradW(Vec3(-r)), Vec3(-g)) << "h = " << h;
            // points towards the centre (W decreases outwards) inside the support
            EXPECT_LE(g.dot(r), Real(0)) << "h = " << h;
        }
    }
}

// gradW is the derivative of W: central differences in double on the float W, step
// H/1000. Truncation error ~ (H/1000)^2 W''' and rounding ~ 1e-7 W / (H/1000): both below
// 1e-3 of the largest |dW/dr| (~ W0 / H). poly6Spiky's gradient is spiky's, not the
// derivative of its value, by design; it is checked against spiky's gradient instead.
TYPED_TEST(KernelTest, GradientIsTheDerivativeOfW) {
    for (double h : smoothingLengths) {
        const TypeParam k(static_cast<Real>(2 * h));
        const double H = k.support();
        if constexpr (std::is_same_v<TypeParam, Poly6SpikyKernel>) {
            const SpikyKernel spiky(static_cast<Real>(H));
            for (int s = 1; s < 100; ++s) {
                const Vec3 r(static_cast<Real>(H * s / 100), 0, 0);
                EXPECT_EQ(k.gradW(r), spiky.gradW(r));
            }
            continue;
        }
        double scale = 0;
        for (int s = 1; s < 1000; ++s) {
            scale =
                std::max(scale, std::abs(double(k.gradFactor(Real(H * s / 1000))) * H * s / 1000));
        }
        const double step = H / 1000;
        for (int s = 5; s < 995; s += 10) {
            const double r = H * s / 1000;
            const double fd =
                (double(k.W(Real(r + step))) - double(k.W(Real(r - step)))) / (2 * step);
            const Vec3 dir = Vec3(2, -1, 3).normalized();
            const Vec3 g = k.gradW(Vec3(dir * static_cast<Real>(r)));
            EXPECT_NEAR(double(g.dot(dir)), fd, 1e-3 * scale) << "h = " << h << ", r/H = " << r / H;
        }
    }
}

// sum_j V W(x_i - x_j) on a cubic lattice of spacing d = H/4, V = d^3. By Poisson summation
// the error is the kernel's Fourier transform summed over the reciprocal lattice vectors
// 2 pi k / d, k != 0; it decays at least as (d/H)^4 (spiky's cusp at the centre is the
// roughest case): with 6 nearest reciprocal vectors, about 6 / 4^4 = 2.3e-2 at worst.
TYPED_TEST(KernelTest, LatticeSumOfValuesIsOne) {
    const auto offsets = latticeOffsets(5);
    for (double h : smoothingLengths) {
        const TypeParam k(static_cast<Real>(2 * h));
        const double d = k.support() / 4.0;
        double sum = 0;
        for (const Vec3d& o : offsets) {
            sum += double(k.W(Vec3((o * d).template cast<Real>()))) * d * d * d;
        }
        EXPECT_NEAR(sum, 1.0, 2.3e-2) << "h = " << h;
    }
}

// sum_j V gradW(x_i - x_j) on an interior lattice: pairs +-r cancel, exactly up to the
// float rounding of the sum (~100 terms, relative 1e-7 each), so 1e-5 of sum |V gradW|.
TYPED_TEST(KernelTest, LatticeSumOfGradientsVanishes) {
    const auto offsets = latticeOffsets(3);
    for (double h : smoothingLengths) {
        const TypeParam k(static_cast<Real>(2 * h));
        const double d = k.support() / 2.0;  // SPlisHSPlasH's spacing: H = 2 d
        Vec3d sum = Vec3d::Zero();
        double magnitude = 0;
        for (const Vec3d& o : offsets) {
            const Vec3d g =
                k.gradW(Vec3((o * d).template cast<Real>())).template cast<double>() * d * d * d;
            sum += g;
            magnitude += g.norm();
        }
        ASSERT_GT(magnitude, 0.0);
        EXPECT_LT(sum.norm(), 1e-5 * magnitude) << "h = " << h;
    }
}

// The gradient of a linear field f = a.x + b from SPH sums over a lattice of spacing
// d = H/3, perfect and jittered by +-0.2 d. With the Bonet-Lok correction it is exact up to
// the float rounding of positions and sums (relative 1e-4 is ~100x that). Without it, on
// the perfect lattice, it is a times the lattice sum of -V gradW (x) r, which tends to I:
// that sum, evaluated in double for these kernels at H/d = 3, is within 1.1% of I (the
// same Poisson-summation error as for the values), so 2% bounds it.
TYPED_TEST(KernelTest, LinearFieldGradientWithCorrection) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> jitter(-0.2, 0.2);
    for (double h : smoothingLengths) {
        const TypeParam k(static_cast<Real>(2 * h));
        const double d = k.support() / 3.0;
        const Vec3d a(0.3, -1.2, 2.0);
        const double b = 5;
        for (bool jittered : {false, true}) {
            std::vector<Vec3> x;
            for (const Vec3d& o : latticeOffsets(4)) {
                Vec3d p = o * d;
                if (jittered && o.norm() > 0) {
                    p += Vec3d(jitter(rng), jitter(rng), jitter(rng)) * d;
                }
                x.push_back(p.template cast<Real>());
            }
            const std::size_t centre = x.size() / 2;  // offset (0, 0, 0)
            const Real V = static_cast<Real>(d * d * d);
            auto f = [&](const Vec3& p) { return a.dot(p.template cast<double>()) + b; };
            auto neighbours = [&](auto&& visit) {
                for (std::size_t j = 0; j < x.size(); ++j) {
                    if (j != centre && (x[centre] - x[j]).norm() < k.support()) {
                        visit(static_cast<Index>(j), Vec3(x[centre] - x[j]));
                    }
                }
            };
            Vec3d raw = Vec3d::Zero();
            neighbours([&](Index j, const Vec3& xij) {
                raw += (f(x[j]) - f(x[centre])) * V * k.gradW(xij).template cast<double>();
            });
            const Mat3 L = gradientCorrection(k, neighbours, [&](Index) { return V; });
            const Vec3d corrected = L.template cast<double>() * raw;
            EXPECT_LT((corrected - a).norm(), 1e-4 * a.norm())
                << "h = " << h << " jittered " << jittered;
            if (!jittered) {
                EXPECT_LT((raw - a).norm(), 2e-2 * a.norm()) << "h = " << h;
            }
        }
    }
}

TEST(KernelSelection, ReadsTypeAndSupportFromSphSchemes) {
    const Kernel k = makeKernel(Dictionary::parse("kernel { type wendlandC4; } support 0.04;"));
    EXPECT_EQ(kernelName(k), "wendlandC4");
    EXPECT_FLOAT_EQ(support(k), 0.04f);
    const Kernel byH = makeKernel(Dictionary::parse("kernel { type poly6Spiky; } h 0.02;"));
    EXPECT_EQ(kernelName(byH), "poly6Spiky");
    EXPECT_FLOAT_EQ(support(byH), 0.04f);  // support = 2h for every kernel
    const Kernel fallback = makeKernel(Dictionary::parse("kernel { }"), 0.01f);
    EXPECT_EQ(kernelName(fallback), "cubicSpline");
    EXPECT_FLOAT_EQ(support(fallback), 0.02f);  // 2 particle spacings
    for (const std::string name :
         {"cubicSpline", "wendlandC2", "wendlandC4", "poly6", "spiky", "poly6Spiky"}) {
        const Kernel any = makeKernel(Dictionary::parse("kernel { type " + name + "; } h 1;"));
        EXPECT_EQ(kernelName(any), name);
    }
}

TEST(KernelSelection, ErrorsNameTheEntry) {
    try {
        makeKernel(Dictionary::parse("kernel\n{\n    type cubicSplin;\n}\nh 0.1;\n", "sphSchemes"));
        FAIL() << "unknown kernel accepted";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("sphSchemes:3"), std::string::npos) << m;
        EXPECT_NE(m.find("kernel/type"), std::string::npos) << m;
        EXPECT_NE(m.find("unknown 'cubicSplin'; valid: cubicSpline, poly6, poly6Spiky, spiky, "
                         "wendlandC2, wendlandC4"),
                  std::string::npos)
            << m;
        EXPECT_NE(m.find("did you mean 'cubicSpline'"), std::string::npos) << m;
    }
    EXPECT_THROW(makeKernel(Dictionary::parse("h 0.1; support 0.2;")), Error);
    EXPECT_THROW(makeKernel(Dictionary::parse("h -0.1;")), Error);
    EXPECT_THROW(makeKernel(Dictionary::parse("kernel { type spiky; }")), Error);
    try {
        makeKernel(Dictionary::parse("support 0;", "sphSchemes"));
        FAIL() << "zero support accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("support: expected a support radius > 0 (m)"),
                  std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace spindrift::sph
