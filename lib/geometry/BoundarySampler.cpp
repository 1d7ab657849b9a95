#include "geometry/BoundarySampler.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "geometry/PointGrid.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace spindrift::geometry {

double cubicSpline(double r, double support) {
    const double q = r / support;
    const double sigma = 8.0 / (std::numbers::pi * support * support * support);
    if (q <= 0.5) {
        return sigma * (6.0 * (q * q * q - q * q) + 1.0);
    }
    if (q <= 1.0) {
        const double t = 1.0 - q;
        return sigma * 2.0 * t * t * t;
    }
    return 0.0;
}

double flatWallKernelSum(int layer, int layers, double spacing, double support) {
    const int reach = static_cast<int>(std::ceil(support / spacing));
    double sum = 0;
    for (int j = 0; j < layers; ++j) {
        const double dz = (j - layer) * spacing;
        for (int a = -reach; a <= reach; ++a) {
            for (int b = -reach; b <= reach; ++b) {
                const double dx = a * spacing, dy = b * spacing;
                sum += cubicSpline(std::sqrt(dx * dx + dy * dy + dz * dz), support);
            }
        }
    }
    return sum;
}

std::vector<double> boundaryVolumes(const std::vector<Vec3d>& positions,
                                    const std::vector<int>& layer,
                                    double spacing,
                                    int layers,
                                    double support) {
    if (!(support > 0) || !(spacing > 0) || layers < 1) {
        throw Error(
            "boundary volumes: the kernel support and the spacing must be positive and "
            "the layers at least 1");
    }
    if (layer.size() != positions.size()) {
        throw Error("boundary volumes: one layer index per position expected");
    }
    // What each layer's kernel sum is on a flat wall of `layers` lattice layers: the plain
    // Shepard volume 1/sum misses the fluid side of the wall, and these sums put it back.
    std::vector<double> flat(static_cast<std::size_t>(layers));
    for (int k = 0; k < layers; ++k) {
        flat[static_cast<std::size_t>(k)] = flatWallKernelSum(k, layers, spacing, support);
    }
    const double cell = spacing * spacing * spacing;
    const PointGrid grid(positions, support);
    std::vector<double> volumes(positions.size());
    parallelFor(0, static_cast<std::int64_t>(positions.size()), [&](std::int64_t i) {
        const std::size_t b = static_cast<std::size_t>(i);
        const Vec3d& p = positions[b];
        double sum = 0;
        grid.forEachNeighbour(p, support, [&](std::size_t j) {
            sum += cubicSpline((positions[j] - p).norm(), support);
        });
        // Never below the lattice cell: a sum above the flat wall's comes from the solid
        // wrapping round the particle (a tank's inner edges and corners, whose particles
        // still stand for a cell each), not from denser sampling, which the samplers keep
        // near the spacing (Poisson disk radius 0.8 s, duplicates within s/3 dropped).
        const int k = std::clamp(layer[b], 0, layers - 1);
        volumes[b] = cell * std::max(1.0, flat[static_cast<std::size_t>(k)] / sum);
    });
    return volumes;
}

BoundaryParticles sampleBoundary(const Shape& solid, const BoundarySamplingOptions& options) {
    if (!(options.spacing > 0) || options.layers < 1) {
        throw Error("boundary sampling: spacing must be positive and layers at least 1");
    }
    std::vector<Vec3d> positions, normals;
    std::vector<int> layer;
    const BoundingBox keep = options.clip.padded(1e-9 * (1.0 + options.clip.size().maxCoeff()));
    for (int k = 0; k < options.layers; ++k) {
        SurfaceSamples s;
        if (k == 0) {
            solid.sampleSurface(options.spacing, options.clip, s);
        } else {
            solid.offset(-k * options.spacing)->sampleSurface(options.spacing, options.clip, s);
        }
        for (std::size_t i = 0; i < s.size(); ++i) {
            if (keep.contains(s.positions[i])) {
                positions.push_back(s.positions[i]);
                normals.push_back(s.normals[i]);
                layer.push_back(k);
            }
        }
    }
    BoundaryParticles out;
    for (std::size_t i : thinPoints(positions, options.spacing / 3.0)) {
        out.positions.push_back(positions[i]);
        out.normals.push_back(normals[i]);
        out.layer.push_back(layer[i]);
    }
    out.volumes =
        boundaryVolumes(out.positions, out.layer, options.spacing, options.layers, options.support);
    return out;
}

}  // namespace spindrift::geometry
