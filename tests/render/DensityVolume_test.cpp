#include "render/DensityVolume.h"

#include "common/TestDir.h"
#include "core/Error.h"
#include "render/Environment.h"
#include "render/Renderer.h"
#include "render/Scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace spindrift::render {
namespace {

constexpr float h = 0.02f;  // voxel size, m
constexpr int nxy = 40;
constexpr int nz = 30;

/// Density 1 in voxel layers k = 10..19 of a 40 x 40 x 30 grid at the origin: a slab whose
/// trilinear density integrates to exactly 10 voxels = 0.2 m along z.
std::unique_ptr<DensityVolume> slab() {
    std::vector<float> v(std::size_t(nxy) * nxy * nz, 0.0f);
    for (int k = 10; k < 20; ++k) {
        for (int j = 0; j < nxy; ++j) {
            for (int i = 0; i < nxy; ++i) {
                v[std::size_t(i) + nxy * (j + std::size_t(nxy) * k)] = 1.0f;
            }
        }
    }
    return DensityVolume::fromDense(Vec3f::Zero(), h, {nxy, nxy, nz}, v);
}

Environment uniformWhite() {
    Environment::Sky sky;
    sky.zenith = sky.horizon = sky.ground = Vec3f::Zero();
    Environment::Sun sun;
    sun.intensity = 0.0f;
    Environment::Background bg;
    bg.type = Environment::Background::Type::uniform;
    bg.top = Vec3f::Ones();
    return Environment(sky, sun, bg);
}

TEST(DensityVolume, TrilinearSamplingReproducesALinearField) {
    // Trilinear interpolation is exact for a linear field wherever all eight neighbours carry
    // it: inside leaves (the fast path) and across leaf boundaries (BoxSampler).
    const int n = 24;
    std::vector<float> v(std::size_t(n) * n * n);
    const auto field = [](const Vec3f& p) {
        return 1.0f + 2.0f * p.x() - 1.5f * p.y() + 0.5f * p.z();
    };
    for (int k = 0; k < n; ++k) {
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                v[std::size_t(i) + n * (j + std::size_t(n) * k)] =
                    field(h * Vec3f(float(i), float(j), float(k)));
            }
        }
    }
    const auto volume = DensityVolume::fromDense(Vec3f::Zero(), h, {n, n, n}, v);
    int checked = 0;
    for (float x = 0.0f; x <= float(n - 1) * h; x += 0.37f * h) {
        for (float y = 0.0f; y <= float(n - 1) * h; y += 0.41f * h) {
            const Vec3f p(x, y, 0.53f * x + 0.1f * h);
            if (p.z() > float(n - 1) * h) {
                continue;
            }
            EXPECT_NEAR(volume->density(p), field(p), 1e-5f) << p.transpose();  // float rounding
            ++checked;
        }
    }
    EXPECT_GT(checked, 1000);
    EXPECT_EQ(volume->density({10.0f, 10.0f, 10.0f}), 0.0f);  // the background
}

TEST(DensityVolume, SlabTransmitsExpMinusSigmaLOfTheBackground) {
    const auto volume = slab();
    const float L = 10 * h;
    const Vec3f sigma(5.0f, 10.0f, 20.0f);  // optical depths 1, 2 and 4 through the slab
    VolumeSettings s;
    s.absorption = sigma;
    s.scattering.setZero();
    s.stepSize = 0.5f * h;
    const Environment env = uniformWhite();
    volume->prepare(s, env);
    Scene scene;
    scene.commit();
    RenderOptions o;
    o.samples = 4;
    Renderer renderer(scene, env, o);
    renderer.setVolume(volume.get());
    // Looking down through the middle of the slab (x, y in [0.1, 0.7] m).
    const Camera cam =
        Camera::orthographic({{0.39f, 0.39f, 2.0f}, {0.39f, 0.39f, 0.0f}, {0, 1, 0}}, 0.5f, 32, 32);
    const RenderOutput out = renderer.render(cam);
    for (int c = 0; c < 3; ++c) {
        const float expected = std::exp(-sigma[c] * L);
        for (const Vec3f& p : out.image.pixels()) {
            // 1%: the bound; jittered steps on the linear density ramps at the faces
            // err far less (their errors cancel between the two faces for a normal ray).
            ASSERT_NEAR(p[c], expected, 0.01f * expected) << "channel " << c;
        }
    }
    EXPECT_GT(out.stats.volumeSamples, 0);
}

TEST(DensityVolume, ObliqueRayThroughSlabAndEmission) {
    const auto volume = slab();
    const float L = 10 * h;
    const float theta = 0.5f;  // rad from the normal
    const Vec3f dir(std::sin(theta), 0.0f, -std::cos(theta));
    const Vec3f origin = Vec3f(0.2f, 0.4f, 0.5f) - 0.1f * dir;
    VolumeSettings s;
    s.absorption = Vec3f(5.0f, 5.0f, 5.0f);
    s.scattering.setZero();
    s.emission = Vec3f(1.0f, 2.0f, 3.0f);
    s.stepSize = 0.1f * h;
    volume->prepare(s, uniformWhite());
    Vec3f Lsum = Vec3f::Zero();
    Vec3f Tsum = Vec3f::Zero();
    const int rays = 16;
    for (int k = 0; k < rays; ++k) {
        Vec3f Lr;
        Vec3f Tr;
        std::int64_t samples = 0;
        volume->integrate(origin, dir, 10.0f, (float(k) + 0.5f) / float(rays), Lr, Tr, samples);
        Lsum += Lr;
        Tsum += Tr;
    }
    const float path = L / std::cos(theta);
    const float T = std::exp(-5.0f * path);
    // Emission-absorption of a homogeneous layer: L = e / sigma (1 - T).
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(Tsum[c] / rays, T, 0.01f * T);  // 1%: the bound
        const float Le = s.emission[c] / 5.0f * (1.0f - T);
        EXPECT_NEAR(Lsum[c] / rays, Le, 0.01f * Le);  // 1%: same quadrature as T
    }
}

TEST(DensityVolume, CachedSunTransmittanceMatchesTheSlantPath) {
    const auto volume = slab();
    const float L = 10 * h;
    VolumeSettings s;
    s.absorption = Vec3f(3.0f, 6.0f, 9.0f);
    s.scattering = Vec3f(1.0f, 1.0f, 1.0f);
    Environment::Sun sun;
    const float theta = 0.6f;
    sun.direction = Vec3f(std::sin(theta) * 0.6f, std::sin(theta) * 0.8f, std::cos(theta));
    const Environment env({}, sun, {});
    volume->prepare(s, env);
    const float path = L / std::cos(theta);
    // Below the slab (inside the grid and outside it), the sun is seen through the whole slab.
    for (const Vec3f& p : {Vec3f(0.3f, 0.3f, 0.1f), Vec3f(0.35f, 0.3f, -0.3f)}) {
        const Vec3f T = volume->sunTransmittance(p);
        for (int c = 0; c < 3; ++c) {
            const float expected = std::exp(-(s.absorption[c] + 1.0f) * path);
            // 2%: the slice sweep's trapezoid steps and bilinear interpolation on the slab's
            // density ramps (no cancellation on a slant path).
            EXPECT_NEAR(T[c], expected, 0.02f * expected) << c << " at " << p.transpose();
        }
    }
    // Above the slab nothing is in the way.
    EXPECT_TRUE(volume->sunTransmittance({0.3f, 0.3f, 0.5f}).isApprox(Vec3f::Ones(), 1e-6f));
    EXPECT_TRUE(volume->sunTransmittance({0.3f, 0.3f, 3.0f}).isApprox(Vec3f::Ones(), 1e-6f));
    EXPECT_GE(volume->prepareSeconds(), 0.0);
}

TEST(DensityVolume, MarchWithCachedSunMatchesAStepByStepReference) {
    // The march reads density and the sun's transmittance from the dense cache nodes (and,
    // for grey media, interpolates exp(-sigma tau) itself); a reference built from the public
    // point queries (density, sunTransmittance) with the same steps and the same exact
    // per-step formula must agree: grey and coloured media, a slant ray, a slant sun.
    const auto volume = slab();
    Environment::Sky sky;
    sky.zenith = sky.horizon = sky.ground = Vec3f::Zero();
    Environment::Sun sun;
    sun.direction = Vec3f(0.4f, 0.2f, 1.0f);
    sun.intensity = 3.0f;
    sun.colour = Vec3f::Ones();
    const Environment env(sky, sun, {});
    const Vec3f o(0.3f, 0.3f, 0.55f);
    const Vec3f d = Vec3f(0.3f, 0.2f, -1.0f).normalized();
    const float tMax = 0.6f;
    for (const Vec3f& absorption : {Vec3f(4, 4, 4), Vec3f(3, 6, 9)}) {
        VolumeSettings s;
        s.absorption = absorption;
        s.scattering = Vec3f(1, 1, 1);
        s.jitter = false;
        volume->prepare(s, env);
        Vec3f L;
        Vec3f T;
        std::int64_t samples = 0;
        volume->integrate(o, d, tMax, 0.5f, L, T, samples);
        const Vec3f sigmaT = s.absorption + s.scattering;
        const Vec3f sunSource =
            s.scattering.cwiseProduct(env.sunIrradiance()) / (4.0f * std::numbers::pi_v<float>);
        Vec3f Lref = Vec3f::Zero();
        Vec3f Tref = Vec3f::Ones();
        for (int k = 0; (float(k) + 0.5f) * h <= tMax; ++k) {
            const Vec3f p = o + ((float(k) + 0.5f) * h) * d;
            const float rho = volume->density(p);
            if (rho <= 0.0f) {
                continue;
            }
            const Vec3f source = rho * sunSource.cwiseProduct(volume->sunTransmittance(p));
            for (int c = 0; c < 3; ++c) {
                const float stepT = std::exp(-sigmaT[c] * rho * h);
                Lref[c] += Tref[c] * source[c] * (1.0f - stepT) / (sigmaT[c] * rho);
                Tref[c] *= stepT;
            }
        }
        ASSERT_GT(Lref.minCoeff(), 0.0f);  // the ray crosses the lit slab
        for (int c = 0; c < 3; ++c) {
            // 0.5%: the grey march interpolates exp(-sigma tau) where the reference takes the
            // exponential of the interpolated tau; sigma tau changes by <= 0.15 across a node
            // (1/8 of its square is the bound on the difference), the rest is float rounding.
            EXPECT_NEAR(L[c], Lref[c], 5e-3f * Lref[c]) << c;
            EXPECT_NEAR(T[c], Tref[c], 1e-4f) << c;  // the same densities, rounding only
        }
    }
}

TEST(DensityVolume, SkipsEmptySpaceAndStopsWhenOpaque) {
    const auto volume = slab();
    VolumeSettings s;
    s.scattering.setZero();
    s.absorption = Vec3f::Constant(1000.0f);  // opaque within a few steps
    s.stepSize = 0.1f * h;
    volume->prepare(s, uniformWhite());
    Vec3f L;
    Vec3f T;
    std::int64_t samples = 0;
    volume->integrate({5, 5, 5}, {0, 0, 1}, 100.0f, 0.5f, L, T, samples);
    EXPECT_EQ(samples, 0);  // misses the grid
    EXPECT_TRUE(T.isApprox(Vec3f::Ones()));
    volume->integrate({0.4f, 0.4f, 2.0f}, {0, 0, -1}, 100.0f, 0.5f, L, T, samples);
    EXPECT_LT(T.maxCoeff(), s.cutoff);
    // The grid is 30 voxels deep (300 steps of 0.1 voxel); marching stops a few voxels in.
    EXPECT_LT(samples, 200);
    const std::int64_t before = samples;
    volume->integrate({0.4f, 0.4f, 2.0f}, {0, 0, -1}, 1.0f, 0.5f, L, T, samples);
    EXPECT_EQ(samples, before);  // a surface in front of the volume: nothing to integrate
}

TEST(DensityVolume, EmptyBricksAreSkippedWithoutChangingTheIntegral) {
    // Two cubes of density 16 voxels apart in a 64^3 grid: a ray through both crosses empty
    // bricks between them (and around them), which the march leaves without sampling. The
    // result must equal a step-by-step reference over the whole ray from the public point
    // queries, with every lattice point sampled.
    const int N = 64;
    std::vector<float> v(std::size_t(N) * N * N, 0.0f);
    for (int k = 0; k < N; ++k) {
        for (int j = 20; j < 28; ++j) {
            for (int i = 20; i < 28; ++i) {
                if ((k >= 4 && k < 12) || (k >= 44 && k < 52)) {
                    v[std::size_t(i) + N * (j + std::size_t(N) * k)] = 0.5f + 0.01f * float(k % 7);
                }
            }
        }
    }
    // A 64^3 box of empty voxels around the cubes: a corner voxel keeps it that large.
    v[std::size_t(N) * N * N - 1] = 1e-3f;
    const auto volume = DensityVolume::fromDense(Vec3f::Zero(), h, {N, N, N}, v);
    VolumeSettings s;
    s.absorption = Vec3f(3, 3, 3);
    s.scattering = Vec3f(1, 1, 1);
    s.jitter = false;
    s.maxStepFactor = 1;
    Environment::Sky sky;
    sky.zenith = sky.horizon = sky.ground = Vec3f::Zero();
    Environment::Sun sun;
    sun.direction = Vec3f(0.2f, 0.1f, 1.0f);
    sun.colour = Vec3f::Ones();
    const Environment env(sky, sun, {});
    volume->prepare(s, env);
    const Vec3f o(24.3f * h, 23.8f * h, 70.0f * h);
    const Vec3f d = Vec3f(0.01f, 0.02f, -1.0f).normalized();
    const float tMax = 75.0f * h;
    Vec3f L;
    Vec3f T;
    std::int64_t samples = 0;
    volume->integrate(o, d, tMax, 0.5f, L, T, samples);
    const float sigmaT = 4.0f;
    const float sunSource = 1.0f * sun.intensity / (4.0f * std::numbers::pi_v<float>);
    float Lref = 0.0f;
    float Tref = 1.0f;
    int lattice = 0;
    for (int k = 0; (float(k) + 0.5f) * h <= tMax; ++k) {
        const Vec3f p = o + ((float(k) + 0.5f) * h) * d;
        ++lattice;
        const float rho = volume->density(p);
        if (rho <= 0.0f) {
            continue;
        }
        const float stepT = std::exp(-sigmaT * rho * h);
        Lref += Tref * sunSource * volume->sunTransmittance(p).x() * (1.0f - stepT) / sigmaT;
        Tref *= stepT;
    }
    ASSERT_LT(Tref, 0.9f);                   // the ray crosses both cubes
    EXPECT_NEAR(T.x(), Tref, 1e-4f);         // the same densities, rounding only
    EXPECT_NEAR(L.x(), Lref, 5e-3f * Lref);  // as in the step-by-step test above
    // Two cubes of 8 voxels plus their trilinear ramps and the brick around them: at most
    // 2 x 24 samples of the ~70 lattice points in the box.
    EXPECT_LT(samples, 48);
    EXPECT_GT(lattice, 60);
}

TEST(DensityVolume, LongerStepsInAThinMediumKeepTheSlabTransmittance) {
    // A thin slab (optical depth 0.2 over its 10 voxels): steps of a voxel have depth 0.02,
    // so the march may take steps of 4 voxels (depth 0.08 < thinStepDepth 0.2) and must still
    // transmit exp(-sigma L) within the 1%, with about a quarter of the samples.
    const auto volume = slab();
    const float L = 10 * h;
    VolumeSettings s;
    s.absorption = Vec3f(1, 1, 1);
    s.scattering.setZero();
    const Vec3f dir(0.0f, 0.0f, -1.0f);
    std::int64_t counts[2] = {0, 0};
    for (int run = 0; run < 2; ++run) {
        s.maxStepFactor = run == 0 ? 1 : 4;
        volume->prepare(s, uniformWhite());
        float Tsum = 0.0f;
        const int rays = 64;
        for (int k = 0; k < rays; ++k) {
            Vec3f Lr;
            Vec3f Tr;
            const Vec3f origin(0.3f + 0.003f * float(k), 0.4f, 0.7f);
            volume->integrate(origin, dir, 10.0f, (float(k) + 0.5f) / float(rays), Lr, Tr,
                              counts[run]);
            Tsum += Tr.x();
        }
        const float expected = std::exp(-1.0f * L);
        EXPECT_NEAR(Tsum / rays, expected, 0.01f * expected) << "maxStepFactor " << s.maxStepFactor;
    }
    // 4x longer steps through a 12-node box: 4 samples a ray instead of 11 (the steps at the
    // ends of the box shorten), so well under half.
    EXPECT_LT(2 * counts[1], counts[0]);
    EXPECT_GT(counts[1], 0);
}

TEST(DensityVolume, VdbRoundTripAndErrors) {
    test::TestDir dir;
    const auto volume = slab();
    volume->write(dir / "0.1/surface/density.vdb");
    const auto back = DensityVolume::read(dir / "0.1/surface/density.vdb");
    EXPECT_EQ(back->activeVoxelCount(), volume->activeVoxelCount());
    EXPECT_FLOAT_EQ(back->voxelSize(), h);
    const auto b = back->bounds();
    EXPECT_NEAR(b.lo.z(), 9.5 * h, 1e-6);  // voxel k = 10 spans [9.5, 10.5] h
    EXPECT_NEAR(b.hi.z(), 19.5 * h, 1e-6);
    try {
        DensityVolume::read(dir / "missing.vdb");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("missing.vdb: no such file (run sphSurface)"),
                  std::string::npos);
    }
    try {
        DensityVolume::read(dir / "0.1/surface/density.vdb", "smoke");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("no grid 'smoke'; found: density"), std::string::npos);
    }
}

}  // namespace
}  // namespace spindrift::render
