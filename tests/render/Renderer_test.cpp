#include "render/Renderer.h"

#include "core/Error.h"
#include "render/Scene.h"
#include "render/TestMeshes.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace spindrift::render {
namespace {

constexpr float pi = std::numbers::pi_v<float>;

/// A camera looking down -z at the origin from z = 10, `viewHeight` metres tall.
Camera topOrtho(float viewHeight, int w, int h) {
    return Camera::orthographic({{0, 0, 10}, {0, 0, 0}, {0, 1, 0}}, viewHeight, w, h);
}

RenderOptions exactOptions() {
    RenderOptions o;
    o.samples = 1;
    o.jitter = false;
    return o;
}

std::size_t coveredPixels(const RenderOutput& out) {
    std::size_t n = 0;
    for (auto id : out.geomId) {
        n += id != Renderer::noHitId;
    }
    return n;
}

TEST(Renderer, UnitSphereCoversPiRSquaredPixels) {
    const auto mesh = test::icosphere(5);
    ASSERT_GT(mesh.volume(), 0.0);  // outward winding
    Scene scene;
    scene.addMesh(mesh, scene.addMaterial(Material::diffuse({0.8f, 0.8f, 0.8f})));
    scene.commit();
    Environment env;
    // 400 x 400 pixels over 3 m: r = 1 m is 133.3 pixels.
    const int n = 400;
    const float view = 3.0f;
    Renderer renderer(scene, env, exactOptions());
    const RenderOutput out = renderer.render(topOrtho(view, n, n));
    const float rPixels = float(n) / view;
    const float expected = pi * rPixels * rPixels;
    // 1%: the bound. The level-5 icosphere's silhouette loses ~0.05% of the disc's
    // area and pixel-centre counting errs by O(perimeter^(1/2)) pixels, both far below it.
    EXPECT_NEAR(float(coveredPixels(out)), expected, 0.01f * expected);
    // Coverage (alpha) of a one-sample render is the hit mask.
    double alpha = 0.0;
    for (float a : out.image.alpha()) {
        alpha += a;
    }
    EXPECT_NEAR(alpha, double(coveredPixels(out)), 0.5);
}

TEST(Renderer, CubeSilhouetteIsASquare) {
    Scene scene;
    scene.addMesh(test::box({-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f}),
                  scene.addMaterial(Material::diffuse({0.5f, 0.5f, 0.5f})));
    scene.commit();
    Environment env;
    const int n = 200;
    const float view = 2.0f;  // the unit cube spans pixels [50, 150) on both axes
    Renderer renderer(scene, env, exactOptions());
    const RenderOutput out = renderer.render(topOrtho(view, n, n));
    int mismatches = 0;
    for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
            // Pixel centres at world (x + 0.5) * view / n - 1: inside |.| < 0.5 exactly for
            // pixels 50..149; no centre lies on the edge.
            const float wx = (float(x) + 0.5f) * view / float(n) - 1.0f;
            const float wy = 1.0f - (float(y) + 0.5f) * view / float(n);
            const bool inside = std::abs(wx) < 0.5f && std::abs(wy) < 0.5f;
            const bool hit = out.geomId[std::size_t(y) * n + x] != Renderer::noHitId;
            mismatches += inside != hit;
        }
    }
    EXPECT_EQ(mismatches, 0);
    EXPECT_EQ(coveredPixels(out), 100u * 100u);
    // The top face is hit at depth 10 - 0.5 along the view direction.
    EXPECT_NEAR(out.depth[std::size_t(100) * n + 100], 9.5f, 1e-4f);  // float ray arithmetic
}

/// Nearest sphere along a ray, brute force (analytic ray-sphere intersection).
int nearestSphere(
    const Vec3f& o, const Vec3f& d, const std::vector<Vec3f>& c, float r, float& tBest) {
    int best = -1;
    tBest = std::numeric_limits<float>::infinity();
    for (std::size_t i = 0; i < c.size(); ++i) {
        const Vec3f oc = o - c[i];
        const float b = oc.dot(d);
        const float disc = b * b - (oc.squaredNorm() - r * r);
        if (disc < 0.0f) {
            continue;
        }
        const float t = -b - std::sqrt(disc);
        if (t > 0.0f && t < tBest) {
            tBest = t;
            best = int(i);
        }
    }
    return best;
}

TEST(Renderer, ParticleRenderHitsEveryVisibleParticle) {
    std::mt19937 gen(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const float r = 0.02f;
    std::vector<Vec3f> centres(400);
    for (auto& c : centres) {
        c = Vec3f(u(gen), u(gen), u(gen));
    }
    for (auto shape : {Scene::Kind::spheres, Scene::Kind::discs}) {
        Scene scene;
        scene.addPoints(shape, centres, r, {}, {},
                        scene.addMaterial(Material::diffuse({0.9f, 0.2f, 0.2f})));
        scene.commit();
        Environment env;
        const int w = 320;
        const int h = 240;
        const Camera cam =
            Camera::perspective({{0.3f, -4.0f, 0.5f}, {0, 0, 0}, {0, 0, 1}}, 40.0f, w, h);
        Renderer renderer(scene, env, exactOptions());
        const RenderOutput out = renderer.render(cam);
        int visible = 0;
        int found = 0;
        for (std::size_t i = 0; i < centres.size(); ++i) {
            float px = 0.0f;
            float py = 0.0f;
            float depth = 0.0f;
            if (!cam.project(centres[i], px, py, depth) || px < 0 || py < 0 || px >= w || py >= h) {
                continue;
            }
            // The ray through the centre of the pixel the particle projects into.
            const int ix = int(px);
            const int iy = int(py);
            Vec3f o;
            Vec3f d;
            cam.generateRay(float(ix) + 0.5f, float(iy) + 0.5f, o, d);
            float t = 0.0f;
            int nearest = -1;
            if (shape == Scene::Kind::spheres) {
                nearest = nearestSphere(o, d, centres, r, t);
            } else {
                // A ray-facing disc is hit where the ray passes within r of its centre, at the
                // centre's distance along the ray.
                float best = std::numeric_limits<float>::infinity();
                for (std::size_t k = 0; k < centres.size(); ++k) {
                    const float tc = (centres[k] - o).dot(d);
                    if (tc > 0.0f && (o + tc * d - centres[k]).norm() < r && tc < best) {
                        best = tc;
                        nearest = int(k);
                    }
                }
            }
            if (nearest != int(i)) {
                continue;  // occluded by another particle, or the pixel centre misses it
            }
            ++visible;
            const std::size_t p = std::size_t(iy) * w + ix;
            found += out.geomId[p] == 0u && out.primId[p] == unsigned(i);
        }
        EXPECT_GT(visible, 200);  // most of the 400 are in view and unoccluded
        EXPECT_EQ(found, visible) << (shape == Scene::Kind::spheres ? "spheres" : "discs");
    }
}

TEST(Renderer, FrontFaceCullingOpensAClosedBox) {
    // Seen from above, a closed unit box shows its top face (depth 9.5); with its front faces
    // culled, the camera sees the inside of the bottom face (depth 10.5), in packets and
    // single rays alike; shadow rays still hit the culled faces.
    for (bool packets : {true, false}) {
        Scene scene;
        scene.addMesh(test::box({-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f}),
                      scene.addMaterial(Material::diffuse({1, 1, 1})), Scene::Culling::front);
        scene.commit();
        Environment env;
        RenderOptions o = exactOptions();
        o.packets = packets;
        const RenderOutput out = Renderer(scene, env, o).render(topOrtho(2.0f, 8, 8));
        EXPECT_NEAR(out.depth[4 * 8 + 4], 10.5f, 1e-4f);  // float ray arithmetic
        // The floor inside is lit only by the sky: the box's own top blocks the sun.
        Environment::Sky black;
        black.zenith = black.horizon = black.ground = Vec3f::Zero();
        Environment::Sun sun;
        sun.direction = {0, 0, 1};
        const RenderOutput dark =
            Renderer(scene, Environment(black, sun, {}), o).render(topOrtho(2.0f, 8, 8));
        EXPECT_EQ(dark.image.at(4, 4).x(), 0.0f);
    }
    Scene back;
    back.addMesh(test::box({-0.5f, -0.5f, -0.5f}, {0.5f, 0.5f, 0.5f}),
                 back.addMaterial(Material::diffuse({1, 1, 1})), Scene::Culling::back);
    back.commit();
    Environment env;
    const RenderOutput out = Renderer(back, env, exactOptions()).render(topOrtho(2.0f, 8, 8));
    EXPECT_NEAR(out.depth[4 * 8 + 4], 9.5f, 1e-4f);  // back culling keeps the outside
}

TEST(Renderer, WaterCastsNoShadowButGlassyGeometryIsSeenThroughIt) {
    // A white floor under a water block, the sun high (off the view axis, so its highlight on
    // the water stays out of the pixel), a black sky: the floor seen from above through the
    // water is lit by the full sun (water casts no shadow), attenuated by the two interfaces
    // and the absorption: E cos(theta_sun) / pi (1-F)^2 tau.
    Scene scene;
    scene.addMesh(test::box({-5, -5, -1}, {5, 5, 0}),
                  scene.addMaterial(Material::diffuse({1, 1, 1})));
    const Vec3f sigma(0.5f, 0.5f, 0.5f);
    scene.addMesh(test::box({-2, -2, 0.5f}, {2, 2, 1.5f}),
                  scene.addMaterial(Material::water(1.33f, sigma)));
    scene.commit();
    Environment::Sky sky;
    sky.zenith = sky.horizon = sky.ground = Vec3f::Zero();
    Environment::Sun sun;
    sun.direction = {0.3f, 0, 1};
    sun.intensity = 2.0f;
    sun.colour = {1, 1, 1};
    const float cosSun = 1.0f / std::sqrt(1.09f);
    for (bool packets : {true, false}) {
        RenderOptions o = exactOptions();
        o.packets = packets;
        const RenderOutput out =
            Renderer(scene, Environment(sky, sun, {}), o).render(topOrtho(1.0f, 8, 8));
        const float F = std::pow(0.33f / 2.33f, 2.0f);
        const float expected = 2.0f * cosSun / pi * (1 - F) * (1 - F) * std::exp(-0.5f);
        // 2%: the paths reflected inside the block (F^2 ~ 4e-4 of the light) and the tail of
        // the sun's highlight are left out of the estimate.
        EXPECT_NEAR(out.image.at(4, 4).x(), expected, 0.02f * expected);
        EXPECT_EQ(out.geomId[4 * 8 + 4], 1u);  // the camera ray's first hit is the water
    }
}

TEST(Renderer, PacketsAndSingleRaysAgree) {
    Scene scene;
    scene.addMesh(test::icosphere(3, {0, 0, 0.5f}, 0.5f),
                  scene.addMaterial(Material::water(1.33f, {1, 0.3f, 0.2f})));
    scene.addMesh(test::box({-2, -2, -0.1f}, {2, 2, 0}),
                  scene.addMaterial(Material::glossy({0.6f, 0.6f, 0.5f}, 0.05f, 50)));
    scene.commit();
    Environment env;
    RenderOptions o;
    o.samples = 2;
    const Camera cam =
        Camera::perspective({{1.5f, -2.5f, 1.5f}, {0, 0, 0.3f}, {0, 0, 1}}, 45.0f, 67, 45);
    o.packets = true;
    const RenderOutput a = Renderer(scene, env, o).render(cam);
    o.packets = false;
    const RenderOutput b = Renderer(scene, env, o).render(cam);
    double maxDiff = 0.0;
    for (std::size_t i = 0; i < a.image.pixels().size(); ++i) {
        maxDiff = std::max(
            maxDiff, double((a.image.pixels()[i] - b.image.pixels()[i]).cwiseAbs().maxCoeff()));
    }
    // Same rays, same shading: only Embree's packet and single-ray kernels may differ in the
    // last bits of t.
    EXPECT_LT(maxDiff, 1e-3);
    EXPECT_EQ(a.stats.cameraRays, 67 * 45 * 2);
    EXPECT_GT(a.stats.shadowRays, 0);
}

TEST(Renderer, WaterSlabTransmitsFresnelAndBeerLambert) {
    // A 0.5 m thick water slab inside a uniform sky, seen at normal incidence. The camera ray
    // reflects (F) or enters; inside, every arrival at a face leaves (1-F) to the sky and
    // reflects F back, each crossing attenuated by tau = exp(-sigma d). Summed over internal
    // reflections: L0 (F + (1-F)^2 tau / (1 - F tau)), with F = ((n-1)/(n+1))^2.
    const float ior = 1.33f;
    const Vec3f sigma(2.0f, 0.5f, 0.1f);
    const float d = 0.5f;
    Scene scene;
    scene.addMesh(test::box({-5, -5, -d}, {5, 5, 0}),
                  scene.addMaterial(Material::water(ior, sigma)));
    scene.commit();
    Environment::Sky sky;
    sky.zenith = sky.horizon = sky.ground = Vec3f(0.7f, 0.7f, 0.7f);
    Environment::Sun sun;
    sun.intensity = 0.0f;
    Environment::Background bg;
    bg.type = Environment::Background::Type::sky;
    Environment env(sky, sun, bg);
    RenderOptions o = exactOptions();
    o.maxBounces = 8;
    o.minWeight = 1e-3f;  // the series to ~1e-3 of L0, below the default's cut
    const RenderOutput out = Renderer(scene, env, o).render(topOrtho(1.0f, 8, 8));
    const float F = std::pow((ior - 1.0f) / (ior + 1.0f), 2.0f);
    for (int c = 0; c < 3; ++c) {
        const float tau = std::exp(-sigma[c] * d);
        const float expected = 0.7f * (F + (1 - F) * (1 - F) * tau / (1 - F * tau));
        // 0.2%: branches below weight 1e-3 return the (same) sky unattenuated, an error of at
        // most 1e-3 of L0 per cut branch.
        EXPECT_NEAR(out.image.at(4, 4)[c], expected, 2e-3f * 0.7f) << "channel " << c;
    }
}

TEST(Renderer, CutBranchesKeepTheImage) {
    // Ending reflection and refraction branches below minWeight in a sky lookup (and dropping
    // water highlights too faint to show, with their shadow rays) saves rays without changing
    // the picture: against the full recursion to maxBounces, the 8-bit sRGB image differs by
    // a PSNR above 40 dB. A water sphere over a glossy floor, sun and gradient sky.
    Scene scene;
    scene.addMesh(test::icosphere(3, {0, 0, 0.5f}, 0.5f),
                  scene.addMaterial(Material::water(1.33f, {1, 0.3f, 0.2f})));
    scene.addMesh(test::box({-2, -2, -0.1f}, {2, 2, 0}),
                  scene.addMaterial(Material::glossy({0.6f, 0.6f, 0.5f}, 0.05f, 50)));
    scene.commit();
    Environment env;
    const Camera cam =
        Camera::perspective({{1.5f, -2.5f, 1.5f}, {0, 0, 0.3f}, {0, 0, 1}}, 45.0f, 96, 64);
    RenderOptions o;
    o.samples = 1;
    o.minWeight = 0.0f;
    const RenderOutput full = Renderer(scene, env, o).render(cam);
    o.minWeight = RenderOptions().minWeight;
    const RenderOutput cut = Renderer(scene, env, o).render(cam);
    const ToneMap srgb;
    double se = 0.0;
    for (std::size_t i = 0; i < full.image.pixels().size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            const double d = std::round(255.0f * srgb.encode(full.image.pixels()[i][c])) -
                             std::round(255.0f * srgb.encode(cut.image.pixels()[i][c]));
            se += d * d / (255.0 * 255.0);
        }
    }
    const double psnr = 10.0 * std::log10(3.0 * double(full.image.pixels().size()) / se);
    // 40 dB: an RMS error of 1% of the display range, below what a viewer sees in a frame.
    EXPECT_GT(psnr, 40.0);
    // The cut must pay: at least a fifth of the secondary rays go.
    EXPECT_LT(double(cut.stats.secondaryRays), 0.8 * double(full.stats.secondaryRays));
    std::printf("PSNR %.1f dB, secondary rays %lld -> %lld\n", psnr,
                (long long)full.stats.secondaryRays, (long long)cut.stats.secondaryRays);
}

TEST(Renderer, DiffuseFloorUnderSunMatchesLambert) {
    // A white Lambertian floor facing the sun straight on, black sky: radiance E_sun / pi.
    Scene scene;
    scene.addMesh(test::box({-5, -5, -1}, {5, 5, 0}),
                  scene.addMaterial(Material::diffuse({1, 1, 1})));
    scene.commit();
    Environment::Sky sky;
    sky.zenith = sky.horizon = sky.ground = Vec3f::Zero();
    Environment::Sun sun;
    sun.direction = {0, 0, 1};
    sun.intensity = 3.0f;
    sun.colour = {1, 1, 1};
    Environment env(sky, sun, {});
    const RenderOutput out = Renderer(scene, env, exactOptions()).render(topOrtho(1.0f, 4, 4));
    EXPECT_NEAR(out.image.at(2, 2).x(), 3.0f / pi, 1e-5f);  // float rounding only

    // A blocker between floor and sun casts a shadow: zero where it covers the floor.
    Scene shadowed;
    const int white = shadowed.addMaterial(Material::diffuse({1, 1, 1}));
    shadowed.addMesh(test::box({-5, -5, -1}, {5, 5, 0}), white);
    shadowed.addMesh(test::box({-0.2f, -0.2f, 1}, {0.2f, 0.2f, 1.1f}), white);
    shadowed.commit();
    const Camera cam = Camera::perspective({{0, -3, 3}, {0, 0, 0}, {0, 0, 1}}, 30.0f, 64, 64);
    const RenderOutput s = Renderer(shadowed, env, exactOptions()).render(cam);
    float px = 0.0f;
    float py = 0.0f;
    float depth = 0.0f;
    ASSERT_TRUE(cam.project({0, 0, 0}, px, py, depth));
    EXPECT_FLOAT_EQ(s.image.at(int(px), int(py)).x(), 0.0f);
    ASSERT_TRUE(cam.project({0.6f, 0, 0}, px, py, depth));
    EXPECT_NEAR(s.image.at(int(px), int(py)).x(), 3.0f / pi, 1e-5f);
}

TEST(Scene, MeshWithAVertexIndexOutOfRangeIsAnErrorNamingTheTriangle) {
    // The indices are checked in the parallel copy into Embree's buffer: the message still
    // names the first bad triangle, its index and the valid range.
    Scene scene;
    const int m = scene.addMaterial(Material::diffuse({0.5f, 0.5f, 0.5f}));
    const std::vector<Vec3f> vertices{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    std::vector<std::array<int, 3>> triangles(1000, {0, 1, 2});
    triangles[700] = {0, 3, 2};
    triangles[900] = {-1, 1, 2};
    try {
        scene.addMesh(vertices, triangles, {}, m);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("triangle 700 has vertex index 3, expected 0..2"),
                  std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace spindrift::render
