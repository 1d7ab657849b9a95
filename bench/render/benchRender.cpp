// Render benchmark (bench/render/README.md): the packet and single-ray rates of the surface
// renderer on a ~2M-triangle fluid surface at 1280x720 with 4 samples, the BVH build times at
// low and medium quality, and the density-volume integrator on a 200^3 fog volume, written as
// a .vdb so that OpenVDB's vdb_render can render the same volume at the same step size.
//
// benchRender [OUTDIR [surface|volume|ply|case|water [ROUNDS]|frameVolume [ROUNDS]]]
//   Default: all three benchmarks (`ply`: reading the 2M-triangle surface as binary PLY with
//   geometry::PlyReader and through assimp), writing bench.vdb and PNGs to OUTDIR (else the current
//   directory). `case` writes OUTDIR/damBreakFrame instead: one dam-break-sized frame (the
//   2M-triangle surface, a 200^3 density grid, 20k whitewater particles, the tank) with a
//   renderDict, for `sphRender -case OUTDIR/damBreakFrame` to time a whole frame per stage.
//   `water` times shaded water packets against bare Embree packets, back to back in rounds;
//   `frameVolume` the frame's volume alone (shadow cache and integration), in rounds.

#include "core/FieldIO.h"
#include "core/Parallel.h"
#include "geometry/PlyReader.h"
#include "geometry/TriangleMesh.h"
#include "render/Camera.h"
#include "render/DensityVolume.h"
#include "render/Environment.h"
#include "render/Renderer.h"
#include "render/Scene.h"

#include <Eigen/Geometry>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <sys/resource.h>
#include <vector>

using namespace spindrift;
using namespace spindrift::render;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// CPU seconds of this process (all threads): a rate per CPU second is a rate per core that
/// other processes on a shared machine do not distort as much as wall time.
double cpuSeconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// A breaking-wave-like heightfield over the 4 x 3 m tank floor: n x m quads, 2 n m triangles,
/// with analytic normals.
void waveSurface(int n,
                 int m,
                 std::vector<Vec3f>& v,
                 std::vector<std::array<int, 3>>& t,
                 std::vector<Vec3f>& normals) {
    const auto height = [](float x, float y) {
        return 0.35f + 0.12f * std::sin(2.1f * x + 0.3f * y) * std::cos(1.7f * y) +
               0.03f * std::sin(9.0f * x) * std::sin(11.0f * y) +
               0.2f * std::exp(-4.0f * (x - 1.0f) * (x - 1.0f));
    };
    v.clear();
    t.clear();
    normals.clear();
    for (int j = 0; j <= m; ++j) {
        for (int i = 0; i <= n; ++i) {
            const float x = 4.0f * float(i) / float(n);
            const float y = 3.0f * float(j) / float(m);
            const float e = 1e-3f;
            const float dx = (height(x + e, y) - height(x - e, y)) / (2 * e);
            const float dy = (height(x, y + e) - height(x, y - e)) / (2 * e);
            v.emplace_back(x, y, height(x, y));
            normals.push_back(Vec3f(-dx, -dy, 1.0f).normalized());
        }
    }
    for (int j = 0; j < m; ++j) {
        for (int i = 0; i < n; ++i) {
            const int a = j * (n + 1) + i;
            t.push_back({a, a + 1, a + n + 2});
            t.push_back({a, a + n + 2, a + n + 1});
        }
    }
}

void box(const Vec3f& lo,
         const Vec3f& hi,
         std::vector<Vec3f>& v,
         std::vector<std::array<int, 3>>& t) {
    const int base = int(v.size());
    for (int i = 0; i < 8; ++i) {
        v.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
    }
    const int q[5][4] = {{0, 2, 3, 1}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : q) {
        // Inward facing: the tank is seen from inside.
        t.push_back({base + f[0], base + f[2], base + f[1]});
        t.push_back({base + f[0], base + f[3], base + f[2]});
    }
}

/// The peer on the same machine at the same moment: bare Embree, the same camera rays (4 per
/// pixel, 4 x 4 pixel packets, tiles in parallel) and a shadow ray per hit toward the same
/// sun, without shading: the rate Embree itself reaches here. Returns rays per CPU second.
double bareEmbree(const Scene& scene, const Camera& cam, const Vec3f& sun, bool packets) {
    std::atomic<long long> rays{0};
    const int W = cam.width();
    const int H = cam.height();
    const int tiles = ((W + 15) / 16) * ((H + 15) / 16);
    const double c0 = cpuSeconds();
    const auto t0 = Clock::now();
    parallelForDynamic(
        0, tiles,
        [&](std::int64_t tile) {
            RTCIntersectContext ctx;
            rtcInitIntersectContext(&ctx);
            ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
            long long n = 0;
            const int tx = int(tile % ((W + 15) / 16)) * 16;
            const int ty = int(tile / ((W + 15) / 16)) * 16;
            for (int s = 0; s < 4; ++s) {
                const float dx = 0.25f + 0.5f * float(s % 2);
                const float dy = 0.25f + 0.5f * float(s / 2);
                for (int by = ty; by < std::min(H, ty + 16); by += 4) {
                    for (int bx = tx; bx < std::min(W, tx + 16); bx += 4) {
                        alignas(64) int valid[16];
                        alignas(64) RTCRayHit16 rh;
                        for (int i = 0; i < 16; ++i) {
                            const int px = bx + i % 4;
                            const int py = by + i / 4;
                            valid[i] = px < W && py < H ? -1 : 0;
                            Vec3f o;
                            Vec3f d;
                            cam.generateRay(float(px) + dx, float(py) + dy, o, d);
                            rh.ray.org_x[i] = o.x();
                            rh.ray.org_y[i] = o.y();
                            rh.ray.org_z[i] = o.z();
                            rh.ray.dir_x[i] = d.x();
                            rh.ray.dir_y[i] = d.y();
                            rh.ray.dir_z[i] = d.z();
                            rh.ray.tnear[i] = 0.0f;
                            rh.ray.tfar[i] = std::numeric_limits<float>::infinity();
                            rh.ray.mask[i] = 0xFFFFFFFFu;
                            rh.ray.time[i] = 0.0f;
                            rh.ray.id[i] = 0;
                            rh.ray.flags[i] = 0;
                            rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
                            rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
                        }
                        if (packets) {
                            rtcIntersect16(valid, scene.solidHandle(), &ctx, &rh);
                        } else {
                            for (int i = 0; i < 16; ++i) {
                                if (valid[i]) {
                                    RTCRayHit one;
                                    one.ray.org_x = rh.ray.org_x[i];
                                    one.ray.org_y = rh.ray.org_y[i];
                                    one.ray.org_z = rh.ray.org_z[i];
                                    one.ray.dir_x = rh.ray.dir_x[i];
                                    one.ray.dir_y = rh.ray.dir_y[i];
                                    one.ray.dir_z = rh.ray.dir_z[i];
                                    one.ray.tnear = 0.0f;
                                    one.ray.tfar = std::numeric_limits<float>::infinity();
                                    one.ray.mask = 0xFFFFFFFFu;
                                    one.ray.time = 0.0f;
                                    one.ray.id = 0;
                                    one.ray.flags = 0;
                                    one.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                                    one.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
                                    rtcIntersect1(scene.solidHandle(), &ctx, &one);
                                    rh.ray.tfar[i] = one.ray.tfar;
                                    rh.hit.geomID[i] = one.hit.geomID;
                                }
                            }
                        }
                        alignas(64) int svalid[16];
                        alignas(64) RTCRay16 sr;
                        for (int i = 0; i < 16; ++i) {
                            n += valid[i] ? 1 : 0;
                            svalid[i] =
                                valid[i] && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID ? -1 : 0;
                            const float t = svalid[i] ? 0.9999f * rh.ray.tfar[i] : 0.0f;
                            sr.org_x[i] = rh.ray.org_x[i] + t * rh.ray.dir_x[i];
                            sr.org_y[i] = rh.ray.org_y[i] + t * rh.ray.dir_y[i];
                            sr.org_z[i] = rh.ray.org_z[i] + t * rh.ray.dir_z[i];
                            sr.dir_x[i] = sun.x();
                            sr.dir_y[i] = sun.y();
                            sr.dir_z[i] = sun.z();
                            sr.tnear[i] = 0.0f;
                            sr.tfar[i] = std::numeric_limits<float>::infinity();
                            sr.mask[i] = 0xFFFFFFFFu;
                            sr.time[i] = 0.0f;
                            sr.id[i] = 0;
                            sr.flags[i] = 0;
                            n += svalid[i] ? 1 : 0;
                        }
                        if (packets) {
                            rtcOccluded16(svalid, scene.solidHandle(), &ctx, &sr);
                        } else {
                            for (int i = 0; i < 16; ++i) {
                                if (svalid[i]) {
                                    RTCRay one;
                                    one.org_x = sr.org_x[i];
                                    one.org_y = sr.org_y[i];
                                    one.org_z = sr.org_z[i];
                                    one.dir_x = sun.x();
                                    one.dir_y = sun.y();
                                    one.dir_z = sun.z();
                                    one.tnear = 0.0f;
                                    one.tfar = std::numeric_limits<float>::infinity();
                                    one.mask = 0xFFFFFFFFu;
                                    one.time = 0.0f;
                                    one.id = 0;
                                    one.flags = 0;
                                    rtcOccluded1(scene.solidHandle(), &ctx, &one);
                                }
                            }
                        }
                    }
                }
            }
            rays += n;
        },
        1);
    const double cpu = cpuSeconds() - c0;
    std::printf(
        "  bare Embree %-7s: %.3f s wall, %.3f s CPU; %lld rays; %.2f Mrays per CPU second\n",
        packets ? "packets" : "single", since(t0), cpu, rays.load(),
        double(rays.load()) / cpu / 1e6);
    return double(rays.load()) / cpu;
}

/// The surface benchmarks' geometry: the 2.03M-triangle wave (with vertex normals) in the
/// open 4 x 3 x 1.5 m tank, and the 1280x720 camera that sees both.
struct SurfaceBenchScene {
    std::vector<Vec3f> v, n;
    std::vector<std::array<int, 3>> tris;
    std::vector<Vec3f> tv;
    std::vector<std::array<int, 3>> tt;
    Camera cam =
        Camera::perspective({{5.2f, -2.0f, 2.4f}, {1.8f, 1.5f, 0.2f}, {0, 0, 1}}, 45.0f, 1280, 720);

    SurfaceBenchScene() {
        waveSurface(1000, 1015, v, tris, n);
        box({-0.01f, -0.01f, -0.01f}, {4.01f, 3.01f, 1.5f}, tv, tt);
    }
};

void surfaceBench(const std::filesystem::path& out) {
    const SurfaceBenchScene sb;
    const auto& [v, n, tris, tv, tt, cam] = sb;
    std::printf("surface: %zu triangles (+%zu tank), 1280x720, 4 samples, %d threads\n",
                tris.size(), tt.size(), threadCount());
    for (auto q : {Scene::BuildQuality::low, Scene::BuildQuality::medium}) {
        Scene scene(q);
        scene.addMesh(v, tris, n, scene.addMaterial(Material::diffuse({0.3f, 0.5f, 0.8f})));
        const auto t0 = Clock::now();
        const double c0 = cpuSeconds();
        scene.commit();
        std::printf("  BVH build (%s quality): %.3f s wall, %.3f s CPU\n",
                    q == Scene::BuildQuality::low ? "low" : "medium", since(t0), cpuSeconds() - c0);
    }
    for (const char* material : {"diffuse", "water"}) {
        Scene scene;
        const bool water = std::string(material) == "water";
        scene.addMesh(v, tris, n,
                      scene.addMaterial(water ? Material::water(1.333f, {1.2f, 0.35f, 0.25f})
                                              : Material::diffuse({0.3f, 0.5f, 0.8f})));
        // The tank's faces point inward: culling their back faces opens the near walls.
        scene.addMesh(tv, tt, {}, scene.addMaterial(Material::diffuse({0.7f, 0.7f, 0.7f})),
                      Scene::Culling::back);
        const auto tb = Clock::now();
        scene.commit();
        const double bvh = since(tb);
        Environment env;
        if (!water) {
            // Only the wave: the tank's culling filter is ours, not Embree's.
            Scene bare;
            bare.addMesh(v, tris, n, bare.addMaterial(Material::diffuse({0.3f, 0.5f, 0.8f})));
            bare.commit();
            bareEmbree(bare, cam, env.sunDirection(), true);
            bareEmbree(bare, cam, env.sunDirection(), false);
        }
        for (bool packets : {true, false}) {
            RenderOptions o;
            o.samples = 4;
            o.packets = packets;
            Renderer r(scene, env, o);
            r.render(Camera::perspective({{5.2f, -2.0f, 2.4f}, {1.8f, 1.5f, 0.2f}, {0, 0, 1}},
                                         45.0f, 64, 36));
            const double c0 = cpuSeconds();
            const RenderOutput res = r.render(cam);
            const double cpu = cpuSeconds() - c0;
            const double rays =
                double(res.stats.cameraRays + res.stats.shadowRays + res.stats.secondaryRays);
            std::printf(
                "  %-7s %-7s: %.3f s wall, %.3f s CPU; %lld camera + %lld shadow + %lld secondary "
                "rays; "
                "%.2f Mrays/s wall, %.2f Mrays per CPU second (BVH %.3f s)\n",
                material, packets ? "packets" : "single", res.stats.seconds, cpu,
                (long long)res.stats.cameraRays, (long long)res.stats.shadowRays,
                (long long)res.stats.secondaryRays, rays / res.stats.seconds / 1e6,
                rays / cpu / 1e6, bvh);
            if (packets) {
                res.image.writePng(out / (std::string("surface_") + material + ".png"));
            }
        }
    }
}

/// The water rate against bare Embree packets, back to back in rounds: on a shared machine
/// each round's pair sees about the same load, and the best of each over the rounds is the
/// least disturbed figure.
void waterRatio(int rounds) {
    const SurfaceBenchScene sb;
    const auto& [v, n, tris, tv, tt, cam] = sb;
    Scene bare;
    bare.addMesh(v, tris, n, bare.addMaterial(Material::diffuse({0.3f, 0.5f, 0.8f})));
    bare.commit();
    Scene scene;
    scene.addMesh(v, tris, n, scene.addMaterial(Material::water(1.333f, {1.2f, 0.35f, 0.25f})));
    scene.addMesh(tv, tt, {}, scene.addMaterial(Material::diffuse({0.7f, 0.7f, 0.7f})),
                  Scene::Culling::back);
    scene.commit();
    const Environment env;
    RenderOptions o;
    o.samples = 4;
    const Renderer r(scene, env, o);
    double bestBare = 0.0;
    double bestWater = 0.0;
    for (int round = 0; round < rounds; ++round) {
        bestBare = std::max(bestBare, bareEmbree(bare, cam, env.sunDirection(), true));
        const double c0 = cpuSeconds();
        const RenderOutput res = r.render(cam);
        const double cpu = cpuSeconds() - c0;
        const double rays =
            double(res.stats.cameraRays + res.stats.shadowRays + res.stats.secondaryRays);
        std::printf("  water packets: %.3f s CPU; %.0f rays; %.2f Mrays per CPU second\n", cpu,
                    rays, rays / cpu / 1e6);
        bestWater = std::max(bestWater, rays / cpu);
    }
    std::printf("water: best %.2f Mrays per CPU second, bare Embree packets best %.2f: %.2fx\n",
                bestWater / 1e6, bestBare / 1e6, bestBare / bestWater);
}

std::vector<float> cloud(int N);

/// The volume of the dam-break-sized frame alone (writeCase's 200^3 cloud, its coefficients,
/// the default sun and sky, the frame's camera, 1280x720, 4 samples): the shadow cache and the
/// integration, in rounds; the best of each is the least disturbed by other processes.
void frameVolume(int rounds) {
    const int N = 200;
    const auto volume =
        DensityVolume::fromDense(Vec3f(0.5f, 0.5f, 0.4f), 0.01f, {N, N, N}, cloud(N));
    VolumeSettings s;
    s.absorption = Vec3f::Ones();
    s.scattering = Vec3f::Constant(4.0f);
    const Environment env;
    Scene scene;
    scene.commit();
    RenderOptions o;
    o.samples = 4;
    Renderer r(scene, env, o);
    r.setVolume(volume.get());
    const Camera cam =
        Camera::perspective({{5.2f, -2.0f, 2.4f}, {1.8f, 1.5f, 0.2f}, {0, 0, 1}}, 45.0f, 1280, 720);
    double bestPrepare = 1e30;
    double bestRender = 1e30;
    long long samples = 0;
    for (int round = 0; round < rounds; ++round) {
        const double c0 = cpuSeconds();
        volume->prepare(s, env);
        const double c1 = cpuSeconds();
        const RenderOutput res = r.render(cam);
        const double c2 = cpuSeconds();
        samples = res.stats.volumeSamples;
        std::printf(
            "  frame volume: prepare %.3f s CPU, render %.3f s CPU (%.3f s wall), %lld samples\n",
            c1 - c0, c2 - c1, res.stats.seconds, samples);
        bestPrepare = std::min(bestPrepare, c1 - c0);
        bestRender = std::min(bestRender, c2 - c1);
        if (round == 0) {
            res.image.writePng("frameVolume.png");
        }
    }
    std::printf(
        "frame volume: best prepare %.3f s CPU, best render %.3f s CPU, %lld samples, %.1f ns per "
        "sample\n",
        bestPrepare, bestRender, samples, 1e9 * bestRender / double(std::max(1LL, samples)));
}

void volumeBench(const std::filesystem::path& out) {
    // A 200^3 cloud: a smooth blob with ripples, density in [0, 1].
    const int N = 200;
    const float h = 0.01f;
    std::vector<float> d(std::size_t(N) * N * N);
    parallelFor(0, N, [&](std::int64_t k) {
        for (int j = 0; j < N; ++j) {
            for (int i = 0; i < N; ++i) {
                const Vec3f p =
                    (Vec3f(float(i), float(j), float(k)) - Vec3f::Constant(N / 2.0f)) / (N / 2.0f);
                const float r = p.norm() + 0.08f * std::sin(9.0f * p.x()) * std::sin(7.0f * p.y()) *
                                               std::sin(8.0f * p.z());
                d[std::size_t(i) + std::size_t(N) * (j + std::size_t(N) * k)] =
                    std::clamp(1.6f * (0.9f - r), 0.0f, 1.0f);
            }
        }
    });
    auto volume = DensityVolume::fromDense(Vec3f::Zero(), h, {N, N, N}, d);
    volume->write(out / "bench.vdb");
    std::printf("volume: %d^3 grid, %zu active voxels, written to %s\n", N,
                volume->activeVoxelCount(), (out / "bench.vdb").c_str());
    // vdb_render's defaults, converted from per-voxel to per-metre coefficients.
    VolumeSettings s;
    s.absorption = Vec3f::Constant(0.1f / h);
    s.scattering = Vec3f::Constant(1.5f / h);
    s.stepSize = h;  // one voxel, vdb_render's -step 1
    // vdb_render stops a ray when |T|^2 < cutoff (0.005): for a grey medium, T < sqrt(0.005 / 3).
    s.cutoff = std::sqrt(0.005f / 3.0f);
    Environment::Sun sun;
    sun.direction = {0.3f, 0.3f, 0.0f};
    sun.colour = {0.7f, 0.7f, 0.7f};
    sun.intensity = 4.0f * 3.14159265f;
    Environment::Sky sky;
    sky.zenith = sky.horizon = sky.ground = Vec3f::Zero();
    Environment::Background bg;
    bg.type = Environment::Background::Type::uniform;
    bg.top = Vec3f::Zero();
    const Environment env(sky, sun, bg);
    Scene scene;
    scene.commit();
    // The camera vdb_render gets from: -translate 1,1,4.5 -lookat 1,1,1 -up 0,1,0 -fov 44.8
    // (horizontal field of view); ours takes the vertical one.
    const float hfov = 44.8f * 3.14159265f / 180.0f;
    const float vfov =
        2.0f * std::atan(std::tan(0.5f * hfov) * 720.0f / 1280.0f) * 180.0f / 3.14159265f;
    const Camera cam =
        Camera::perspective({{1.0f, 1.0f, 4.5f}, {1.0f, 1.0f, 1.0f}, {0, 1, 0}}, vfov, 1280, 720);
    for (int run = 0; run < 3; ++run) {
        // Equal steps (vdb_render's comparison), without shadows, and with lengthened steps
        // where the medium is thin (the default).
        const bool shadows = run != 1;
        s.shadows = shadows;
        s.maxStepFactor = run == 2 ? VolumeSettings().maxStepFactor : 1;
        const double cp = cpuSeconds();
        volume->prepare(s, env);
        if (shadows) {
            std::printf("  shadow cache: %.3f s wall, %.3f s CPU\n", volume->prepareSeconds(),
                        cpuSeconds() - cp);
        }
        RenderOptions o;
        o.samples = 1;
        Renderer r(scene, env, o);
        r.setVolume(volume.get());
        const double c0 = cpuSeconds();
        const RenderOutput res = r.render(cam);
        const double cpu = cpuSeconds() - c0;
        std::printf(
            "  1 sample/pixel, step 1 voxel%s, shadows %s: prepare %.3f s, render %.3f s wall "
            "(%.3f s CPU), %lld samples, %.1f ns of CPU per sample\n",
            run == 2 ? " (up to 4 where thin)" : "", shadows ? "cached" : "off  ",
            volume->prepareSeconds(), res.stats.seconds, cpu, (long long)res.stats.volumeSamples,
            1e9 * cpu / double(res.stats.volumeSamples));
        if (run != 1) {
            res.image.writePng(out / (run == 0 ? "volume.png" : "volumeAdaptive.png"),
                               {0.0f, 1.0f});
        }
    }
}

/// Reads the 2.03M-triangle wave surface (as sphSurface writes it: binary PLY with normals)
/// with the direct reader and through assimp (TriangleMesh::load).
void plyBench(const std::filesystem::path& out) {
    geometry::TriangleMesh surface;
    waveSurface(1000, 1015, surface.vertices, surface.triangles, surface.normals);
    const auto file = out / "fluid.ply";
    surface.save(file);
    std::printf("PLY read, %zu triangles, %.1f MB:\n", surface.triangleCount(),
                double(std::filesystem::file_size(file)) / 1e6);
    for (int run = 0; run < 2; ++run) {
        auto t0 = Clock::now();
        double c0 = cpuSeconds();
        const geometry::TriangleMesh direct = geometry::PlyReader::read(file);
        std::printf("  PlyReader       %.3f s wall  %.3f s CPU  (%zu triangles)\n", since(t0),
                    cpuSeconds() - c0, direct.triangleCount());
        if (run == 0) {
            t0 = Clock::now();
            c0 = cpuSeconds();
            const geometry::TriangleMesh viaAssimp = geometry::TriangleMesh::load(file);
            std::printf("  assimp          %.3f s wall  %.3f s CPU  (%zu triangles)\n", since(t0),
                        cpuSeconds() - c0, viaAssimp.triangleCount());
        }
    }
}

/// The 200^3 cloud of volumeBench.
std::vector<float> cloud(int N) {
    std::vector<float> d(std::size_t(N) * N * N);
    parallelFor(0, N, [&](std::int64_t k) {
        for (int j = 0; j < N; ++j) {
            for (int i = 0; i < N; ++i) {
                const Vec3f p =
                    (Vec3f(float(i), float(j), float(k)) - Vec3f::Constant(N / 2.0f)) / (N / 2.0f);
                const float r = p.norm() + 0.08f * std::sin(9.0f * p.x()) * std::sin(7.0f * p.y()) *
                                               std::sin(8.0f * p.z());
                d[std::size_t(i) + std::size_t(N) * (j + std::size_t(N) * k)] =
                    std::clamp(1.6f * (0.9f - r), 0.0f, 1.0f);
            }
        }
    });
    return d;
}

void writeCase(const std::filesystem::path& root) {
    for (const char* dir : {"0.04/surface", "0.04/whitewater", "constant/geometry", "system"}) {
        std::filesystem::create_directories(root / dir);
    }
    geometry::TriangleMesh surface;
    waveSurface(1000, 1015, surface.vertices, surface.triangles, surface.normals);
    surface.save(root / "0.04/surface/fluid.ply");
    geometry::TriangleMesh tank;
    box({-0.01f, -0.01f, -0.01f}, {4.01f, 3.01f, 1.5f}, tank.vertices, tank.triangles);
    tank.save(root / "constant/geometry/tank.obj");
    // A spray cloud above the wave: the density grid spans x 0.5..2.5, y 0.5..2.5, z 0.4..1.2.
    const int N = 200;
    const std::vector<float> d = cloud(N);
    DensityVolume::fromDense(Vec3f(0.5f, 0.5f, 0.4f), 0.01f, {N, N, N}, d)
        ->write(root / "0.04/surface/density.vdb");
    std::vector<Vec3f> foam;
    std::vector<std::int32_t> type;
    for (int i = 0; i < 20000; ++i) {
        const float u = float((i * 7919) % 10007) / 10007.0f;
        const float w = float((i * 104729) % 10009) / 10009.0f;
        foam.emplace_back(0.2f + 3.6f * u, 0.2f + 2.6f * w,
                          0.6f + 0.25f * std::sin(11.0f * u + 5.0f * w));
        type.push_back(i % 3);
    }
    writeField(root / "0.04/whitewater/positions", Field::vectors("positions", foam));
    writeField(root / "0.04/whitewater/type", Field::labels("type", type));
    std::filesystem::create_directories(root / "constant");
    FILE* f = std::fopen((root / "constant/particleProperties").c_str(), "w");
    std::fputs(
        "FoamFile { version 2.0; format ascii; class dictionary; object particleProperties; }\n"
        "particleSpacing 0.02;\n",
        f);
    std::fclose(f);
    std::filesystem::create_directories(root / "system");
    f = std::fopen((root / "system/renderDict").c_str(), "w");
    std::fputs(
        "FoamFile { version 2.0; format ascii; class dictionary; object renderDict; }\n"
        "samples 4;\nresolution (1280 720);\n"
        "geometry { culling back; }  // the tank faces point inward\n"
        "volume { absorption (1 1 1); scattering (4 4 4); }\n"
        "views\n{\n"
        "    front { camera { position (5.2 -2 2.4); lookAt (1.8 1.5 0.2); fov 45; }\n"
        "            draw (surface geometry whitewater); }\n"
        "    frontVolume { camera { position (5.2 -2 2.4); lookAt (1.8 1.5 0.2); fov 45; }\n"
        "            draw (surface geometry whitewater volume); }\n"
        "}\n",
        f);
    std::fclose(f);
    std::printf("wrote %s: sphRender -case %s\n", root.c_str(), root.c_str());
}

}  // namespace

/// Peak signal-to-noise ratio of two same-sized PNGs over their 8-bit RGB values (dB;
/// 10 log10(1 / MSE) with values in [0, 1]), with the mean and largest absolute difference:
/// how a speed change that may move pixels is checked against the image before it.
int comparePngs(const std::filesystem::path& a, const std::filesystem::path& b) {
    const Image x = Image::readPng(a);
    const Image y = Image::readPng(b);
    if (x.width() != y.width() || x.height() != y.height()) {
        std::printf("psnr: %s is %dx%d, %s is %dx%d\n", a.c_str(), x.width(), x.height(), b.c_str(),
                    y.width(), y.height());
        return 1;
    }
    double se = 0.0;
    double ae = 0.0;
    float worst = 0.0f;
    for (std::size_t i = 0; i < x.pixels().size(); ++i) {
        const Vec3f d = x.pixels()[i] - y.pixels()[i];
        se += double(d.squaredNorm());
        ae += double(d.cwiseAbs().sum());
        worst = std::max(worst, d.cwiseAbs().maxCoeff());
    }
    const double n = 3.0 * double(x.pixels().size());
    const double mse = se / n;
    std::printf("psnr: %.2f dB, mean |difference| %.5f (%.3f of 255), largest %.0f of 255\n",
                mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : INFINITY, ae / n, 255.0 * ae / n,
                255.0f * worst);
    return 0;
}

int main(int argc, char* argv[]) {
    const std::filesystem::path out = argc > 1 ? argv[1] : ".";
    std::filesystem::create_directories(out);
    const std::string only = argc > 2 ? argv[2] : "";
    // Reading the thread count first applies SPINDRIFT_THREADS before any parallel loop.
    std::printf("threads: %d\n", threadCount());
    if (only == "psnr" && argc > 4) {
        return comparePngs(argv[3], argv[4]);
    }
    if (only == "case") {
        writeCase(out / "damBreakFrame");
        return 0;
    }
    if (only == "frameVolume") {
        frameVolume(argc > 3 ? std::max(1, std::atoi(argv[3])) : 3);
        return 0;
    }
    if (only == "water") {
        waterRatio(argc > 3 ? std::max(1, std::atoi(argv[3])) : 5);
        return 0;
    }
    if (only.empty() || only == "surface") {
        surfaceBench(out);
    }
    if (only.empty() || only == "volume") {
        volumeBench(out);
    }
    if (only.empty() || only == "ply") {
        plyBench(out);
    }
}
