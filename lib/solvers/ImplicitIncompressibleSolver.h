#pragma once

#include "solvers/CachedPairGradients.h"
#include "solvers/DensityTolerance.h"
#include "solvers/PressureSolver.h"
#include "sph/VectorField.h"

#include <vector>

namespace spindrift::solvers {

/// Implicit incompressible SPH (IISPH; Ihmsen et al. 2014, "Implicit Incompressible SPH",
/// TVCG 20(3); the survey's section 3.3): the pressure Poisson equation discretised with
/// the symmetric pressure force (eq. 6) and the continuity equation, solved matrix free by
/// relaxed Jacobi, eq. (14) of the IISPH paper:
///
///     p_i <- (1 - omega) p_i + omega (rho0 - rho_adv,i - sum_i) / a_ii,
///
/// rho_adv the density predicted from the velocities after the non-pressure forces, a_ii
/// the diagonal of the system and sum_i the coupling to the neighbours' pressures, from
/// the displacements d_ii p_i + sum_j d_ij p_j = dt^2 a_p,i.
///
/// Boundaries are Akinci et al. (2012) particles, included everywhere the fluid
/// neighbours are: in the density predictor (the walls' velocity), in d_ii and a_ii, and
/// in the pressure acceleration, where they push with the fluid particle's own pressure
/// (p_b = p_i) in Akinci's one-sided form -m psi_b p_i / rho_i^2 grad W_ib (eq. 10). That
/// is half of FluidSystem's symmetric mirror: with the mirror's factor 2 the diagonal a_ii
/// vanishes for particles whose fluid gradient sum opposes and outweighs the walls' (see
/// the .cpp), and the Jacobi update divides by it.
///
/// Per step: neighbours, densities, non-pressure accelerations, one set-up sweep that
/// caches m grad W_ij per fluid pair and computes rho_adv, d_ii, a_ii and the walls'
/// gradient sums (which take the walls out of the iterations altogether), then per
/// iteration two sweeps over the fluid pairs and none over the walls: (1) the pressure
/// displacements D_i = d_ii p_i + sum_j d_ij p_j; (2) the density the pressures give,
/// rho_i = rho_adv,i + sum_j m (D_i - D_j) . grad W_ij + sum_b psi_b D_i . grad W_ib, its
/// error, and the next Jacobi pressure, all in one sweep. The iteration stops on the
/// pressures whose density error was measured, so their D is the pressure acceleration
/// dt^2 a_p of the step and no further force sweep is needed.
///
/// Usage (`pressureSolver` in system/sphSolution):
///
/// | key             | meaning                                                  | default |
/// |-----------------|----------------------------------------------------------|---------|
/// | type            | IISPH                                                    |         |
/// | maxDensityError | tolerance on the density error, % of rho0                | 0.1     |
/// | errorNorm       | average or maximum (over the fluid particles)            | average |
/// | minIterations   | iterations at least                                      | 2       |
/// | maxIterations   | iterations at most (then the step goes on unconverged)   | 100     |
/// | omega           | Jacobi relaxation, 0 < omega <= 1                        | 0.5     |
/// | warmStart       | start from half the last step's pressure (the `p` field) | on      |
/// | clampPressure   | negative pressures set to zero in every iteration        | on      |
///
/// The density error is the compression max(rho - rho0, 0) / rho0 with clampPressure on
/// (a free surface's deficit is no error), |rho - rho0| / rho0 with it off (the solver
/// then pulls the surface in too). The warm start reads the fluid's written `p`, so a run
/// restarted from a written time continues bit for bit.
///
/// ```
/// pressureSolver
/// {
///     type            IISPH;
///     maxDensityError 0.1;
///     errorNorm       average;
///     minIterations   2;
///     maxIterations   100;
///     omega           0.5;
/// }
/// ```
class ImplicitIncompressibleSolver final : public PressureSolver {
public:
    /// What the solver is told (the table above).
    /// The stopping rule (DensityTolerance: maxDensityError, errorNorm, minIterations,
    /// maxIterations), then this solver's own keys.
    struct Settings : DensityTolerance {
        double omega = 0.5;
        bool warmStart = true;
        bool clampPressure = true;
    };

    explicit ImplicitIncompressibleSolver(Settings settings);
    /// Reads the table above.
    ImplicitIncompressibleSolver(const Dictionary& dict, const FluidSystem& system);

    std::string type() const override { return "IISPH"; }
    PressureStats step(FluidSystem& system, Real dt) override;
    std::string describe() const override;

    const Settings& settings() const { return settings_; }

private:
    template <class K>
    void setUp(const K& k, FluidSystem& system, Real dt);
    void displacements(const FluidSystem& system);
    void densitiesAndPressures(const FluidSystem& system);

    Settings settings_;
    CachedPairGradients gradients_;  ///< of the current step's positions
    // Per fluid particle.
    sph::VectorField D_;        ///< dt^2 a_p of the current pressures, m
    std::vector<Real> aii_;     ///< a_ii, (kg/m^3)/Pa
    std::vector<Real> rhoAdv_;  ///< kg/m^3
    std::vector<Real> w_;       ///< dt^2 / rho_i^2
    std::vector<Real> wp_;      ///< w_i p_i of the current pressures
    std::vector<Real> pNext_;   ///< the next Jacobi iterate, Pa
    std::vector<Real> wpNext_;  ///< w_i of it
    std::vector<Real> excess_;  ///< per particle density error, kg/m^3
};

}  // namespace spindrift::solvers
