#pragma once

#include "solvers/CachedPairGradients.h"
#include "solvers/DensityTolerance.h"
#include "solvers/PressureSolver.h"
#include "sph/VectorField.h"

#include <cstdint>
#include <vector>

namespace spindrift::solvers {

/// Divergence-free SPH (DFSPH; Bender and Koschier 2015, "Divergence-Free Smoothed
/// Particle Hydrodynamics", SCA; 2017, "Divergence-Free SPH for Incompressible and Viscous
/// Fluids", TVCG 23(3)): two pressure solvers per step, both with the stiffness factor
///
///     alpha_i = rho_i / ( |sum_j m grad W_ij + sum_b psi_b grad W_ib|^2
///                         + sum_j |m grad W_ij|^2 )                       (eq. 12 [BK17])
///
/// with Akinci boundaries that push with the fluid particle's own stiffness in the
/// one-sided form of Akinci et al. 2012, eq. 10 (as SPlisHSPlasH; FluidSystem's symmetric
/// mirror would double the wall term and let the denominator vanish, see the .cpp).
///
/// The constant-density solver (Alg. 3) takes kappa_i = (rho*_i - rho0) alpha_i / dt^2 from the
/// density rho* that the velocities predict and corrects v_i -= dt sum_j m (kappa_i / rho_i +
/// kappa_j / rho_j) grad W_ij (+ the walls), until the average compression is below
/// maxDensityError; the divergence-free solver (Alg. 2) does the same with kappa^v_i = (D rho_i /
/// Dt) alpha_i / dt until the compression rate, times dt, is below maxDivergenceError.
///
/// The step follows the paper's Algorithm 1: non-pressure forces, v* = v + dt a, the
/// density solve on v*, positions, neighbours, densities and alpha at the new positions,
/// the divergence solve on the new velocities. The lists, densities and alpha of a step's
/// end serve the next step's start; on the first step (or after the walls moved) they
/// are computed at the start without reordering the particles, so that a run restarted
/// from a written time reorders at the same steps as one that went on.
///
/// The sweeps: the one over all neighbours after the neighbour update computes the
/// density, alpha, the wall sums and the divergence of the current velocities and caches
/// m grad W_ij per fluid pair; every iteration is then two sweeps over the fluid pairs
/// and none over the walls (their terms are per-particle sums, fixed while the particles
/// stand): the density (rate) the velocities give, its error and the next kappa in one,
/// the velocity correction in the other.
///
/// Usage (`pressureSolver` in system/sphSolution):
///
/// | key                | meaning                                                 | default |
/// |--------------------|---------------------------------------------------------|---------|
/// | type               | DFSPH                                                   |         |
/// | maxDensityError    | compression the density solve stops at, %               | 0.1     |
/// | errorNorm          | average or maximum (over the fluid particles)           | average |
/// | minIterations      | density-solve iterations at least                       | 2       |
/// | maxIterations      | density-solve iterations at most                        | 100     |
/// | divergenceFree     | the divergence-free solve after the positions           | on      |
/// | maxDivergenceError | dt times the average compression rate, % of rho0        | 0.1     |
/// | minIterationsV     | divergence-solve iterations at least                    | 1       |
/// | maxIterationsV     | divergence-solve iterations at most                     | 100     |
/// | warmStart          | both solves start from half the last step's stiffness   | on      |
///
/// The warm starts are kept in the written fluid fields `kappa` (dt^2 times the density
/// solve's summed stiffness, kg/m^3) and `kappaV` (dt times the divergence solve's, kg/m^3),
/// so a restarted run continues bit for bit. `p` is written as (kappa_i + kappa^v_i) rho_i
/// (Pa), the summed stiffness of both solves of the step: the pressure whose symmetric
/// force (eq. 6) they applied together (at rest, both share the work against gravity).
///
/// ```
/// pressureSolver
/// {
///     type               DFSPH;
///     maxDensityError    0.1;
///     divergenceFree     on;
///     maxDivergenceError 0.1;
/// }
/// ```
class DivergenceFreeSolver final : public PressureSolver {
public:
    /// What the solver is told (the table above).
    /// The stopping rule (DensityTolerance: maxDensityError, errorNorm, minIterations,
    /// maxIterations), then this solver's own keys.
    struct Settings : DensityTolerance {
        bool divergenceFree = true;
        double maxDivergenceError = 0.1;  ///< %, dt times the rate
        int minIterationsV = 1;
        int maxIterationsV = 100;
        bool warmStart = true;
    };

    explicit DivergenceFreeSolver(Settings settings);
    /// Reads the table above.
    DivergenceFreeSolver(const Dictionary& dict, const FluidSystem& system);

    std::string type() const override { return "DFSPH"; }
    PressureStats step(FluidSystem& system, Real dt) override;
    std::string describe() const override;

    const Settings& settings() const { return settings_; }
    /// Iterations and the error reached (%, dt times the average rate) of the last step's
    /// divergence solve (0 when it is off).
    int lastDivergenceIterations() const { return divergenceIterations_; }
    double lastDivergenceError() const { return divergenceError_; }

private:
    template <class K>
    void prepare(const K& k, FluidSystem& system, const unsigned char* only = nullptr);
    /// nearMoving_[i] |= whether fluid particle i has a neighbour on a moving wall in the
    /// current lists (all of them false first when `reset`).
    void markNearMovingWalls(const FluidSystem& system, bool reset);
    template <bool Predicted>
    void densityRates(const FluidSystem& system, Real dt);
    template <bool Predicted>
    void correctVelocities(FluidSystem& system, Real dt);
    void densitySolve(FluidSystem& system, Real dt, PressureStats& stats);
    void divergenceSolve(FluidSystem& system, Real dt);

    Settings settings_;
    bool prepared_ = false;  ///< lists, densities, alpha, sums are of the current positions
    const FluidSystem* preparedFor_ = nullptr;
    std::int64_t preparedChanges_ = -1;  ///< the system's particleChanges() at prepare()
    std::int64_t preparedUpdate_ = -1;   ///< the search's update count at prepare()
    int divergenceIterations_ = 0;
    double divergenceError_ = 0;

    CachedPairGradients gradients_;          ///< of the current positions
    std::vector<unsigned char> nearMoving_;  ///< near a moving wall, before or after it moved
    std::vector<Real> wallRate_;             ///< sum_b psi_b v_b . grad W_ib, kg/m^3/s
    std::vector<Real> alpha_;                ///< rho_i over the sums of eq. (12), m^5/kg
    std::vector<Real> rate_;                 ///< D rho / Dt of the current velocities, kg/m^3/s
    std::vector<Real> q_;                    ///< kappa_i / rho_i of the current correction
    std::vector<Real> kappaSum_;             ///< summed kappa of the current solve
    std::vector<Real> excess_;               ///< per particle error, kg/m^3 (or kg/m^3/s)
};

}  // namespace spindrift::solvers
