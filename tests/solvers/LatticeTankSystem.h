#pragma once

#include "TankBuilder.h"
#include "solvers/FluidSystem.h"

#include <memory>

namespace spindrift::solvers::test {

/// A block of fluid in a closed box tank (TankBuilder), particles of spacing d; `heavier`
/// scales the particle mass, so that the lattice starts compressed by that factor.
inline std::unique_ptr<FluidSystem> makeLatticeTankSystem(
    Vec3d tank, Vec3d blockLo, Vec3d blockHi, double d, double nu, double heavier = 1) {
    TankBuilder builder(Vec3d(0, 0, 0), tank, d);
    const Real H = static_cast<Real>(2 * d);
    FluidSettings s;
    s.restDensity = 1000.0;
    s.mass = heavier * 1000.0 * d * d * d;
    s.spacing = d;
    s.gravity = Vec3d(0, -9.81, 0);
    s.nu = nu;
    // The walls continue the fluid's lattice with sphSample's volumes (d^3 on the faces),
    // so the rest state starts at the rest density next to them too.
    return std::make_unique<FluidSystem>(builder.fluid(blockLo, blockHi), builder.walls(H),
                                         sph::CubicSplineKernel(H), sph::NeighbourSearchSettings{},
                                         s);
}

}  // namespace spindrift::solvers::test
