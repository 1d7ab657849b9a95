#pragma once

#include "core/Dictionary.h"
#include "core/Registry.h"
#include "core/Types.h"
#include "sph/Kernel.h"
#include "sph/NeighbourSearch.h"
#include "sph/ParticleSet.h"
#include "sph/VectorField.h"

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace spindrift::models {

/// What a model sees of the fluid during a step: the particle sets, the current neighbour
/// lists and the kernel, and the constants. All references are valid for the call only.
struct FluidView {
    const sph::ParticleSet& fluid;       ///< positions (m), U (m/s), id, phase, ...
    const sph::ParticleSet& boundary;    ///< walls: positions (m), volume (m^3), normals, U
    const sph::NeighbourSearch& search;  ///< lists of the current step
    const sph::Kernel& kernel;
    Real mass;                    ///< particle mass, kg
    Real restDensity;             ///< rho0, kg/m^3
    Real spacing;                 ///< particle spacing, m
    Vec3 gravity = Vec3::Zero();  ///< m/s^2
    /// Per phase (the `phase` label's values): 1 for a dispersed phase (bubbles); empty
    /// when there is none.
    std::span<const unsigned char> dispersed = {};
};

/// A model that acts on the fluid besides pressure, gravity and the viscosity of eq. (8),
/// which the solver has built in: XSPH smoothing, and later surface tension, drag,
/// vorticity confinement... Models are listed by name in system/sphSchemes, each with its
/// `type`, as OpenFOAM's fvModels:
///
/// ```
/// models
/// {
///     smoothing { type xsph; epsilon 0.05; }
/// }
/// ```
/// The solver calls each model once per loop (never per particle): addAccelerations()
/// with the other non-pressure forces, correctVelocities() after the velocity update and
/// before the particles move (symplectic Euler). Both must be parallel over particles,
/// allocate nothing per particle, and give the same result for every thread count.
class FluidModel {
public:
    virtual ~FluidModel() = default;

    /// The keyword (`xsph`, ...).
    virtual std::string type() const = 0;

    /// Adds accelerations (m/s^2) to `a` (one per fluid particle); `rho`: densities.
    virtual void addAccelerations(const FluidView& view,
                                  std::span<const Real> rho,
                                  sph::VectorField& a) const {
        (void)view;
        (void)rho;
        (void)a;
    }

    /// Corrects the velocities `u` (m/s, one per fluid particle) in place.
    virtual void correctVelocities(const FluidView& view,
                                   std::span<const Real> rho,
                                   sph::VectorField& u) {
        (void)view;
        (void)rho;
        (void)u;
    }

    /// Marks the fluid particles that leave the fluid after a step (remove[i] = 1, one
    /// entry per particle, all 0 on entry) and returns how many it marked.
    virtual std::size_t markRemovals(const FluidView& view,
                                     std::span<const Real> rho,
                                     std::vector<unsigned char>& remove) const {
        (void)view;
        (void)rho;
        (void)remove;
        return 0;
    }

    /// The phase (by name) whose particles this model makes dispersed: they keep the
    /// carrier's inertia in every sum and weigh their own rho0 (FluidSystem); "" for none.
    virtual std::string dispersedPhase() const { return {}; }
    /// The phases' names in `phase` field order, told once before the first step; an
    /// Error for a model that names a phase the case does not have.
    virtual void setPhases(const std::vector<std::string>& names) { (void)names; }

    /// One line for the log.
    virtual std::string describe() const { return type(); }
};

/// The models by keyword; creators receive the model's dictionary.
using FluidModelRegistry = Registry<FluidModel>;
FluidModelRegistry& fluidModels();

/// Adds the models of lib/models to `registry` (done once by fluidModels()).
void registerFluidModels(FluidModelRegistry& registry);

}  // namespace spindrift::models
