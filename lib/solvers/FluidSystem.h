#pragma once

#include "core/Dictionary.h"
#include "core/Motion.h"
#include "core/Types.h"
#include "models/FluidModel.h"
#include "solvers/PairView.h"
#include "sph/Kernel.h"
#include "sph/NeighbourSearch.h"
#include "sph/ParticleSet.h"
#include "sph/VectorField.h"

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace spindrift::solvers {

/// How the walls act on the fluid (`boundary` in system/sphSchemes).
enum class BoundaryHandling {
    /// Akinci et al. 2012: boundary particles of volume V_b (sphSample's, a lattice cell on
    /// a flat wall) add psi_b W_ib (psi_b = rho0 V_b, eq. 4) to the fluid density and push
    /// back with the fluid particle's own pressure mirrored onto them, p_b = p_i in the
    /// symmetric pressure force (every pressure solver alike); friction by the
    /// Laplacian viscosity of eq. (8) towards the wall's velocity.
    akinci2012,
    /// The older penalty force of Monaghan (1994): a Lennard-Jones repulsion
    /// `D ((r0/r)^p1 - (r0/r)^p2) x_ib / r^2` for r < r0; the walls add nothing to the
    /// density (the survey's section 4 compares the two).
    penalty,
};

/// How phases of different rest densities meet (`multiphase/formulation` in
/// system/sphSchemes).
enum class PhaseFormulation {
    /// Solenthaler and Pajarola 2008, eq. (16): densities from the particle number density,
    /// rho_i = m_i sum_j W_ij, so that a particle's density does not depend on its
    /// neighbours' phases; pressure acceleration -(1/m_i) sum_j (p_i/d_i^2 + p_j/d_j^2)
    /// grad W_ij with d = sum_j W_ij.
    numberDensity,
    /// The plain SPH sums with each particle's own mass, rho_i = sum_j m_j W_ij: at an
    /// interface the light phase is over-dense and the heavy one under-dense, which opens a
    /// gap and a spurious interface tension there; kept to compare against.
    plain,
};

/// The physical and numerical constants of a FluidSystem.
///
/// Usage (`system/sphSchemes`, next to `kernel` and `neighbourSearch`):
///
/// | key                | meaning                                               | default    |
/// |--------------------|-------------------------------------------------------|------------|
/// | boundary/type      | akinci2012 or penalty                                 | akinci2012 |
/// | boundary/viscosity | wall friction: nu of eq. (8) against the walls, m^2/s | fluid nu   |
/// | boundary/r0        | penalty: range of the repulsion, m                    | spacing    |
/// | boundary/D         | penalty: strength, m^2/s^2 (L: the fluid's height)    | 5 g L      |
/// | boundary/p1, p2    | penalty: Lennard-Jones exponents                      | 12, 4      |
/// | viscosity/type     | laplacian (eq. 8) or none                             | laplacian  |
/// | multiphase/formulation | phases of different rho0: numberDensity or plain  | numberDensity |
///
/// ```
/// boundary   { type akinci2012; viscosity 0; }
/// viscosity  { type laplacian; }
/// multiphase { formulation numberDensity; }
/// ```
/// Further models (XSPH, ...) are lib/models' FluidModels, added with addModel().
/// What the solver needs of a phase of constant/fluidProperties.
struct PhaseConstants {
    double rho0 = 1000;  ///< kg/m^3
    double nu = 0;       ///< m^2/s
    /// A dispersed phase (air bubbles, models::DispersedBubbles): its particles have the
    /// reference mass and density in every sum, so they displace the carrier, but take no
    /// pressure force from it (the walls' only): the buoyancy the pressure would give them
    /// at rest, g (rho0 / restDensity - 1), instead, so that they pass between the
    /// carrier's particles; the model couples them by drag. SESPH only (its pressure is
    /// the system's; the other solvers refuse it).
    bool dispersed = false;
};

struct FluidSettings {
    double restDensity = 1000;           ///< rho0, kg/m^3
    double mass = 0;                     ///< particle mass, kg (rho0 * particleVolume)
    double spacing = 0;                  ///< particle spacing, m
    Vec3d gravity = Vec3d(0, -9.81, 0);  ///< m/s^2
    double nu = 0;                       ///< kinematic viscosity of the fluid, m^2/s
    bool viscosity = true;               ///< eq. (8) on (viscosity/type laplacian)
    /// The phases by `phase` label, each its rho0 and nu, when they differ (empty: one
    /// fluid of restDensity and nu). restDensity and mass are then the reference the
    /// solvers' densities are measured in (FluidSystem: multiphase).
    std::vector<PhaseConstants> phases;
    PhaseFormulation phaseFormulation = PhaseFormulation::numberDensity;

    BoundaryHandling boundary = BoundaryHandling::akinci2012;
    double boundaryNu = -1;        ///< wall friction nu (m^2/s); < 0: the fluid's nu
    bool boundaryNuGiven = false;  ///< set by FluidSystem: boundaryNu was given (>= 0)
    double penaltyR0 = 0;          ///< m; 0: the spacing
    double penaltyD = 0;           ///< m^2/s^2; 0: 5 |g| (fluid height), set by the system
    double penaltyP1 = 12;
    double penaltyP2 = 4;

    /// Reads `boundary` and `viscosity` of system/sphSchemes (unknown keys are left for
    /// the caller's reportUnused()). Densities, masses, spacing, gravity and nu come from
    /// elsewhere (the case) and are kept.
    void readSchemes(const Dictionary& sphSchemes);
};

/// Density error of a set of densities: max(rho - rho0, 0) / rho0, the compression only
/// (a free surface's density deficit is not an error), in percent.
struct DensityError {
    double average = 0;  ///< %, over all particles
    double maximum = 0;  ///< %
};

/// A fluid particle that is not finite or moves faster than allowed.
struct BlowUp {
    Index index = -1;  ///< -1: none
    Index id = -1;
    std::string what;  ///< "position is NaN", "speed 1.2e+05 m/s", ...
};

/// The state every SPH pressure solver works on: the fluid particles, the boundary
/// particles of all walls (one merged set), the kernel, the neighbour search, and the
/// building blocks of the survey's Algorithms 1 and 2 (Ihmsen et al. 2014) that every
/// solver shares: densities (eq. 3 plus Akinci's boundary term), non-pressure accelerations
/// (gravity, viscosity eq. 8, wall friction, penalty walls), the symmetric pressure
/// acceleration (eq. 6) with mirrored boundary pressure, symplectic Euler, and checks
/// (density error, CFL speed, leaks, blow-ups).
///
/// Fluid attributes: `positions` (m), `U` (m/s), `rho` (kg/m^3), `p` (Pa), `id`, `phase`
/// written; `a` (m/s^2) scratch. Boundary attributes: `positions` (m, world frame),
/// `volume` (V_b, m^3), `normals` (unit, into the fluid), `U` (wall velocity, m/s), `psi`
/// (rho0 V_b, kg), `depth` (m, how far the wall surface lies in front of the particle
/// along its normal: 0 on the surface layer, one spacing for the next layer...).
///
/// Every loop is parallel over fluid particles over the stored neighbour lists, dispatches
/// the kernel once (std::visit outside the loop), allocates nothing, and gives the same
/// result for every thread count (each particle's sums run over its list in a fixed order).
class FluidSystem {
public:
    /// Takes the particles. `fluid` must have `positions` and `U` (missing `id`, `phase`
    /// are added: id = index, phase = 0); `boundary` may be empty, else it must have
    /// `positions`, `volume` and `normals` (`U` is added as zero). `search` settings'
    /// sortInterval is honoured by the system itself (see updateNeighbours()).
    ///
    /// Moving walls: a boundary label `body` gives each wall particle's index into
    /// `motions` (all static when there is no such field or `motions` is empty). Particles
    /// of a moving body are given in its body frame; placeBoundaries(t) puts them into the
    /// world before the first step.
    FluidSystem(sph::ParticleSet fluid,
                sph::ParticleSet boundary,
                sph::Kernel kernel,
                sph::NeighbourSearchSettings search,
                FluidSettings settings,
                std::vector<Motion> motions = {});

    sph::ParticleSet& fluid() { return fluid_; }
    const sph::ParticleSet& fluid() const { return fluid_; }
    sph::ParticleSet& boundary() { return boundary_; }
    const sph::ParticleSet& boundary() const { return boundary_; }
    const sph::Kernel& kernel() const { return kernel_; }
    const sph::NeighbourSearch& search() const { return search_; }
    const FluidSettings& settings() const { return settings_; }

    Real restDensity() const { return static_cast<Real>(settings_.restDensity); }
    /// Phases of different rest densities or viscosities (Solenthaler and Pajarola 2008's
    /// number-density formulation): every particle has the reference mass and density
    /// (restDensity(), mass()) in the sums, so the densities the solvers compute are
    /// rho0 V0 sum_j W_ij, and rho / restDensity() is each phase's compression alike; the
    /// true density, pressure and mass of particle i are its phase's rho0 / restDensity()
    /// times those, so that its pressure acceleration is the inverse ratio times the
    /// single-mass one. Viscosity per pair is the harmonic mean of the phases' dynamic
    /// viscosities, which keeps momentum and the shear stress continuous at an interface.
    bool multiphase() const { return !densityRatio_.empty(); }
    /// v_i *= rho0 of particle i's phase / restDensity(), for one value per fluid particle:
    /// an equation of state's pressure of the reference fluid turned into the particle's
    /// own (a stiffness in proportion to its rho0), or a density into its own. Nothing for
    /// one fluid.
    void scaleByPhaseDensity(std::vector<Real>& v) const;
    Real mass() const { return static_cast<Real>(settings_.mass); }
    Real spacing() const { return static_cast<Real>(settings_.spacing); }
    Vec3 gravity() const { return settings_.gravity.cast<Real>(); }
    Index size() const { return static_cast<Index>(fluid_.size()); }
    /// Whether the walls contribute to density and pressure (Akinci boundaries).
    bool boundaryCoupled() const {
        return settings_.boundary == BoundaryHandling::akinci2012 && !boundary_.empty();
    }

    /// Rebuilds the neighbour lists. The fluid set is first reordered along the Z-curve
    /// when a sort is due: at the steps whose index (setStep()) is a multiple of the
    /// search's sortInterval, so that a run restarted from any written time reorders at the
    /// same steps as one that went on, and the two stay bit-identical. Returns the seconds
    /// spent.
    double updateNeighbours();
    /// The fields of the fluid set a density solver's step works on.
    struct StepFields {
        std::vector<Real>& rho;  ///< kg/m^3
        std::vector<Real>& p;    ///< Pa
        sph::VectorField& a;     ///< m/s^2
    };
    /// What every density solver's step starts with: updateNeighbours() (its seconds into
    /// `searchSeconds`), then computeDensities() into the field `rho`.
    StepFields beginDensityStep(double& searchSeconds);
    /// Rebuilds the neighbour lists at the current positions without ever reordering the
    /// fluid: for a solver that needs current lists at a point of its step where the
    /// reordering schedule of updateNeighbours() must not advance (DFSPH's first step, when
    /// the lists of the previous step's end are not at hand). Returns the seconds spent.
    double refreshNeighbours();
    /// After placeBoundaries() moved the walls, the fluid unmoved since the last search:
    /// only the fluid-wall lists afresh (the same lists refreshNeighbours() would give).
    /// Seconds taken.
    double refreshWallNeighbours();
    /// The index of the step about to be taken (steps since the case's first time); -1
    /// (the default) lets the search count its own updates instead.
    void setStep(std::int64_t index) {
        step_ = index;
        particleChangesDone_ = false;
    }

    /// What creates and deletes particles at the end of a step (the case's emitters and
    /// sinks), set by the simulation; called at most once per step (setStep() re-arms it).
    using ParticleChangeHook = std::function<void(FluidSystem&)>;
    void setParticleChangeHook(ParticleChangeHook hook) { particleChangeHook_ = std::move(hook); }
    /// Runs the hook if it has not run in this step: at the step's end, after the particles
    /// moved. A solver that rebuilds its lists at the end of its step for the next one
    /// (DFSPH) calls this first, so that the lists it keeps hold the new particles and need
    /// no second search; for the others the simulation calls it after the step.
    void applyParticleChanges() {
        if (particleChangeHook_ && !particleChangesDone_) {
            particleChangesDone_ = true;
            particleChangeHook_(*this);
        }
    }

    /// Removes the fluid particles the models mark (FluidModel::markRemovals: bubbles
    /// bursting at the surface) and returns how many left. The neighbour lists are stale
    /// afterwards until the next step rebuilds them.
    std::size_t removeLeavingParticles();
    /// Removes the fluid particles with remove[i] != 0 (one entry per particle), keeping the
    /// others in order, and returns how many left. The lists are stale afterwards.
    std::size_t removeParticles(const std::vector<unsigned char>& remove);
    /// Appends fluid particles (emitters): positions (m), velocities (m/s), ids (unique,
    /// never used before) and phases, one each; rho starts at the rest density of the
    /// sums, p at 0, every other attribute at its initial value. The lists are stale
    /// afterwards.
    void addParticles(const std::vector<Vec3>& x,
                      const std::vector<Vec3>& u,
                      const std::vector<Index>& id,
                      const std::vector<Index>& phase);
    /// How many times particles were added or removed: a solver that keeps per-particle
    /// data of the previous step (DFSPH) rebuilds it when this changed.
    std::int64_t particleChanges() const { return particleChanges_; }

    /// Places the moving walls at their pose of time t (s): world positions, normals and
    /// the body velocity at each particle, then rebuilds the boundary grid. Does nothing
    /// when no wall moves.
    void placeBoundaries(double t);
    bool hasMovingBoundaries() const { return moving_; }
    /// Each wall body's motion, by the boundary label `body`.
    const std::vector<Motion>& bodyMotions() const { return motions_; }
    /// Dynamic bodies (motion rigidBody): their pose from now on, which placeBoundaries()
    /// uses instead of the motion's (the rigid-body integrator sets it each step).
    void setBodyPose(std::size_t body, const RigidPose& pose);

    /// What the fluid does to a wall body: force (N) and torque about a point (N m).
    struct BodyLoad {
        Vec3d force = Vec3d::Zero();
        Vec3d torque = Vec3d::Zero();
    };
    /// The loads on the dynamic bodies (Akinci et al. 2012, eq. 14), the reactions of what
    /// their wall particles do to the fluid: the mirrored pressure m 2 (p_i / rho_i^2) psi_b
    /// grad W_ib from the fluid's `p` and `rho` over the current lists, and the wall
    /// friction as the step's accelerations applied it (recorded then, from the velocities
    /// and lists they used: the step changes both); torques about `centres[body]`. One
    /// entry per body (zero for the others), summed in blocks of a fixed size in a fixed
    /// order, so the same for every thread count.
    std::vector<BodyLoad> bodyLoads(const std::vector<Vec3d>& centres) const;
    bool hasDynamicBodies() const;

    /// rho_i = m sum_j W_ij (j = i included) + sum_b psi_b W_ib (Akinci et al. 2012,
    /// eq. 4), into `rho`. Needs current lists.
    void computeDensities(std::vector<Real>& rho) const;

    /// a = g + viscosity (eq. 8, 2(d+2) nu sum_j V_j (v_ij . x_ij) / (|x_ij|^2 + 0.01 h^2)
    /// grad W_ij) + wall friction + penalty wall force. Needs densities in `rho`.
    void computeNonPressureAccelerations(const std::vector<Real>& rho, sph::VectorField& a) const;

    /// computeNonPressureAccelerations() and addPressureAccelerations() in one sweep over
    /// the pairs (each pair's kernel gradient serves both): the whole acceleration of the
    /// survey's Algorithm 1.
    void computeAccelerations(const std::vector<Real>& rho,
                              const std::vector<Real>& p,
                              sph::VectorField& a) const;

    /// a -= sum_j m (p_i/rho_i^2 + p_j/rho_j^2) grad W_ij + sum_b psi_b 2 (p_i/rho_i^2)
    /// grad W_ib: the symmetric pressure force of eq. (6), the walls receiving the fluid
    /// particle's pressure and density mirrored (p_b = p_i, rho_b = rho_i, so both terms
    /// of the symmetric sum are p_i/rho_i^2; Akinci et al. 2012, eq. 10, keep one).
    void addPressureAccelerations(const std::vector<Real>& p,
                                  const std::vector<Real>& rho,
                                  sph::VectorField& a) const;

    /// rho*_i = rho_i + dt sum_j m (v_i - v_j) . grad W_ij + dt sum_b psi_b (v_i - v_b) .
    /// grad W_ib: the density after a step with velocities `v` (the continuity equation;
    /// the survey's Algorithm 2, line 5).
    void predictDensities(const std::vector<Real>& rho,
                          const sph::VectorField& v,
                          Real dt,
                          std::vector<Real>& rhoPredicted) const;

    /// Symplectic Euler: v += dt a, then the models' velocity corrections (XSPH), then
    /// x += dt v. Uses the fluid's `rho` for the corrections.
    void integrate(const sph::VectorField& a, Real dt);

    /// Adds a model (lib/models): its accelerations join the non-pressure ones, its
    /// velocity corrections run in integrate().
    void addModel(std::unique_ptr<models::FluidModel> model);
    const std::vector<std::unique_ptr<models::FluidModel>>& fluidModels() const { return models_; }
    /// The view the models get.
    models::FluidView view() const;
    /// What a pair sweep reads (PairView.h): the fluid's positions and velocities, the
    /// wall particles' positions, velocities, psi and volumes, the current lists, the mass.
    /// Valid until the lists are rebuilt, the fluid reordered or the walls moved.
    PairView pairs() const;

    /// sum_j |m grad W_ij|^2 (kg^2/m^8) of a particle inside a cubic lattice of the fluid's
    /// spacing: the scale of the diagonal of the pressure equations of IISPH and DFSPH, which
    /// they bound from below with it (the diagonal of a particle whose neighbours crowd
    /// onto it, or sit at the rim of the support, tends to zero).
    Real latticeGradientSum() const;

    /// Largest particle speed, m/s.
    Real maxSpeed() const;
    DensityError densityError(const std::vector<Real>& rho) const;
    /// The average and the largest of `excess` (kg/m^3 or kg/m^3/s, one value >= 0 per
    /// fluid particle) relative to the rest density, in percent. Summed in blocks of a
    /// fixed size in a fixed order, so that the result is the same bits for every thread
    /// count: the iterative solvers stop on it, and a threshold crossed differently would
    /// change their iteration counts and so the state.
    DensityError relativeError(const std::vector<Real>& excess) const;

    /// Fluid particles behind a wall surface now: the kernel-weighted mean over the
    /// boundary neighbours b of (x_i - x_b) . n_b - depth_b, the signed distance to the
    /// wall surface, is negative. Needs current lists (call after updateNeighbours()).
    /// The particles found are also flagged, so leakedEver() counts each particle once.
    long countLeaks();
    long leakedEver() const { return leakedEver_; }

    /// The first particle (lowest index) whose position or velocity is not finite, or
    /// whose speed exceeds `speedLimit` (m/s).
    BlowUp findBlowUp(Real speedLimit) const;

    /// Bytes held by the particle sets, lists and scratch (for the benchmark).
    std::size_t memoryBytes() const;

private:
    void computeBoundaryDepths();
    void setUpPhases();
    std::vector<Motion> motions_;
    bool moving_ = false;
    template <class K>
    void densities(const K& k, std::vector<Real>& rho) const;
    template <class K, bool WithPressure, bool Multiphase>
    void accelerations(const K& k,
                       const std::vector<Real>& rho,
                       const std::vector<Real>* p,
                       sph::VectorField& a) const;
    void addModelAccelerations(const std::vector<Real>& rho, sph::VectorField& a) const;
    /// Friction (true) or mirrored pressure (false) on the dynamic bodies, added to `out`,
    /// torques about the origin.
    template <bool Friction, class K>
    void wallLoads(const K& k, std::vector<BodyLoad>& out) const;
    /// After the accelerations: the friction they gave, for bodyLoads().
    void recordWallFriction() const;
    mutable std::vector<BodyLoad> frictionLoads_;
    std::vector<std::optional<RigidPose>> bodyPoses_;  ///< dynamic bodies' poses, by body
    template <class K>
    void pressure(const K& k,
                  const std::vector<Real>& p,
                  const std::vector<Real>& rho,
                  sph::VectorField& a) const;

    sph::ParticleSet fluid_;
    sph::ParticleSet boundary_;
    sph::Kernel kernel_;
    sph::NeighbourSearch search_;
    FluidSettings settings_;
    std::int64_t step_ = -1;
    std::int64_t particleChanges_ = 0;
    ParticleChangeHook particleChangeHook_;
    bool particleChangesDone_ = false;
    long leakedEver_ = 0;
    mutable std::vector<Real> scratch_;  ///< p / rho^2 per particle
    /// Multiphase only, by phase label: rho0_p / restDensity(); kViscosityFactor times the
    /// harmonic mean of mu_p and mu_q over rho0_p (np x np); the wall friction factor.
    std::vector<Real> densityRatio_;
    bool plainPhases_ = false;  ///< PhaseFormulation::plain with several phases
    std::vector<Real> phaseWeight_;
    std::vector<unsigned char>
        dispersedPhases_;  ///< per phase, 1: dispersed; empty: none  ///< gravity's share per
                           ///< phase: rho0 / carrier's (dispersed)
    std::vector<Real> pairViscosity_;
    std::vector<Real> wallViscosity_;
    mutable std::vector<double> blockSums_;  ///< relativeError(): one sum per block
    mutable std::vector<Real> blockMaxima_;  ///< relativeError(): one maximum per block
    std::vector<std::unique_ptr<models::FluidModel>> models_;
};

}  // namespace spindrift::solvers
