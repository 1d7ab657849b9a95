#pragma once

#include "core/Types.h"
#include "geometry/BoundingBox.h"

#include <cmath>
#include <cstdint>
#include <string>

namespace spindrift::geometry {

/// The regular point sets fluid is sampled on, with nearest-neighbour distance `spacing`:
/// `cubic` (volume spacing^3 per point) or `hcp`, hexagonal close packing (ABAB layers of
/// triangular lattices stacked along z, spacing^3 / sqrt(2) per point, the densest packing;
/// Conway & Sloane 1999, ch. 1). Points are x = origin + lattice offset; `origin` lets
/// several regions share one lattice so that same-phase regions meet without duplicates.
class Lattice {
public:
    enum class Type { cubic, hcp };

    Lattice(Type type, double spacing, const Vec3d& origin);

    static const char* typeName(Type type);

    Type type() const { return type_; }
    double spacing() const { return spacing_; }
    const Vec3d& origin() const { return origin_; }
    /// Volume per lattice point (m^3): the particle volume to give each particle.
    double particleVolume() const;

    /// Integer coordinates (i, j, k) of every point whose position lies inside `box`
    /// (inclusive), through `f(i, j, k, position)`, k slowest, then j, then i.
    template <class F>
    void forEachInLayer(const BoundingBox& box, long k, F&& f) const;
    /// Layer indices k whose points can lie inside `box`.
    void layerRange(const BoundingBox& box, long& k0, long& k1) const;

    /// Position of lattice point (i, j, k).
    Vec3d position(long i, long j, long k) const {
        if (type_ == Type::cubic) {
            return origin_ + spacing_ * Vec3d(double(i), double(j), double(k));
        }
        const long jk = ((j + k) % 2 + 2) % 2;
        const long km = (k % 2 + 2) % 2;
        return origin_ + spacing_ * Vec3d(double(i) + 0.5 * double(jk),
                                          rowStep * (double(j) + double(km) / 3.0),
                                          layerStep * double(k));
    }

    /// Row distance of a triangular layer, sqrt(3)/2, and layer distance of hcp, sqrt(2/3),
    /// in units of the spacing.
    static constexpr double rowStep = 0.86602540378443864676;
    static constexpr double layerStep = 0.81649658092772603273;

private:
    Type type_;
    double spacing_;
    Vec3d origin_;
};

template <class F>
void Lattice::forEachInLayer(const BoundingBox& box, long k, F&& f) const {
    const double s = spacing_;
    const Vec3d lo = box.lo - origin_;
    const Vec3d hi = box.hi - origin_;
    // One extra row and column either side covers the half-step offsets of hcp; the exact
    // containment test below decides.
    const double dy = type_ == Type::cubic ? s : s * rowStep;
    const long j0 = static_cast<long>(std::floor(lo.y() / dy)) - 1;
    const long j1 = static_cast<long>(std::ceil(hi.y() / dy)) + 1;
    const long i0 = static_cast<long>(std::floor(lo.x() / s)) - 1;
    const long i1 = static_cast<long>(std::ceil(hi.x() / s)) + 1;
    for (long j = j0; j <= j1; ++j) {
        for (long i = i0; i <= i1; ++i) {
            const Vec3d p = position(i, j, k);
            if (box.contains(p)) {
                f(i, j, k, p);
            }
        }
    }
}

}  // namespace spindrift::geometry
