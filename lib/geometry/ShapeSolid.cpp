#include "geometry/ShapeSolid.h"

#include "core/Error.h"
#include "core/Parallel.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace spindrift::geometry {

SolidProperties solidOfShape(const Shape& shape, double cell) {
    const BoundingBox box = shape.bounds();
    if (!box.lo.allFinite() || !box.hi.allFinite() || box.empty()) {
        throw Error("a rigid body's shape (" + shape.kind() + ") has no finite bounds");
    }
    const Vec3d size = box.size();
    Eigen::Vector3i n;
    for (int a = 0; a < 3; ++a) {
        n[a] = std::max(32, static_cast<int>(std::ceil(size[a] / cell)));
    }
    while (double(n.x()) * n.y() * n.z() > 16e6) {
        n = (n.cast<double>() * 0.8).array().ceil().cast<int>();
    }
    const Vec3d h = size.cwiseQuotient(n.cast<double>());
    const double dv = h.x() * h.y() * h.z();
    // Per z slab, its own sums (added in slab order: the same for every thread count).
    struct Sums {
        double volume = 0;
        Vec3d first = Vec3d::Zero();
        Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
    };
    std::vector<Sums> slabs(static_cast<std::size_t>(n.z()));
    parallelFor(0, n.z(), [&](std::int64_t k) {
        Sums& s = slabs[static_cast<std::size_t>(k)];
        for (int j = 0; j < n.y(); ++j) {
            for (int i = 0; i < n.x(); ++i) {
                const Vec3d c = box.lo + h.cwiseProduct(Vec3d(i + 0.5, j + 0.5, double(k) + 0.5));
                if (shape.signedDistance(c) < 0) {
                    s.volume += dv;
                    s.first += dv * c;
                    // A cell's own second moment about its centre: dv h_a^2 / 12 on the
                    // diagonal.
                    s.second += dv * (c * c.transpose());
                    s.second.diagonal() += dv / 12 * h.cwiseProduct(h);
                }
            }
        }
    });
    Sums all;
    for (const Sums& s : slabs) {
        all.volume += s.volume;
        all.first += s.first;
        all.second += s.second;
    }
    if (!(all.volume > 0)) {
        throw Error("a rigid body's shape (" + shape.kind() + ") holds no volume");
    }
    SolidProperties p;
    p.volume = all.volume;
    p.centre = all.first / all.volume;
    const Eigen::Matrix3d central = all.second - all.volume * p.centre * p.centre.transpose();
    p.inertia = central.trace() * Eigen::Matrix3d::Identity() - central;
    return p;
}

}  // namespace spindrift::geometry
