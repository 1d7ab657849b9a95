#include "render/LevelSetSurface.h"

#include "common/TestDir.h"
#include "render/Renderer.h"
#include "render/Scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace spindrift::render {
namespace {

constexpr float h = 0.01f;  // voxel, m
constexpr float radius = 0.3f;

/// The exact signed distance of a sphere of radius 0.3 m at the origin on an 80^3 grid.
std::unique_ptr<LevelSetSurface> sphere() {
    const int n = 80;
    const Vec3f origin = Vec3f::Constant(-0.395f);
    std::vector<float> v(std::size_t(n) * n * n);
    for (int k = 0; k < n; ++k) {
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                const Vec3f p = origin + h * Vec3f(float(i), float(j), float(k));
                v[std::size_t(i) + n * (j + std::size_t(n) * k)] = p.norm() - radius;
            }
        }
    }
    return LevelSetSurface::fromDense(origin, h, {n, n, n}, v, 3.0f * h);
}

TEST(LevelSetSurface, SphereTracingFindsTheSphere) {
    const auto ls = sphere();
    float t = 0.0f;
    Vec3f n;
    ASSERT_TRUE(ls->intersect({0.05f, -0.02f, -1.0f}, {0, 0, 1}, 0.0f, 10.0f, t, n));
    const float z = -std::sqrt(radius * radius - 0.05f * 0.05f - 0.02f * 0.02f);
    // A twentieth of a voxel: trilinear interpolation of an exact distance errs by
    // O(h^2 / r) near a sphere, about 0.03 h here.
    EXPECT_NEAR(t, 1.0f + z, 0.05f * h);
    EXPECT_NEAR(n.dot(Vec3f(0.05f, -0.02f, z) / radius), 1.0f, 1e-3f);  // central differences
    // From inside (a refracted ray), the far side; the normal still points outward.
    ASSERT_TRUE(ls->intersect({0, 0, 0}, {1, 0, 0}, 0.0f, 10.0f, t, n));
    EXPECT_NEAR(t, radius, 0.05f * h);
    EXPECT_GT(n.x(), 0.999f);
    // Misses: beside the sphere, and a tMax short of it.
    EXPECT_FALSE(ls->intersect({0.5f, 0, -1}, {0, 0, 1}, 0.0f, 10.0f, t, n));
    EXPECT_FALSE(ls->intersect({0, 0, -1}, {0, 0, 1}, 0.0f, 0.6f, t, n));
    // Deep inside, beyond the narrow band, the distance is the background's -3 voxels.
    EXPECT_FLOAT_EQ(ls->distance({0, 0, 0.1f}), -3.0f * h);
}

TEST(LevelSetSurface, SphereCoversPiRSquaredPixelsWithoutAMesh) {
    const auto ls = sphere();
    Scene scene;
    const int white = scene.addMaterial(Material::diffuse({1, 1, 1}));
    scene.commit();
    Environment env;
    RenderOptions o;
    o.samples = 1;
    o.jitter = false;
    Renderer renderer(scene, env, o);
    renderer.setLevelSet(ls.get(), white);
    const int n = 200;
    const float view = 0.8f;
    const RenderOutput out =
        renderer.render(Camera::orthographic({{0, 0, 2}, {0, 0, 0}, {0, 1, 0}}, view, n, n));
    std::size_t hits = 0;
    for (auto id : out.geomId) {
        hits += id == Renderer::levelSetId;
    }
    const float rp = radius * float(n) / view;
    const float expected = std::numbers::pi_v<float> * rp * rp;
    EXPECT_NEAR(float(hits), expected, 0.01f * expected);  // 1%: the bound
}

TEST(LevelSetSurface, VdbRoundTrip) {
    test::TestDir dir;
    const auto ls = sphere();
    ls->write(dir / "surface.vdb");
    const auto back = LevelSetSurface::read(dir / "surface.vdb");
    EXPECT_EQ(back->activeVoxelCount(), ls->activeVoxelCount());
    EXPECT_NEAR(back->distance({0.31f, 0, 0}), 0.01f, 1e-4f);  // trilinear of exact distances
}

}  // namespace
}  // namespace spindrift::render
