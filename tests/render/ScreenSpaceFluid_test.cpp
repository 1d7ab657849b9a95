#include "render/ScreenSpaceFluid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace spindrift::render {
namespace {

TEST(ScreenSpaceFluid, OneParticleSplatsASphereDepthAndChord) {
    const Camera cam = Camera::orthographic({{0, 0, 5}, {0, 0, 0}, {0, 1, 0}}, 1.0f, 101, 101);
    ScreenSpaceSettings s;
    s.radius = 0.1f;  // 10.1 pixels
    ScreenSpaceFluid ssf(cam, s);
    // The particle sits where pixel (50, 50)'s centre looks.
    const std::vector<Vec3f> p = {Vec3f(0.0f, 0.0f, 1.0f)};
    ssf.splat(p);
    const std::size_t centre = 50 * 101 + 50;
    EXPECT_NEAR(ssf.depth()[centre], 4.0f - 0.1f, 1e-5f);  // z of the sphere's front
    EXPECT_NEAR(ssf.thickness()[centre], 0.2f, 1e-5f);     // the diameter
    // A pixel 5 pixels off centre: d = 5 / 101 m, chord 2 sqrt(r^2 - d^2).
    const float d = 5.0f / 101.0f;
    EXPECT_NEAR(ssf.thickness()[centre + 5], 2.0f * std::sqrt(0.01f - d * d), 1e-5f);
    // Outside the disc, nothing.
    EXPECT_TRUE(std::isinf(ssf.depth()[centre + 12]));
    EXPECT_EQ(ssf.thickness()[centre + 12], 0.0f);
    int covered = 0;
    for (float z : ssf.depth()) {
        covered += std::isfinite(z);
    }
    const float expected = 3.14159265f * 10.1f * 10.1f;
    EXPECT_NEAR(float(covered), expected, 0.03f * expected);  // pixel-centre counting on r = 10 px
}

TEST(ScreenSpaceFluid, SmoothingFlattensAParticleLayer) {
    // A layer of particles on a lattice facing the camera: splatted, its depth is bumpy (sphere
    // caps); the bilateral filter should reduce the bumps and keep the mean.
    const Camera cam = Camera::orthographic({{0, 0, 5}, {0, 0, 0}, {0, 1, 0}}, 1.0f, 128, 128);
    ScreenSpaceSettings s;
    s.radius = 0.02f;
    std::vector<Vec3f> layer;
    for (float x = -0.4f; x <= 0.4f; x += 0.025f) {
        for (float y = -0.4f; y <= 0.4f; y += 0.025f) {
            layer.emplace_back(x, y, 0.0f);
        }
    }
    const auto stats = [&](const std::vector<float>& z, double& mean, double& var) {
        double sum = 0.0;
        double sum2 = 0.0;
        int n = 0;
        for (int y = 20; y < 108; ++y) {
            for (int x = 20; x < 108; ++x) {
                const float v = z[std::size_t(y) * 128 + x];
                EXPECT_TRUE(std::isfinite(v));
                sum += v;
                sum2 += double(v) * v;
                ++n;
            }
        }
        mean = sum / n;
        var = sum2 / n - mean * mean;
    };
    ScreenSpaceFluid ssf(cam, s);
    ssf.splat(layer);
    double mean0 = 0.0;
    double var0 = 0.0;
    stats(ssf.depth(), mean0, var0);
    ssf.smooth();
    double mean1 = 0.0;
    double var1 = 0.0;
    stats(ssf.depth(), mean1, var1);
    EXPECT_LT(var1, 0.25 * var0);                // bumps at least halved in amplitude
    EXPECT_NEAR(mean1, mean0, 0.25 * s.radius);  // the surface stays where it was
    // Shading the flat layer: every covered pixel is drawn, with full coverage.
    Image img(128, 128, Vec3f(0.5f, 0.5f, 0.5f));
    ssf.shade(img, {}, Environment());
    EXPECT_FLOAT_EQ(img.alpha()[64 * 128 + 64], 1.0f);
    EXPECT_FLOAT_EQ(img.alpha()[2 * 128 + 2], 0.0f);
    // Geometry in front hides the fluid.
    Image hidden(128, 128, Vec3f(0.5f, 0.5f, 0.5f));
    ssf.shade(hidden, std::vector<float>(128 * 128, 1.0f), Environment());
    EXPECT_TRUE(hidden.at(64, 64).isApprox(Vec3f(0.5f, 0.5f, 0.5f)));
}

/// Mean and variance of the depth over the interior window [20, 108)^2 of a 128^2 map.
void interiorStats(const std::vector<float>& z, double& mean, double& var) {
    double sum = 0.0;
    double sum2 = 0.0;
    int n = 0;
    for (int y = 20; y < 108; ++y) {
        for (int x = 20; x < 108; ++x) {
            const float v = z[std::size_t(y) * 128 + x];
            EXPECT_TRUE(std::isfinite(v));
            sum += v;
            sum2 += double(v) * v;
            ++n;
        }
    }
    mean = sum / n;
    var = sum2 / n - mean * mean;
}

TEST(ScreenSpaceFluid, CurvatureFlowFlattensANoisyLayer) {
    // Particles on a lattice facing the camera, each pushed along the view by up to a quarter
    // radius (a fixed pseudo-random pattern): a noisy flat depth map.
    for (const bool perspective : {false, true}) {
        const Camera cam =
            perspective ? Camera::perspective({{0, 0, 5}, {0, 0, 0}, {0, 1, 0}}, 11.4f, 128, 128)
                        : Camera::orthographic({{0, 0, 5}, {0, 0, 0}, {0, 1, 0}}, 1.0f, 128, 128);
        ScreenSpaceSettings s;
        s.radius = 0.02f;
        s.smoothing = ScreenSpaceSettings::Smoothing::curvatureFlow;
        s.smoothingIterations = 60;
        std::vector<Vec3f> layer;
        std::uint32_t state = 12345u;
        for (float x = -0.4f; x <= 0.4f; x += 0.025f) {
            for (float y = -0.4f; y <= 0.4f; y += 0.025f) {
                state = state * 1664525u + 1013904223u;
                const float u = float(state >> 8) / float(1u << 24);
                layer.emplace_back(x, y, 0.5f * s.radius * (u - 0.5f));
            }
        }
        ScreenSpaceFluid ssf(cam, s);
        ssf.splat(layer);
        const std::vector<float> before = ssf.depth();
        double mean0 = 0.0;
        double var0 = 0.0;
        interiorStats(before, mean0, var0);
        ssf.smooth();
        double mean1 = 0.0;
        double var1 = 0.0;
        interiorStats(ssf.depth(), mean1, var1);
        // 60 steps of lambda = 0.2 damp the lattice's bumps (period ~3 pixels) by orders of
        // magnitude; a factor 10 in variance leaves room for the noise's long wavelengths.
        EXPECT_LT(var1, 0.1 * var0) << "perspective " << perspective;
        // Caps sit in front of the particle plane; flattening them moves the surface back by a
        // fraction of a radius, not more.
        EXPECT_NEAR(mean1, mean0, 0.5 * s.radius) << "perspective " << perspective;
        // No empty pixel is filled and no fluid pixel emptied.
        for (std::size_t p = 0; p < before.size(); ++p) {
            ASSERT_EQ(std::isfinite(before[p]), std::isfinite(ssf.depth()[p])) << p;
        }
    }
}

TEST(ScreenSpaceFluid, CurvatureFlowKeepsASpheresSilhouette) {
    const Camera cam = Camera::orthographic({{0, 0, 5}, {0, 0, 0}, {0, 1, 0}}, 1.0f, 101, 101);
    ScreenSpaceSettings s;
    s.radius = 0.3f;  // 30.3 pixels
    s.smoothing = ScreenSpaceSettings::Smoothing::curvatureFlow;
    s.smoothingIterations = 60;
    ScreenSpaceFluid ssf(cam, s);
    const std::vector<Vec3f> p = {Vec3f(0.0f, 0.0f, 0.0f)};
    ssf.splat(p);
    const std::vector<float> before = ssf.depth();
    ssf.smooth();
    const std::vector<float>& after = ssf.depth();
    float lo = std::numeric_limits<float>::infinity();
    float hi = -lo;
    for (float z : before) {
        if (std::isfinite(z)) {
            lo = std::min(lo, z);
            hi = std::max(hi, z);
        }
    }
    int covered = 0;
    for (std::size_t q = 0; q < before.size(); ++q) {
        ASSERT_EQ(std::isfinite(before[q]), std::isfinite(after[q])) << q;  // same silhouette
        if (std::isfinite(after[q])) {
            ++covered;
            // A diffusion obeys the maximum principle: no new extreme depths (float rounding).
            EXPECT_GE(after[q], lo - 1e-4f);
            EXPECT_LE(after[q], hi + 1e-4f);
        }
    }
    const float expected = 3.14159265f * 30.3f * 30.3f;
    EXPECT_NEAR(float(covered), expected, 0.01f * expected);  // pixel-centre counting, r = 30 px
    // The cap flattens: its tip (the nearest point, depth 4.7) moves back, but the sphere stays
    // a bump: the tip is still nearer than the rim.
    const std::size_t centre = 50 * 101 + 50;
    EXPECT_GT(after[centre], before[centre] + 1e-3f);
    EXPECT_LT(after[centre], after[50 * 101 + 50 + 25]);
}

}  // namespace
}  // namespace spindrift::render
