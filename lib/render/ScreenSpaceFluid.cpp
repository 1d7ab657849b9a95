#include "render/ScreenSpaceFluid.h"

#include "core/Parallel.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace spindrift::render {

namespace {

constexpr float inf = std::numeric_limits<float>::infinity();

}  // namespace

template <class PixelFn>
void ScreenSpaceFluid::forEachPixel(PixelFn&& f) const {
    parallelFor(0, height_, [&](std::int64_t yy) {
        const int y = int(yy);
        for (int x = 0; x < width_; ++x) {
            f(x, y, std::size_t(y) * width_ + x);
        }
    });
}

ScreenSpaceFluid::ScreenSpaceFluid(const Camera& camera, const ScreenSpaceSettings& settings)
    : camera_(camera)
    , settings_(settings)
    , width_(camera.width())
    , height_(camera.height())
    , depth_(std::size_t(width_) * height_, inf)
    , thickness_(std::size_t(width_) * height_, 0.0f) {}

void ScreenSpaceFluid::splat(std::span<const Vec3f> positions) {
    const std::size_t npix = depth_.size();
    const int threads = std::max(1, threadCount());
    // One depth and thickness buffer per thread, merged afterwards: no atomics per pixel.
    std::vector<std::vector<float>> depths(threads, std::vector<float>(npix, inf));
    std::vector<std::vector<float>> thick(threads, std::vector<float>(npix, 0.0f));
    const float r = settings_.radius;
    const std::int64_t n = std::int64_t(positions.size());
    const std::int64_t chunk = (n + threads - 1) / threads;
    parallelFor(0, threads, [&](std::int64_t t) {
        std::vector<float>& d = depths[t];
        std::vector<float>& th = thick[t];
        const std::int64_t end = std::min(n, (t + 1) * chunk);
        for (std::int64_t i = t * chunk; i < end; ++i) {
            float px = 0.0f;
            float py = 0.0f;
            float z = 0.0f;
            if (!camera_.project(positions[i], px, py, z) || z <= r) {
                continue;
            }
            const float ppm = camera_.pixelsPerMetre(z);
            const float rp = r * ppm;
            const int x0 = std::max(0, int(std::floor(px - rp)));
            const int x1 = std::min(width_ - 1, int(std::ceil(px + rp)));
            const int y0 = std::max(0, int(std::floor(py - rp)));
            const int y1 = std::min(height_ - 1, int(std::ceil(py + rp)));
            for (int y = y0; y <= y1; ++y) {
                const float dy = (float(y) + 0.5f - py) / ppm;
                for (int x = x0; x <= x1; ++x) {
                    const float dx = (float(x) + 0.5f - px) / ppm;
                    const float q = r * r - dx * dx - dy * dy;
                    if (q <= 0.0f) {
                        continue;
                    }
                    const float half = std::sqrt(q);
                    const std::size_t p = std::size_t(y) * width_ + x;
                    d[p] = std::min(d[p], z - half);
                    th[p] += 2.0f * half;
                }
            }
        }
    });
    parallelFor(0, std::int64_t(npix), [&](std::int64_t p) {
        float d = inf;
        float th = 0.0f;
        for (int t = 0; t < threads; ++t) {
            d = std::min(d, depths[t][p]);
            th += thick[t][p];
        }
        depth_[p] = d;
        thickness_[p] = th;
    });
}

void ScreenSpaceFluid::smooth() {
    if (depth_.empty() || settings_.smoothingIterations <= 0) {
        return;
    }
    if (settings_.smoothing == ScreenSpaceSettings::Smoothing::curvatureFlow) {
        smoothCurvatureFlow();
    } else {
        smoothBilateral();
    }
}

void ScreenSpaceFluid::smoothCurvatureFlow() {
    const std::size_t npix = depth_.size();
    const bool perspective = camera_.projection() == Camera::Projection::perspective;
    const float c = 1.0f / camera_.pixelsPerMetre(1.0f);
    const float c2 = c * c;
    // Explicit steps of the heat equation in pixels are stable for lambda <= 1/4.
    constexpr float lambda = 0.2f;
    const float jump = settings_.radius;
    std::vector<float> next(npix);
    const auto at = [&](int x, int y) { return depth_[std::size_t(y) * width_ + x]; };
    // Whether (x + dx, y + dy) is fluid on the same side of a silhouette as (x, y).
    const auto joined = [&](int x, int y, int dx, int dy) {
        const int nx = x + dx;
        const int ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) {
            return false;
        }
        const float zn = at(nx, ny);
        return std::isfinite(zn) && std::abs(zn - at(x, y)) <= jump;
    };
    // First and second derivatives along one axis, zero across a silhouette.
    const auto derivatives = [&](const std::vector<float>& f, int x, int y, int dx, int dy,
                                 float& first, float& second) {
        const std::size_t p = std::size_t(y) * width_ + x;
        const bool a = joined(x, y, dx, dy);
        const bool b = joined(x, y, -dx, -dy);
        const std::ptrdiff_t step = std::ptrdiff_t(dy) * width_ + dx;
        first = 0.0f;
        second = 0.0f;
        if (a && b) {
            first = 0.5f * (f[p + step] - f[p - step]);
            second = f[p + step] - 2.0f * f[p] + f[p - step];
        }
    };
    // D at a fluid pixel, from its own depth derivatives (computed where needed: one parallel
    // pass per step instead of two).
    const auto dAt = [&](int x, int y) {
        float zx = 0.0f, zxx = 0.0f, zy = 0.0f, zyy = 0.0f;
        derivatives(depth_, x, y, 1, 0, zx, zxx);
        derivatives(depth_, x, y, 0, 1, zy, zyy);
        const float w = perspective ? at(x, y) : 1.0f;
        return c2 * (zx * zx + zy * zy) + c2 * c2 * w * w;
    };
    // Central difference of D along one axis, zero across a silhouette (as the derivatives).
    const auto dDerivative = [&](int x, int y, int dx, int dy) {
        if (!joined(x, y, dx, dy) || !joined(x, y, -dx, -dy)) {
            return 0.0f;
        }
        return 0.5f * (dAt(x + dx, y + dy) - dAt(x - dx, y - dy));
    };
    for (int it = 0; it < settings_.smoothingIterations; ++it) {
        forEachPixel([&](int x, int y, std::size_t p) {
            const float z = depth_[p];
            if (!std::isfinite(z)) {
                next[p] = z;
                return;
            }
            float zx = 0.0f, zxx = 0.0f, zy = 0.0f, zyy = 0.0f;
            derivatives(depth_, x, y, 1, 0, zx, zxx);
            derivatives(depth_, x, y, 0, 1, zy, zyy);
            const float w = perspective ? z : 1.0f;
            const float D = c2 * (zx * zx + zy * zy) + c2 * c2 * w * w;
            const float ex = 0.5f * zx * dDerivative(x, y, 1, 0) - zxx * D;
            const float ey = 0.5f * zy * dDerivative(x, y, 0, 1) - zyy * D;
            const float twoH = c * (ex + ey) / (D * std::sqrt(D));
            next[p] = z - lambda * c * w * twoH;
        });
        depth_.swap(next);
    }
}

void ScreenSpaceFluid::smoothBilateral() {
    const std::size_t npix = depth_.size();
    // Filter width from the particle size at the median fluid depth.
    float radiusPx = settings_.filterRadius;
    if (radiusPx <= 0.0f) {
        std::vector<float> zs;
        for (float z : depth_) {
            if (std::isfinite(z)) {
                zs.push_back(z);
            }
        }
        if (zs.empty()) {
            return;
        }
        std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
        radiusPx = 2.0f * settings_.radius * camera_.pixelsPerMetre(zs[zs.size() / 2]);
    }
    const int k = std::clamp(int(std::ceil(radiusPx)), 1, 32);
    const float sigmaS = std::max(0.5f, 0.5f * radiusPx);
    const float sigmaR = settings_.radius;
    std::vector<float> weights(k + 1);
    for (int i = 0; i <= k; ++i) {
        weights[i] = std::exp(-0.5f * float(i * i) / (sigmaS * sigmaS));
    }
    std::vector<float> tmp(npix);
    std::vector<float> tmpThick(npix);
    const auto pass = [&](const std::vector<float>& src, std::vector<float>& dst,
                          const std::vector<float>& srcT, std::vector<float>& dstT,
                          bool horizontal) {
        forEachPixel([&](int x, int y, std::size_t p) {
            const float z = src[p];
            float sumT = 0.0f;
            float wT = 0.0f;
            float sum = 0.0f;
            float wsum = 0.0f;
            for (int o = -k; o <= k; ++o) {
                const int xx = horizontal ? x + o : x;
                const int yy = horizontal ? y : y + o;
                if (xx < 0 || yy < 0 || xx >= width_ || yy >= height_) {
                    continue;
                }
                const std::size_t q = std::size_t(yy) * width_ + xx;
                const float ws = weights[std::abs(o)];
                sumT += ws * srcT[q];
                wT += ws;
                if (!std::isfinite(z) || !std::isfinite(src[q])) {
                    continue;
                }
                const float dz = (src[q] - z) / sigmaR;
                const float w = ws * std::exp(-0.5f * dz * dz);
                sum += w * src[q];
                wsum += w;
            }
            dst[p] = std::isfinite(z) && wsum > 0.0f ? sum / wsum : z;
            dstT[p] = wT > 0.0f ? sumT / wT : srcT[p];
        });
    };
    for (int it = 0; it < settings_.smoothingIterations; ++it) {
        pass(depth_, tmp, thickness_, tmpThick, true);
        pass(tmp, depth_, tmpThick, thickness_, false);
    }
}

Vec3f ScreenSpaceFluid::viewPosition(int x, int y, float z) const {
    Vec3f o;
    Vec3f d;
    camera_.generateRay(float(x) + 0.5f, float(y) + 0.5f, o, d);
    // The point on this pixel's ray at view depth z.
    return o + d * (z / d.dot(camera_.forward()));
}

void ScreenSpaceFluid::shade(Image& image,
                             const std::vector<float>& sceneDepth,
                             const Environment& env) const {
    const Image behind = image;
    if (image.alpha().empty()) {
        image.alpha().assign(depth_.size(), 0.0f);
    }
    const Material& m = settings_.water;
    const Vec3f& l = env.sunDirection();
    const float shininess = m.shininess;
    const float f0 = std::pow((m.ior - 1.0f) / (m.ior + 1.0f), 2.0f);
    forEachPixel([&](int x, int y, std::size_t p) {
        const float z = depth_[p];
        if (!std::isfinite(z)) {
            return;
        }
        Vec3f o;
        Vec3f v;
        camera_.generateRay(float(x) + 0.5f, float(y) + 0.5f, o, v);
        if (!sceneDepth.empty() && sceneDepth[p] * v.dot(camera_.forward()) < z) {
            return;  // geometry in front of the fluid
        }
        const Vec3f P = viewPosition(x, y, z);
        const auto neighbour = [&](int dx, int dy, Vec3f& q) {
            const int nx = x + dx;
            const int ny = y + dy;
            if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) {
                return false;
            }
            const float zn = depth_[std::size_t(ny) * width_ + nx];
            if (!std::isfinite(zn)) {
                return false;
            }
            q = viewPosition(nx, ny, zn);
            return true;
        };
        // One-sided differences; the shorter one where both exist (van der Laan et al.).
        const auto derivative = [&](int dx, int dy) -> Vec3f {
            Vec3f a = Vec3f::Zero();
            Vec3f b = Vec3f::Zero();
            const bool fa = neighbour(dx, dy, a);
            const bool fb = neighbour(-dx, -dy, b);
            if (fa && fb) {
                const Vec3f da = a - P;
                const Vec3f db = P - b;
                return da.squaredNorm() < db.squaredNorm() ? da : db;
            }
            if (fa) {
                return a - P;
            }
            if (fb) {
                return P - b;
            }
            return Vec3f::Zero();
        };
        const Vec3f ddx = derivative(1, 0);
        const Vec3f ddy = derivative(0, 1);
        Vec3f n = ddx.cross(ddy);
        if (n.squaredNorm() <= 0.0f) {
            n = -v;
        }
        n.normalize();
        if (n.dot(v) > 0.0f) {
            n = -n;
        }
        const float cosI = std::clamp(-v.dot(n), 0.0f, 1.0f);
        const float mm = 1.0f - cosI;
        const float F = f0 + (1.0f - f0) * mm * mm * mm * mm * mm;
        const Vec3f r = v + 2.0f * cosI * n;
        const Vec3f reflected = env.skyRadiance(r);
        // Refraction as an image-space offset along the normal, growing with thickness.
        const float th = thickness_[p];
        const float offsetPx = std::min(30.0f, 0.5f * th * camera_.pixelsPerMetre(z));
        const Vec3f nScreen(n.dot(camera_.right()), -n.dot(camera_.up()), 0.0f);
        const int sx = std::clamp(int(float(x) - nScreen.x() * offsetPx), 0, width_ - 1);
        const int sy = std::clamp(int(float(y) - nScreen.y() * offsetPx), 0, height_ - 1);
        const Vec3f transmitted = behind.at(sx, sy).cwiseProduct(
            Vec3f(std::exp(-m.absorption.x() * th), std::exp(-m.absorption.y() * th),
                  std::exp(-m.absorption.z() * th)));
        const Vec3f hv = (l - v).normalized();
        const float spec =
            (shininess + 8.0f) /
            (8.0f * std::numbers::pi_v<float>)*std::pow(std::max(0.0f, n.dot(hv)), shininess) *
            std::max(0.0f, n.dot(l)) * F;
        image.at(x, y) = F * reflected + (1.0f - F) * transmitted + spec * env.sunIrradiance();
        image.alpha()[p] = 1.0f;
    });
}

}  // namespace spindrift::render
