#include "render/LevelSetSurface.h"

#include "core/Error.h"
#include "render/VoxelGridData.h"

#include <openvdb/tools/Interpolation.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace spindrift::render {

namespace {

/// Sphere-tracing tolerances in voxels: a hit is declared below `epsilon`, and no step is
/// shorter than `minStep` (so grazing rays, where |phi| shrinks slowly, still advance).
constexpr double epsilon = 0.01;
constexpr double minStep = 0.1;
constexpr int maxSteps = 4096;
constexpr int bisections = 12;

}  // namespace

LevelSetSurface::LevelSetSurface(std::unique_ptr<Data> data) : VoxelGrid(std::move(data)) {}

LevelSetSurface::~LevelSetSurface() = default;

std::unique_ptr<LevelSetSurface> LevelSetSurface::read(const std::filesystem::path& file,
                                                       const std::string& gridName) {
    auto grid = vdb::readFloatGrid(vdb::findGridFile(file, gridName, "run sphSurface"), gridName,
                                   "run sphSurface");
    return std::unique_ptr<LevelSetSurface>(
        new LevelSetSurface(std::make_unique<Data>(std::move(grid))));
}

std::unique_ptr<LevelSetSurface> LevelSetSurface::fromDense(const Vec3f& origin,
                                                            float voxelSize,
                                                            const std::array<int, 3>& dims,
                                                            std::span<const float> values,
                                                            float halfWidth) {
    vdb::initialize();
    const std::size_t count = std::size_t(dims[0]) * dims[1] * dims[2];
    if (voxelSize <= 0.0f || halfWidth <= 0.0f || dims[0] < 1 || dims[1] < 1 || dims[2] < 1 ||
        values.size() != count) {
        throw Error("level set: expected a positive voxel size and half width and " +
                    std::to_string(count) + " values, found " + std::to_string(values.size()));
    }
    // The narrow band holds |phi| < halfWidth; outside it, the background's sign says the side.
    auto grid = denseFloatGrid(origin, voxelSize, dims, values, halfWidth, openvdb::GRID_LEVEL_SET,
                               [&](auto& acc, const openvdb::Coord& ijk, float v) {
                                   if (std::abs(v) < halfWidth) {
                                       acc.setValue(ijk, v);
                                   } else if (v < 0.0f) {
                                       acc.setValueOff(ijk, -halfWidth);
                                   }
                               });
    if (grid->activeVoxelCount() == 0) {
        throw Error("level set: no value lies within the half width of the surface");
    }
    return std::unique_ptr<LevelSetSurface>(
        new LevelSetSurface(std::make_unique<Data>(std::move(grid))));
}

void LevelSetSurface::write(const std::filesystem::path& file, const std::string& gridName) const {
    writeGrid(file, gridName);
}

float LevelSetSurface::distance(const Vec3f& p) const {
    auto acc = data().grid->getConstUnsafeAccessor();
    const auto x = data().grid->worldToIndex(openvdb::Vec3d(p.x(), p.y(), p.z()));
    return openvdb::tools::BoxSampler::sample(acc, x);
}

bool LevelSetSurface::intersect(const Vec3f& origin,
                                const Vec3f& dir,
                                float tMin,
                                float tMax,
                                float& tHit,
                                Vec3f& normal) const {
    const Data& m = data();
    const double tEnd = std::isfinite(tMax) ? double(tMax) : std::numeric_limits<double>::max();
    if (!(tEnd > double(tMin))) {
        return false;
    }
    VdbIntersector inter(*m.intersector);
    const VdbRay ray(openvdb::Vec3d(origin.x(), origin.y(), origin.z()),
                     openvdb::Vec3d(dir.x(), dir.y(), dir.z()), double(tMin), tEnd);
    if (!inter.setWorldRay(ray)) {
        return false;
    }
    auto acc = m.grid->getConstUnsafeAccessor();
    // Distances in voxels along the index ray (whose times are in voxels too).
    const double toVoxels = 1.0 / m.voxel;
    const auto phi = [&](double t) {
        return double(openvdb::tools::BoxSampler::sample(acc, inter.getIndexPos(t))) * toVoxels;
    };
    double sign = 0.0;
    double t0 = 0.0;
    double t1 = 0.0;
    int steps = 0;
    bool found = false;
    double tFound = 0.0;
    while (!found && inter.march(t0, t1)) {
        double t = t0;
        double d = phi(t);
        if (sign == 0.0) {
            sign = d < 0.0 ? -1.0 : 1.0;  // the side the ray starts on
        }
        d *= sign;
        double tPrev = t;
        while (steps++ < maxSteps) {
            if (d < epsilon) {
                if (d < 0.0 && t > tPrev) {
                    // Crossed between tPrev (outside the tolerance) and t: bisect.
                    double a = tPrev;
                    double b = t;
                    for (int k = 0; k < bisections; ++k) {
                        const double mid = 0.5 * (a + b);
                        (sign * phi(mid) > 0.0 ? a : b) = mid;
                    }
                    t = 0.5 * (a + b);
                }
                found = true;
                tFound = t;
                break;
            }
            if (t >= t1) {
                break;
            }
            tPrev = t;
            t = std::min(t1, t + std::max(d, minStep));
            d = sign * phi(t);
        }
    }
    if (!found) {
        return false;
    }
    const openvdb::Vec3d x = inter.getIndexPos(tFound);
    const auto sample = [&](double dx, double dy, double dz) {
        return double(openvdb::tools::BoxSampler::sample(acc, x + openvdb::Vec3d(dx, dy, dz)));
    };
    openvdb::Vec3d g(sample(0.5, 0, 0) - sample(-0.5, 0, 0), sample(0, 0.5, 0) - sample(0, -0.5, 0),
                     sample(0, 0, 0.5) - sample(0, 0, -0.5));
    // Index-space gradient to world space: the inverse transpose of the (uniform) map.
    g = m.grid->transform().baseMap()->applyIJT(g);
    const double len = g.length();
    normal =
        len > 0.0 ? Vec3f(float(g.x() / len), float(g.y() / len), float(g.z() / len)) : Vec3f(-dir);
    tHit = float(inter.getWorldTime(tFound));
    return tHit > tMin && tHit < tMax;
}

}  // namespace spindrift::render
