#pragma once

#include "core/Types.h"
#include "geometry/BoundarySampler.h"
#include "sph/ParticleSet.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace spindrift::solvers::test {

/// Builds the particles of the solver tests: a closed box tank whose wall particles lie on
/// a cubic lattice of spacing d (surface layer on the faces of [lo, hi], `layers` layers
/// outwards, normals into the tank, volumes by sphSample's rule, geometry::boundaryVolumes),
/// and fluid blocks
/// on the same lattice shifted half a spacing in from the walls' effective surface (the
/// first fluid layer one spacing from the wall particles, as each particle stands for a
/// cube of side d around it).
class TankBuilder {
public:
    TankBuilder(Vec3d lo, Vec3d hi, double spacing, int layers = 3)
        : lo_(lo), hi_(hi), d_(spacing), layers_(layers) {}

    double spacing() const { return d_; }

    /// The wall particles, with `volume` from the kernel of support `support` (m).
    sph::ParticleSet walls(Real support) const {
        sph::ParticleSet b("walls", sph::ParticleSet::Kind::boundary);
        auto& normals = b.addVector("normals");
        b.addScalar("volume");
        const Vec3d n = ((hi_ - lo_) / d_).array().round();
        const int L = layers_;
        std::vector<Vec3d> xs, ns;
        std::vector<int> layer;
        for (int k = -L + 1; k <= int(n.z()) + L - 1; ++k) {
            for (int j = -L + 1; j <= int(n.y()) + L - 1; ++j) {
                for (int i = -L + 1; i <= int(n.x()) + L - 1; ++i) {
                    const int c[3] = {i, j, k};
                    Vec3d normal = Vec3d::Zero();
                    bool wall = false;
                    int depth = 0;
                    for (int a = 0; a < 3; ++a) {
                        const int na = int(n[a]);
                        if (c[a] <= 0) {
                            normal[a] += 1;
                            wall = true;
                            depth = std::max(depth, -c[a]);
                        } else if (c[a] >= na) {
                            normal[a] -= 1;
                            wall = true;
                            depth = std::max(depth, c[a] - na);
                        }
                    }
                    if (!wall) {
                        continue;
                    }
                    xs.push_back(lo_ + d_ * Vec3d(i, j, k));
                    ns.push_back(normal.normalized());
                    layer.push_back(depth);
                }
            }
        }
        b.resize(xs.size());
        for (std::size_t q = 0; q < xs.size(); ++q) {
            b.positions().set(q, xs[q].cast<Real>());
            normals.set(q, ns[q].cast<Real>());
        }
        const std::vector<double> v = geometry::boundaryVolumes(xs, layer, d_, L, support);
        auto& volume = b.scalar("volume");
        for (std::size_t q = 0; q < xs.size(); ++q) {
            volume[q] = static_cast<Real>(v[q]);
        }
        return b;
    }

    /// Fluid particles filling [blo, bhi] (m, inside the tank) on the lattice: positions lo
    /// + d (1 + i) that lie in the block; U = 0, id = index, phase = 0.
    sph::ParticleSet fluid(const Vec3d& blo, const Vec3d& bhi) const {
        sph::ParticleSet f("fluid");
        f.addVector("U");
        std::vector<Vec3d> xs;
        const Vec3d n = ((hi_ - lo_) / d_).array().round();
        for (int k = 1; k < int(n.z()); ++k) {
            for (int j = 1; j < int(n.y()); ++j) {
                for (int i = 1; i < int(n.x()); ++i) {
                    const Vec3d p = lo_ + d_ * Vec3d(i, j, k);
                    if ((p.array() >= blo.array() - 1e-9).all() &&
                        (p.array() <= bhi.array() + 1e-9).all()) {
                        xs.push_back(p);
                    }
                }
            }
        }
        f.resize(xs.size());
        auto& id = f.addLabel("id");
        f.addLabel("phase", 0);
        for (std::size_t q = 0; q < xs.size(); ++q) {
            f.positions().set(q, xs[q].cast<Real>());
            id[q] = static_cast<Index>(q);
        }
        return f;
    }

    const Vec3d& lo() const { return lo_; }
    const Vec3d& hi() const { return hi_; }

private:
    Vec3d lo_, hi_;
    double d_;
    int layers_;
};

}  // namespace spindrift::solvers::test
