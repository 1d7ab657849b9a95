#pragma once

#include "models/FluidModel.h"

#include <algorithm>
#include <cstddef>
#include <vector>

namespace spindrift::models::test {

constexpr Real kRho0 = 1000;

/// A 7^3 cubic lattice block of fluid at spacing d = 0.1 m, kernel support 2d, at rest
/// density, with its neighbour lists, a U field of zeros and no walls: the view a model
/// gets, for the model tests.
struct LatticeBlock {
    static constexpr int n = 7;
    static constexpr Real d = 0.1f;
    sph::ParticleSet fluid{"fluid"};
    sph::ParticleSet walls{"walls", sph::ParticleSet::Kind::boundary};
    sph::Kernel kernel = sph::CubicSplineKernel(2 * d);
    sph::NeighbourSearch search{2 * d};
    std::vector<Real> rho;

    LatticeBlock() {
        fluid.resize(static_cast<std::size_t>(n * n * n));
        for (int k = 0; k < n; ++k) {
            for (int j = 0; j < n; ++j) {
                for (int i = 0; i < n; ++i) {
                    fluid.positions().set(at(i, j, k), Vec3(d * i, d * j, d * k));
                }
            }
        }
        fluid.addVector("U");
        search.update(fluid.positions());
        rho.assign(fluid.size(), kRho0);
    }
    FluidView view() const { return {fluid, walls, search, kernel, kRho0 * d * d * d, kRho0, d}; }
    /// The particle at lattice point (i, j, k).
    static std::size_t at(int i, int j, int k) { return std::size_t(i + n * (j + n * k)); }
    static Index centre() { return static_cast<Index>(at(3, 3, 3)); }
};

/// The sum of a field's vectors and its largest length: for equal masses, whether a
/// model's pair forces keep the momentum (the sum, against float rounding of the largest).
struct FieldSum {
    Vec3 sum = Vec3::Zero();
    Real largest = 0;
};
inline FieldSum sumOf(const sph::VectorField& a) {
    FieldSum s;
    for (std::size_t i = 0; i < a.size(); ++i) {
        s.sum += a[i];
        s.largest = std::max(s.largest, a[i].norm());
    }
    return s;
}

}  // namespace spindrift::models::test
