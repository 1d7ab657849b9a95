#pragma once

#include "render/Camera.h"
#include "render/Environment.h"
#include "render/Image.h"
#include "render/Material.h"

#include <cstdint>
#include <vector>

namespace spindrift::render {

class DensityVolume;
class LevelSetSurface;
class Scene;

/// Sampling and recursion settings of a Renderer.
struct RenderOptions {
    int samples = 4;      ///< per pixel, stratified over the pixel
    bool jitter = true;   ///< false: every sample through the pixel centre (exact tests)
    int maxBounces = 4;   ///< reflection/refraction depth below a camera ray
    int tileSize = 16;    ///< pixels per tile side; tiles are the unit of parallel work
    bool packets = true;  ///< camera and shadow rays as 16-ray packets (rtcIntersect16)
    /// A reflection or refraction branch whose share of the pixel (Fresnel weights times the
    /// Beer-Lambert transmittance along the path) falls below this takes the sky's radiance
    /// instead of a traced ray: its error is at most minWeight times the radiance difference.
    float minWeight = 0.05f;
    std::uint32_t seed = 1;  ///< sample pattern; vary per frame for independent noise
};

/// Counters and times of one render (seconds of wall clock; volume and level-set times are
/// summed over threads, then divided by the thread count, so stages add up).
struct RenderStats {
    std::int64_t cameraRays = 0;
    std::int64_t secondaryRays = 0;
    std::int64_t shadowRays = 0;
    std::int64_t volumeSamples = 0;
    double seconds = 0.0;          ///< whole render
    double volumeSeconds = 0.0;    ///< integrating the density volume
    double levelSetSeconds = 0.0;  ///< sphere tracing the level set
};

/// What a render produces: the linear image with coverage (alpha), and per pixel what the
/// first sample's camera ray hit, for tests and compositing.
struct RenderOutput {
    Image image;
    std::vector<float> depth;           ///< #pixels: distance to the first hit (m), +inf: none
    std::vector<std::uint32_t> geomId;  ///< #pixels: Embree geometry id, or the ids below
    std::vector<std::uint32_t> primId;  ///< #pixels: triangle or point index
    RenderStats stats;
};

/// A Whitted-style ray tracer (Whitted 1980) over an Embree scene, an optional level set and an
/// optional density volume: the renderer behind sphRender.
///
/// Each pixel averages `samples` stratified camera rays (one per cell of a sqrt(n) x sqrt(n)
/// grid, or an n-rooks pattern when n is not square, jittered within the cell). Camera rays go
/// out in 16-ray packets (4 x 4 pixels, `rtcIntersect16` with a valid mask for tile edges),
/// and the sun's shadow rays of a packet's hits go out as a packet too (`rtcOccluded16`);
/// reflection and refraction rays, incoherent after one bounce, are traced one by one. Water
/// (Material::Type::water) splits into a reflected and a refracted ray weighted by Fresnel,
/// attenuated by Beer-Lambert absorption inside; a branch whose weight (Fresnel factors and
/// absorption along the path) drops below `minWeight`, or past `maxBounces`, returns the sky
/// instead. The volume is integrated along camera rays up
/// to the first surface and composited in front of it (L = L_volume + T_volume L_surface), and
/// surface shading is skipped where the volume is opaque. Tiles are rendered in parallel
/// (parallelForDynamic).
class Renderer {
public:
    /// geomId of a level-set hit, and of no hit.
    static constexpr std::uint32_t levelSetId = 0xFFFFFFFEu;
    static constexpr std::uint32_t noHitId = 0xFFFFFFFFu;

    Renderer(const Scene& scene, const Environment& environment, const RenderOptions& options);

    /// Draws `volume` (already `prepare`d for this environment); nullptr: none.
    void setVolume(const DensityVolume* volume) { volume_ = volume; }
    /// Draws `levelSet` with the scene's material `material`; nullptr: none.
    void setLevelSet(const LevelSetSurface* levelSet, int material);

    RenderOutput render(const Camera& camera) const;

    const RenderOptions& options() const { return options_; }

private:
    struct Hit;
    struct Context;
    struct Tile;
    struct Packet;
    bool intersect(const Vec3f& org, const Vec3f& dir, float tMax, Hit& h, Context& c) const;
    bool traceLevelSet(const Vec3f& org, const Vec3f& dir, float tMax, Hit& h, Context& c) const;
    bool sunVisible(const Vec3f& p, const Vec3f& n, Context& c) const;
    Vec3f radiance(const Vec3f& org,
                   const Vec3f& dir,
                   int depth,
                   const Material* medium,
                   float weight,
                   Context& c) const;
    Vec3f shade(const Hit& h,
                const Vec3f& dir,
                int depth,
                const Material* medium,
                float weight,
                int sunVisibility,
                Context& c) const;
    /// Fills `h` from Embree's record `e` of a hit on the scene (PacketLane or SingleHit).
    template <class EmbreeHit>
    void fillHit(const Vec3f& org, const Vec3f& dir, const EmbreeHit& e, Hit& h) const;
    void renderTile(const Camera& camera, int tx, int ty, RenderOutput& out, Context& c) const;
    // renderTile's steps: a 4 x 4 block of pixels, and each sample of it as a Packet of camera
    // rays, from aiming them to adding their shaded radiance to the block's sums.
    void renderBlock(const Tile& tile, int bx, int by, RenderOutput& out, Context& c) const;
    void aimCameraRays(const Tile& tile, int s, Packet& p) const;
    void traceCameraRays(Packet& p, Context& c) const;
    void findHits(Packet& p, Context& c) const;
    void recordFirstHits(const Packet& p, int width, RenderOutput& out) const;
    void lookThroughVolume(Packet& p, Context& c) const;
    bool shadowRayOrigin(const Hit& h, const Vec3f& dir, Vec3f& origin, int& visibility) const;
    void traceShadowRays(Packet& p, Context& c) const;
    void shadePacket(const Packet& p, Vec3f* sum, float* alpha, Context& c) const;

    const Scene& scene_;
    const Environment& environment_;
    RenderOptions options_;
    const DensityVolume* volume_ = nullptr;
    const LevelSetSurface* levelSet_ = nullptr;
    int levelSetMaterial_ = 0;
    float epsilon_ = 1e-5f;
    std::vector<float> lobeCut_;  ///< per material: see lobeCutoff in Renderer.cpp
    float lobeCut(int material) const {
        return std::size_t(material) < lobeCut_.size() ? lobeCut_[std::size_t(material)] : -1.0f;
    }
};

}  // namespace spindrift::render
