#include "render/Renderer.h"

#include "core/Parallel.h"
#include "core/Stopwatch.h"
#include "render/DensityVolume.h"
#include "render/LevelSetSurface.h"
#include "render/OctahedralNormal.h"
#include "render/Scene.h"

#include <Eigen/Geometry>
#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <numeric>

namespace spindrift::render {

namespace {

constexpr float inf = std::numeric_limits<float>::infinity();
constexpr float invPi = std::numbers::inv_pi_v<float>;
constexpr int packetSide = 4;
constexpr int packetSize = packetSide * packetSide;

using Clock = std::chrono::steady_clock;

/// PCG32 (O'Neill 2014): small, fast, statistically good; one per pixel sample.
class Rng {
public:
    Rng() = default;
    Rng(std::uint64_t seed, std::uint64_t stream) {
        inc_ = (stream << 1u) | 1u;
        next();
        state_ += seed;
        next();
    }
    std::uint32_t next() {
        const std::uint64_t old = state_;
        state_ = old * 6364136223846793005ULL + inc_;
        const auto xorshifted = std::uint32_t(((old >> 18u) ^ old) >> 27u);
        const auto rot = std::uint32_t(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    }
    /// Uniform in [0, 1).
    float uniform() { return float(next() >> 8) * 0x1p-24f; }

private:
    std::uint64_t state_ = 0;
    std::uint64_t inc_ = 1;
};

/// Fresnel reflectance of a smooth dielectric for unpolarised light; `eta` = n_t / n_i and
/// cosI > 0 on the incident side (pbrt-v4 FrDielectric).
float fresnelDielectric(float cosI, float eta, float& cosT) {
    const float sin2T = (1.0f - cosI * cosI) / (eta * eta);
    if (sin2T >= 1.0f) {
        cosT = 0.0f;
        return 1.0f;  // total internal reflection
    }
    cosT = std::sqrt(1.0f - sin2T);
    const float rParl = (eta * cosI - cosT) / (eta * cosI + cosT);
    const float rPerp = (cosI - eta * cosT) / (cosI + eta * cosT);
    return 0.5f * (rParl * rParl + rPerp * rPerp);
}

/// Schlick's approximation (Schlick 1994, eq. 24).
float fresnelSchlick(float f0, float cosI) {
    const float m = 1.0f - std::clamp(cosI, 0.0f, 1.0f);
    const float m2 = m * m;
    return f0 + (1.0f - f0) * m2 * m2 * m;
}

/// Normalised Blinn-Phong lobe (s + 8) / (8 pi) cos^s of the half vector between the sun `l`
/// and the view (Akenine-Moeller et al., RTR 4, 9.8).
float blinnPhong(const Vec3f& nf, const Vec3f& l, const Vec3f& dir, float shininess) {
    const Vec3f hv = (l - dir).normalized();
    const float cosH = std::max(0.0f, nf.dot(hv));
    return (shininess + 8.0f) / (8.0f * std::numbers::pi_v<float>)*std::pow(cosH, shininess);
}

/// Water's sun highlight is dropped, with its shadow ray, where the lobe is below this: times
/// water's Fresnel factor (about 0.02) it is under 1e-5 of the sun's irradiance, far below one
/// step of an 8-bit image over the water's own radiance. The lobe of water (shininess 800) is
/// that small once the half vector is 10 degrees off the normal, so most water hits need no
/// shadow ray at all.
constexpr float minLobe = 5e-4f;

Vec3f expNeg(const Vec3f& sigma, float d) {
    return Vec3f(std::exp(-sigma.x() * d), std::exp(-sigma.y() * d), std::exp(-sigma.z() * d));
}

/// Where the samples of a pixel go: a jittered sqrt(n) x sqrt(n) grid when n is a square, else
/// n-rooks (Shirley 1991) with row s in column (s * k) mod n, k coprime to n (a fixed
/// Latin-square shuffle); both stratified in x and in y. Set up once per tile, not per ray.
struct SamplePattern {
    int n = 1;
    int side = 0;  ///< grid side, 0: n-rooks
    int k = 1;
    explicit SamplePattern(int count) : n(count) {
        const int m = int(std::lround(std::sqrt(float(n))));
        if (m * m == n) {
            side = m;
            return;
        }
        k = std::max(1, int(std::lround(0.618f * float(n))));
        while (std::gcd(k, n) != 1) {
            ++k;
        }
    }
    /// Position of sample s inside the unit pixel.
    void position(int s, Rng& rng, bool jitter, float& dx, float& dy) const {
        if (!jitter) {
            dx = dy = 0.5f;
        } else if (side > 0) {
            dx = (float(s % side) + rng.uniform()) / float(side);
            dy = (float(s / side) + rng.uniform()) / float(side);
        } else {
            dx = (float((s * k) % n) + rng.uniform()) / float(n);
            dy = (float(s) + rng.uniform()) / float(n);
        }
    }
};

/// The cosine of the half vector below which a normalised Blinn-Phong lobe of exponent s is
/// under minLobe: (s + 8) / (8 pi) c^s <= minLobe once s ln c <= ln(8 pi minLobe / (s + 8)),
/// and ln c <= c - 1, so every c <= 1 + ln(8 pi minLobe / (s + 8)) / s qualifies. Skips the
/// power for most water hits (c < 0.986 for water's s = 800).
float lobeCutoff(float shininess) {
    if (shininess <= 0.0f) {
        return -1.0f;
    }
    const float c = 8.0f * std::numbers::pi_v<float> * minLobe / (shininess + 8.0f);
    return c >= 1.0f ? -1.0f : 1.0f + std::log(c) / shininess;
}

/// blinnPhong, or 0 where it is known to be below minLobe (cosH <= cutoff).
float waterLobe(const Vec3f& nf, const Vec3f& l, const Vec3f& dir, float shininess, float cutoff) {
    const Vec3f hv = (l - dir).normalized();
    const float cosH = std::max(0.0f, nf.dot(hv));
    if (cosH <= cutoff) {
        return 0.0f;
    }
    return (shininess + 8.0f) / (8.0f * std::numbers::pi_v<float>)*std::pow(cosH, shininess);
}

/// A single ray from `org` along `dir` up to `tMax` for the geometries of `mask`.
RTCRay singleRay(const Vec3f& org, const Vec3f& dir, float tMax, unsigned mask) {
    RTCRay r;
    r.org_x = org.x();
    r.org_y = org.y();
    r.org_z = org.z();
    r.dir_x = dir.x();
    r.dir_y = dir.y();
    r.dir_z = dir.z();
    r.tnear = 0.0f;
    r.tfar = tMax;
    r.time = 0.0f;
    r.mask = mask;
    r.id = 0;
    r.flags = 0;
    return r;
}

/// singleRay for the visible scene, with an empty hit record for rtcIntersect1.
RTCRayHit singleRayHit(const Vec3f& org, const Vec3f& dir, float tMax) {
    RTCRayHit rh;
    rh.ray = singleRay(org, dir, tMax, Scene::visibleMask);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    return rh;
}

/// Lane `i` of a 16-ray packet: a ray for the geometries of `mask` up to `tMax` (-inf leaves the
/// lane inactive). Its origin and direction are the caller's to set.
void initLane(RTCRay16& r, int i, float tMax, unsigned mask) {
    r.tnear[i] = 0.0f;
    r.tfar[i] = tMax;
    r.mask[i] = mask;
    r.time[i] = 0.0f;
    r.id[i] = unsigned(i);
    r.flags[i] = 0;
}

/// Where Embree left one ray's hit, read in place by fillHit: lane `i` of a packet, or a single
/// ray's record. (Copying the fields into a struct or a Vec3f for the call stalled the loads on
/// the stores.)
struct PacketLane {
    const RTCRayHit16& rh;
    int i;
    float t() const { return rh.ray.tfar[i]; }
    unsigned geom() const { return rh.hit.geomID[i]; }
    unsigned prim() const { return rh.hit.primID[i]; }
    float u() const { return rh.hit.u[i]; }
    float v() const { return rh.hit.v[i]; }
    float ngx() const { return rh.hit.Ng_x[i]; }
    float ngy() const { return rh.hit.Ng_y[i]; }
    float ngz() const { return rh.hit.Ng_z[i]; }
};
struct SingleHit {
    const RTCRayHit& rh;
    float t() const { return rh.ray.tfar; }
    unsigned geom() const { return rh.hit.geomID; }
    unsigned prim() const { return rh.hit.primID; }
    float u() const { return rh.hit.u; }
    float v() const { return rh.hit.v; }
    float ngx() const { return rh.hit.Ng_x; }
    float ngy() const { return rh.hit.Ng_y; }
    float ngz() const { return rh.hit.Ng_z; }
};

}  // namespace

/// What a ray hit. Left uninitialised on purpose (a packet holds 16 of them per sample):
/// fillHit and traceLevelSet set every field, and nothing reads a Hit that neither filled.
struct Renderer::Hit {
    float t;
    unsigned geom;
    unsigned prim;
    Vec3f p;
    Vec3f n;   ///< shading normal, outward
    Vec3f ng;  ///< geometric normal, outward
    int material;
    Vec3f albedo;
};

/// Per-thread state: Embree contexts and counters. Camera rays of a 4 x 4 block and their
/// shadow rays are coherent, which Embree's packet traversal exploits when told so.
struct Renderer::Context {
    RTCIntersectContext embree;
    RTCIntersectContext coherent;
    RenderStats stats;
    Context() {
        rtcInitIntersectContext(&embree);
        rtcInitIntersectContext(&coherent);
        coherent.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    }
};

Renderer::Renderer(const Scene& scene, const Environment& environment, const RenderOptions& options)
    : scene_(scene), environment_(environment), options_(options) {
    options_.samples = std::max(1, options_.samples);
    options_.maxBounces = std::max(0, options_.maxBounces);
    options_.tileSize = std::max(packetSide, options_.tileSize / packetSide * packetSide);
    for (std::size_t m = 0; m < scene_.materialCount(); ++m) {
        lobeCut_.push_back(lobeCutoff(scene_.material(int(m)).shininess));
    }
    const auto& b = scene_.bounds();
    if (!b.empty()) {
        epsilon_ =
            std::max(1e-6f, 2e-5f * float((b.hi - b.lo).norm() + b.hi.cwiseAbs().maxCoeff()));
    }
}

void Renderer::setLevelSet(const LevelSetSurface* levelSet, int material) {
    levelSet_ = levelSet;
    levelSetMaterial_ = material;
    if (levelSet_) {
        // Secondary rays must start beyond the tracer's hit tolerance (0.01 voxel).
        epsilon_ = std::max(epsilon_, 0.05f * levelSet_->voxelSize());
    }
}

template <class EmbreeHit>
void Renderer::fillHit(const Vec3f& org, const Vec3f& dir, const EmbreeHit& e, Hit& h) const {
    const float t = e.t();
    const unsigned geom = e.geom();
    const unsigned prim = e.prim();
    h.t = t;
    h.geom = geom;
    h.prim = prim;
    h.p = org + t * dir;
    const Scene::Geometry& g = scene_.geometry(geom);
    h.material = g.material;
    const Material& m = scene_.material(g.material);
    h.albedo = g.colours.empty() ? m.colour : g.colours[prim];
    switch (g.kind) {
        case Scene::Kind::mesh: {
            // Embree's Ng is (v1 - v0) x (v2 - v0): no vertex needs to be read.
            const Vec3f ng(e.ngx(), e.ngy(), e.ngz());
            const float len = ng.norm();
            h.ng = len > 0.0f ? Vec3f(ng / len) : Vec3f(-dir);
            h.n = h.ng;
            if (!g.cornerNormals.empty()) {
                // Embree's barycentrics: p = (1 - u - v) v0 + u v1 + v v2.
                const std::uint32_t* c = g.cornerNormals.data() + 3 * std::size_t(prim);
                const float u = e.u();
                const float v = e.v();
                const Vec3f n = (1.0f - u - v) * OctahedralNormal::decode(c[0]) +
                                u * OctahedralNormal::decode(c[1]) +
                                v * OctahedralNormal::decode(c[2]);
                const float nl = n.norm();
                if (nl > 0.0f) {
                    h.n = n / nl;
                }
            }
            break;
        }
        case Scene::Kind::spheres: {
            const Eigen::Map<const Vec3f> centre(g.vertices + 4 * std::size_t(prim));
            const Vec3f d = h.p - centre;
            const float len = d.norm();
            h.ng = len > 0.0f ? Vec3f(d / len) : Vec3f(-dir);
            h.n = h.ng;
            break;
        }
        case Scene::Kind::discs:
            h.ng = -dir;
            h.n = h.ng;
            break;
    }
}

bool Renderer::intersect(const Vec3f& org, const Vec3f& dir, float tMax, Hit& h, Context& c) const {
    RTCRayHit rh = singleRayHit(org, dir, tMax);
    scene_.intersect(&c.embree, rh);
    ++c.stats.secondaryRays;
    bool hit = false;
    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
        fillHit(org, dir, SingleHit{rh}, h);
        hit = true;
    }
    if (levelSet_ && traceLevelSet(org, dir, hit ? h.t : tMax, h, c)) {
        hit = true;
    }
    return hit;
}

bool Renderer::traceLevelSet(
    const Vec3f& org, const Vec3f& dir, float tMax, Hit& h, Context& c) const {
    const auto t0 = Clock::now();
    float t = 0.0f;
    Vec3f n;
    const bool hit = levelSet_->intersect(org, dir, 0.0f, tMax, t, n);
    if (hit) {
        h.t = t;
        h.geom = levelSetId;
        h.prim = 0;
        h.p = org + t * dir;
        h.n = h.ng = n;
        h.material = levelSetMaterial_;
        h.albedo = scene_.material(levelSetMaterial_).colour;
    }
    c.stats.levelSetSeconds += secondsSince(t0);
    return hit;
}

bool Renderer::sunVisible(const Vec3f& p, const Vec3f& n, Context& c) const {
    if (!environment_.sun().shadows) {
        return true;
    }
    const Vec3f& l = environment_.sunDirection();
    RTCRay r = singleRay(p + epsilon_ * n, l, inf, Scene::shadowMask);
    scene_.occluded(&c.embree, r);
    ++c.stats.shadowRays;
    return r.tfar >= 0.0f;
}

Vec3f Renderer::radiance(const Vec3f& org,
                         const Vec3f& dir,
                         int depth,
                         const Material* medium,
                         float weight,
                         Context& c) const {
    Hit h;
    if (!intersect(org, dir, inf, h, c)) {
        return environment_.skyRadiance(dir);
    }
    if (!medium) {
        return shade(h, dir, depth, medium, weight, -1, c);
    }
    // The absorption up to this hit scales everything behind it: the branches below see it in
    // their weight, so deep paths through water stop once they can no longer show.
    const Vec3f transmittance = expNeg(medium->absorption, h.t);
    return shade(h, dir, depth, medium, weight * transmittance.maxCoeff(), -1, c)
        .cwiseProduct(transmittance);
}

Vec3f Renderer::shade(const Hit& h,
                      const Vec3f& dir,
                      int depth,
                      const Material* medium,
                      float weight,
                      int sunVisibility,
                      Context& c) const {
    const Material& m = scene_.material(h.material);
    const Vec3f& l = environment_.sunDirection();
    const bool canRecurse = depth < options_.maxBounces;
    const auto sunTerm = [&](const Vec3f& nf) -> Vec3f {
        const float cosL = nf.dot(l);
        if (cosL <= 0.0f) {
            return Vec3f::Zero();
        }
        Vec3f E = environment_.sunIrradiance() * cosL;
        if (volume_) {
            // Under an opaque volume the shadow ray cannot change the answer: skip it.
            E = E.cwiseProduct(volume_->sunTransmittance(h.p));
            if (E.maxCoeff() <= 0.0f) {
                return E;
            }
        }
        const bool visible = sunVisibility >= 0 ? sunVisibility == 1 : sunVisible(h.p, nf, c);
        return visible ? E : Vec3f(Vec3f::Zero());
    };
    const auto highlight = [&](float lobe, float f0, const Vec3f& Esun) {
        const Vec3f hv = (l - dir).normalized();
        return Vec3f(Esun * (fresnelSchlick(f0, hv.dot(l)) * lobe));
    };

    if (m.type != Material::Type::water) {
        const Vec3f nf = h.n.dot(dir) < 0.0f ? h.n : Vec3f(-h.n);
        const Vec3f Esun = sunTerm(nf);
        Vec3f L = h.albedo.cwiseProduct(Esun + environment_.skyIrradiance(nf)) * invPi;
        if (m.type == Material::Type::glossy) {
            const float cosO = -dir.dot(nf);
            const float F = fresnelSchlick(m.specular, cosO);
            const Vec3f r = dir + 2.0f * cosO * nf;
            const Vec3f Lr =
                canRecurse && weight * F > options_.minWeight
                    ? radiance(h.p + epsilon_ * nf, r, depth + 1, medium, weight * F, c)
                    : environment_.skyRadiance(r);
            L = (1.0f - F) * L + F * Lr +
                highlight(blinnPhong(nf, l, dir, m.shininess), m.specular, Esun);
        }
        return L;
    }

    // Water: which side the ray comes from is decided by the geometric normal; the shading
    // normal only bends the directions (and is replaced when it points the wrong way).
    const bool entering = h.ng.dot(dir) < 0.0f;
    Vec3f nf = entering ? h.n : Vec3f(-h.n);
    if (nf.dot(dir) >= 0.0f) {
        nf = entering ? h.ng : Vec3f(-h.ng);
    }
    const float eta = entering ? m.ior : 1.0f / m.ior;
    const float cosI = std::clamp(-dir.dot(nf), 0.0f, 1.0f);
    float cosT = 0.0f;
    const float F = fresnelDielectric(cosI, eta, cosT);
    const Vec3f r = dir + 2.0f * cosI * nf;
    const Material* outside = entering ? medium : nullptr;
    const Material* inside = &m;
    const Material* reflectedMedium = entering ? outside : inside;
    Vec3f L = Vec3f::Zero();
    if (F > 0.0f) {
        L += F * (canRecurse && weight * F > options_.minWeight
                      ? radiance(h.p + epsilon_ * nf, r, depth + 1, reflectedMedium, weight * F, c)
                      : environment_.skyRadiance(r));
    }
    if (F < 1.0f) {
        const Vec3f t = (dir / eta + (cosI / eta - cosT) * nf).normalized();
        const Material* refractedMedium = entering ? inside : outside;
        const float wt = weight * (1.0f - F);
        Vec3f Lt;
        if (canRecurse && wt > options_.minWeight) {
            Lt = radiance(h.p - epsilon_ * nf, t, depth + 1, refractedMedium, wt, c);
        } else {
            Lt = environment_.skyRadiance(t);
        }
        L += (1.0f - F) * Lt;
    }
    if (entering) {
        const float lobe = waterLobe(nf, l, dir, m.shininess, lobeCut(h.material));
        if (lobe > minLobe) {
            L += highlight(lobe, 0.02f, sunTerm(nf));
        }
    }
    return L;
}

/// The tile renderTile works on: pixels [x0, x1) x [y0, y1) of `camera`'s image, and the sample
/// pattern, set up once per tile rather than per ray.
struct Renderer::Tile {
    Tile(const Camera& c, int samples, int tx, int ty, int size)
        : camera(c)
        , pattern(samples)
        , x0(tx * size)
        , y0(ty * size)
        , x1(std::min(c.width(), x0 + size))
        , y1(std::min(c.height(), y0 + size)) {}

    const Camera& camera;
    SamplePattern pattern;
    int x0;
    int y0;
    int x1;
    int y1;
};

/// One sample of a 4 x 4 block of pixels (top-left pixel bx, by) on its way through
/// renderBlock: the camera rays, what they hit, the volume in front of the hits and the sun's
/// visibility there. A lane whose pixel lies outside the tile is invalid: it gets a finite ray
/// that is never traced, and nothing else reads it.
struct Renderer::Packet {
    Packet(int x, int y) : bx(x), by(y) {}
    int px(int i) const { return bx + i % packetSide; }
    int py(int i) const { return by + i / packetSide; }

    int bx;
    int by;
    alignas(64) int valid[packetSize];
    alignas(64) RTCRayHit16 rh;
    Vec3f org[packetSize];
    Vec3f dir[packetSize];
    float vrow[packetSize];  ///< the sample's image row fraction (0 top, 1 bottom)
    Rng rngs[packetSize];
    Hit hits[packetSize];
    bool hit[packetSize];
    Vec3f Lvol[packetSize];      ///< the volume's radiance in front of the hit (or to infinity)
    Vec3f Tvol[packetSize];      ///< and its transmittance
    bool shadeIt[packetSize];    ///< valid, and not behind an opaque volume
    int visibility[packetSize];  ///< the sun at the hit: 1 seen, 0 not, -1 unknown (shade asks)
};

void Renderer::renderTile(
    const Camera& camera, int tx, int ty, RenderOutput& out, Context& c) const {
    const Tile tile(camera, options_.samples, tx, ty, options_.tileSize);
    for (int by = tile.y0; by < tile.y1; by += packetSide) {
        for (int bx = tile.x0; bx < tile.x1; bx += packetSide) {
            renderBlock(tile, bx, by, out, c);
        }
    }
}

void Renderer::renderBlock(const Tile& tile, int bx, int by, RenderOutput& out, Context& c) const {
    const int n = options_.samples;
    Vec3f sum[packetSize];
    float alpha[packetSize];
    for (int i = 0; i < packetSize; ++i) {
        sum[i].setZero();
        alpha[i] = 0.0f;
    }
    for (int s = 0; s < n; ++s) {
        Packet p(bx, by);
        aimCameraRays(tile, s, p);
        traceCameraRays(p, c);
        findHits(p, c);
        if (s == 0) {
            recordFirstHits(p, tile.camera.width(), out);
        }
        lookThroughVolume(p, c);
        if (options_.packets && environment_.sun().shadows) {
            traceShadowRays(p, c);
        }
        shadePacket(p, sum, alpha, c);
    }
    const float invN = 1.0f / float(n);
    const int W = tile.camera.width();
    for (int i = 0; i < packetSize; ++i) {
        const int px = bx + i % packetSide;
        const int py = by + i / packetSide;
        if (px < tile.x1 && py < tile.y1) {
            out.image.at(px, py) = sum[i] * invN;
            out.image.alpha()[std::size_t(py) * W + px] = alpha[i] * invN;
        }
    }
}

void Renderer::aimCameraRays(const Tile& tile, int s, Packet& p) const {
    const int W = tile.camera.width();
    const int H = tile.camera.height();
    RTCRayHit16& rh = p.rh;
    alignas(64) float sx[packetSize];
    alignas(64) float sy[packetSize];
    for (int i = 0; i < packetSize; ++i) {
        const int px = p.px(i);
        const int py = p.py(i);
        p.valid[i] = px < tile.x1 && py < tile.y1 ? -1 : 0;
        initLane(rh.ray, i, p.valid[i] ? inf : -inf, Scene::visibleMask);
        rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
        float dx = 0.5f;
        float dy = 0.5f;
        if (p.valid[i]) {
            const std::uint64_t pixel = std::uint64_t(py) * std::uint64_t(W) + std::uint64_t(px);
            p.rngs[i] = Rng(pixel * 0x9E3779B97F4A7C15ULL + std::uint64_t(s), options_.seed);
            tile.pattern.position(s, p.rngs[i], options_.jitter, dx, dy);
        }
        // A lane outside the tile gets a ray too (a finite one, never traced).
        sx[i] = float(px) + dx;
        sy[i] = float(py) + dy;
        p.vrow[i] = sy[i] / float(H);
    }
    float* const origin[3] = {rh.ray.org_x, rh.ray.org_y, rh.ray.org_z};
    float* const direction[3] = {rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z};
    tile.camera.generateRays16(sx, sy, origin, direction);
    for (int i = 0; i < packetSize; ++i) {
        p.org[i] = Vec3f(rh.ray.org_x[i], rh.ray.org_y[i], rh.ray.org_z[i]);
        p.dir[i] = Vec3f(rh.ray.dir_x[i], rh.ray.dir_y[i], rh.ray.dir_z[i]);
    }
}

void Renderer::traceCameraRays(Packet& p, Context& c) const {
    if (options_.packets) {
        scene_.intersect16(p.valid, &c.coherent, p.rh);
        return;
    }
    // One by one (options.packets off, for comparison), into the packet's hit record.
    RTCRayHit16& rh = p.rh;
    for (int i = 0; i < packetSize; ++i) {
        if (!p.valid[i]) {
            continue;
        }
        RTCRayHit one = singleRayHit(p.org[i], p.dir[i], inf);
        scene_.intersect(&c.coherent, one);
        rh.ray.tfar[i] = one.ray.tfar;
        rh.hit.geomID[i] = one.hit.geomID;
        rh.hit.primID[i] = one.hit.primID;
        rh.hit.u[i] = one.hit.u;
        rh.hit.v[i] = one.hit.v;
        rh.hit.Ng_x[i] = one.hit.Ng_x;
        rh.hit.Ng_y[i] = one.hit.Ng_y;
        rh.hit.Ng_z[i] = one.hit.Ng_z;
    }
}

void Renderer::findHits(Packet& p, Context& c) const {
    const RTCRayHit16& rh = p.rh;
    // The packet's hit records (packed corner normals) are cold: ask for all of them at once,
    // so that their cache misses overlap instead of queueing.
    for (int i = 0; i < packetSize; ++i) {
        if (p.valid[i] && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID) {
            const Scene::Geometry& g = scene_.geometry(rh.hit.geomID[i]);
            if (!g.cornerNormals.empty()) {
                __builtin_prefetch(g.cornerNormals.data() + 3 * std::size_t(rh.hit.primID[i]));
            }
        }
    }
    for (int i = 0; i < packetSize; ++i) {
        p.hit[i] = false;
        p.shadeIt[i] = false;
        p.Lvol[i].setZero();
        p.Tvol[i].setOnes();
        p.visibility[i] = -1;
        if (!p.valid[i]) {
            continue;
        }
        ++c.stats.cameraRays;
        if (rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID) {
            fillHit(p.org[i], p.dir[i], PacketLane{rh, i}, p.hits[i]);
            p.hit[i] = true;
        }
        if (levelSet_ &&
            traceLevelSet(p.org[i], p.dir[i], p.hit[i] ? p.hits[i].t : inf, p.hits[i], c)) {
            p.hit[i] = true;
        }
    }
}

void Renderer::recordFirstHits(const Packet& p, int width, RenderOutput& out) const {
    for (int i = 0; i < packetSize; ++i) {
        if (!p.valid[i]) {
            continue;
        }
        const std::size_t q = std::size_t(p.py(i)) * width + p.px(i);
        out.depth[q] = p.hit[i] ? p.hits[i].t : inf;
        out.geomId[q] = p.hit[i] ? p.hits[i].geom : noHitId;
        out.primId[q] = p.hit[i] ? p.hits[i].prim : 0u;
    }
}

void Renderer::lookThroughVolume(Packet& p, Context& c) const {
    if (volume_) {
        // One clock pair per packet: a pair per ray cost 3% of the volume's time.
        const auto t0 = Clock::now();
        for (int i = 0; i < packetSize; ++i) {
            if (p.valid[i]) {
                volume_->integrate(p.org[i], p.dir[i], p.hit[i] ? p.hits[i].t : inf,
                                   p.rngs[i].uniform(), p.Lvol[i], p.Tvol[i],
                                   c.stats.volumeSamples);
            }
        }
        c.stats.volumeSeconds += secondsSince(t0);
    }
    for (int i = 0; i < packetSize; ++i) {
        // Behind an opaque volume the surface cannot be seen: skip its shading.
        p.shadeIt[i] = p.valid[i] && p.Tvol[i].maxCoeff() > 0.0f;
    }
}

/// Where the sun's shadow ray of camera hit `h` starts; false where none can change its shading,
/// with `visibility` set to 0 where no sunlight reaches it anyway (left as is where shade takes no
/// sun at all: water seen from inside).
bool Renderer::shadowRayOrigin(const Hit& h,
                               const Vec3f& dir,
                               Vec3f& origin,
                               int& visibility) const {
    const Vec3f& l = environment_.sunDirection();
    const Material& m = scene_.material(h.material);
    Vec3f nf;
    if (m.type == Material::Type::water) {
        if (h.ng.dot(dir) >= 0.0f) {
            return false;  // exiting water: no highlight, no shadow ray
        }
        nf = h.n.dot(dir) < 0.0f ? h.n : h.ng;
        if (waterLobe(nf, l, dir, m.shininess, lobeCut(h.material)) <= minLobe) {
            visibility = 0;  // no highlight to shadow
            return false;
        }
    } else {
        nf = h.n.dot(dir) < 0.0f ? h.n : Vec3f(-h.n);
    }
    if (nf.dot(l) <= 0.0f || (volume_ && volume_->sunTransmittance(h.p).maxCoeff() <= 0.0f)) {
        visibility = 0;  // faces away from the sun, or under opaque fog
        return false;
    }
    origin = h.p + epsilon_ * nf;
    return true;
}

void Renderer::traceShadowRays(Packet& p, Context& c) const {
    const Vec3f& l = environment_.sunDirection();
    alignas(64) int svalid[packetSize];
    alignas(64) RTCRay16 sr;
    bool any = false;
    for (int i = 0; i < packetSize; ++i) {
        svalid[i] = 0;
        initLane(sr, i, -inf, Scene::shadowMask);
        sr.org_x[i] = sr.org_y[i] = sr.org_z[i] = 0.0f;
        sr.dir_x[i] = l.x();
        sr.dir_y[i] = l.y();
        sr.dir_z[i] = l.z();
        Vec3f o;
        if (!p.hit[i] || !p.shadeIt[i] ||
            !shadowRayOrigin(p.hits[i], p.dir[i], o, p.visibility[i])) {
            continue;
        }
        sr.org_x[i] = o.x();
        sr.org_y[i] = o.y();
        sr.org_z[i] = o.z();
        sr.tfar[i] = inf;
        svalid[i] = -1;
        any = true;
    }
    if (!any) {
        return;
    }
    scene_.occluded16(svalid, &c.coherent, sr);
    for (int i = 0; i < packetSize; ++i) {
        if (svalid[i]) {
            ++c.stats.shadowRays;
            p.visibility[i] = sr.tfar[i] >= 0.0f ? 1 : 0;
        }
    }
}

void Renderer::shadePacket(const Packet& p, Vec3f* sum, float* alpha, Context& c) const {
    for (int i = 0; i < packetSize; ++i) {
        if (!p.valid[i]) {
            continue;
        }
        Vec3f L;
        float a = 1.0f;
        if (!p.shadeIt[i]) {
            L = p.Lvol[i];
        } else if (p.hit[i]) {
            L = p.Lvol[i] + p.Tvol[i].cwiseProduct(
                                shade(p.hits[i], p.dir[i], 0, nullptr, 1.0f, p.visibility[i], c));
        } else {
            L = p.Lvol[i] +
                p.Tvol[i].cwiseProduct(environment_.backgroundRadiance(p.dir[i], p.vrow[i]));
            a = 1.0f - p.Tvol[i].mean();
        }
        sum[i] += L;
        alpha[i] += a;
    }
}

RenderOutput Renderer::render(const Camera& camera) const {
    const auto t0 = Clock::now();
    RenderOutput out;
    const int W = camera.width();
    const int H = camera.height();
    out.image = Image(W, H);
    out.image.alpha().assign(std::size_t(W) * H, 0.0f);
    out.depth.assign(std::size_t(W) * H, inf);
    out.geomId.assign(std::size_t(W) * H, noHitId);
    out.primId.assign(std::size_t(W) * H, 0u);
    const int ts = options_.tileSize;
    const int ntx = (W + ts - 1) / ts;
    const int nty = (H + ts - 1) / ts;
    std::mutex statsMutex;
    parallelForDynamic(
        0, std::int64_t(ntx) * nty,
        [&](std::int64_t tile) {
            Context c;
            renderTile(camera, int(tile % ntx), int(tile / ntx), out, c);
            const std::lock_guard<std::mutex> lock(statsMutex);
            out.stats.cameraRays += c.stats.cameraRays;
            out.stats.secondaryRays += c.stats.secondaryRays;
            out.stats.shadowRays += c.stats.shadowRays;
            out.stats.volumeSamples += c.stats.volumeSamples;
            out.stats.volumeSeconds += c.stats.volumeSeconds;
            out.stats.levelSetSeconds += c.stats.levelSetSeconds;
        },
        1);
    const double threads = std::max(1, threadCount());
    out.stats.volumeSeconds /= threads;
    out.stats.levelSetSeconds /= threads;
    out.stats.seconds = secondsSince(t0);
    return out;
}

}  // namespace spindrift::render
