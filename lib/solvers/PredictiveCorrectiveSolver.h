#pragma once

#include "solvers/DensityTolerance.h"
#include "solvers/FluidSystem.h"
#include "solvers/PressureSolver.h"
#include "sph/VectorField.h"

#include <span>
#include <string>
#include <vector>

namespace spindrift::solvers {

/// The iterative equation-of-state solver of the survey's Algorithm 3 (Ihmsen et al. 2014,
/// section 3.2): non-pressure accelerations first, then, until the density error of the
/// predicted state is below the tolerance, predict velocities and positions with the
/// current pressure force, compute the density at the predicted positions (with the
/// neighbour lists of the step), and accumulate pressure `p_i += k_i (rho*_i - rho0)`
/// (never below zero). The step ends in the predicted state that passed the check, so the
/// reported density error is that of the positions the step writes.
///
/// The two members of the family differ in the stiffness k_i only:
///
/// - `PCISPH` (Solenthaler and Pajarola 2009, eq. 11 of the survey): one k for all
///   particles from a prototype particle with a full neighbourhood on the lattice of the
///   particle spacing, `k = rho0^2 / (2 dt^2 m^2 (|sum_j gradW_ij|^2 + sum_j |gradW_ij|^2))`,
///   the response of its predicted density to its own pressure when its neighbours carry the
///   same. Computed once from the kernel and the spacing (stiffnessTimesDt2()).
/// - `LPSPH` (He et al. 2012, local Poisson SPH; the local stiffness of the survey's eq. 12):
///   the pressure that the pressure Poisson equation `lap p = (rho* - rho0) / dt^2` gives
///   at a particle when it is solved locally, over the kernel support with p = 0 on its
///   rim, for a density error uniform across it: the Green's function of that ball,
///   `G(r) = (1/r - 1/H) / (4 pi)`, integrated over the support, discretised as the SPH sum
///   over the neighbours (`k_i dt^2 = sum_j V G(r_ij) + sum_b V_b G(r_ib) + (a^2/2 - a^3/(3H))`
///   with the rest volume V = m / rho0, the last term the particle's own sphere of volume V,
///   radius a, where G is singular). Fewer neighbours (a free surface) give a smaller,
///   local stiffness; wall particles count with their volume V_b, as fluid would. This is
///   our reading of He et al.'s integral form reduced to a per-particle stiffness, as the
///   survey's Algorithm 3 uses it; on the interior lattice of a cubic spline with H = 2
///   spacings it is 0.54 of PCISPH's k.
///
/// Pressure forces are the symmetric ones of eq. (6) with rho0 in place of the densities
/// (as eq. 11 assumes), walls receiving each particle's pressure mirrored (Akinci et al.
/// 2012), through FluidSystem::addPressureAccelerations(). Each step starts from zero
/// pressure, as in the paper: started from the last step's pressure, the accumulation acts
/// as an integral controller on the density and a column at rest bounces (tried: speeds
/// of 0.15 m/s in a 25 cm column, against 0.015 m/s from zero). The solver keeps no state
/// between steps. A step that reaches maxIterations ends in the pressure of the smallest
/// error it saw (one more prediction), not the last: where the iteration stopped
/// converging (a thin slab's wall layers, docs/sphSolve.md) the last one is wound up.
///
/// Per step: the neighbour search, one density sweep, one non-pressure sweep (LPSPH: one
/// more for k_i); per iteration two sweeps over the pairs (pressure acceleration, predicted
/// density) and two over the particles (prediction, pressure update). The written `rho`
/// is the predicted density of the final positions, `p` the pressure that moved them there.
///
/// Usage (`pressureSolver` in system/sphSolution):
///
/// | key             | meaning                                                  | default |
/// |-----------------|----------------------------------------------------------|---------|
/// | type            | PCISPH or LPSPH                                          |         |
/// | maxDensityError | tolerance on the density error, % of rho0                | 0.1     |
/// | errorNorm       | average or maximum (of max(rho* - rho0, 0) / rho0)       | average |
/// | minIterations   | at least this many density predictions per step          | 3       |
/// | maxIterations   | at most this many                                        | 100     |
///
/// ```
/// pressureSolver { type PCISPH; maxDensityError 0.1; errorNorm average; minIterations 3;
///                  maxIterations 100; }
/// ```
class PredictiveCorrectiveSolver final : public PressureSolver {
public:
    enum class Stiffness {
        prototype,     ///< PCISPH, eq. (11)
        localPoisson,  ///< LPSPH, eq. (12)
    };
    /// The stopping rule (DensityTolerance; at least 3 iterations by default), then the
    /// stiffness.
    struct Settings : DensityTolerance {
        Settings() { minIterations = 3; }
        Stiffness stiffness = Stiffness::prototype;
    };

    PredictiveCorrectiveSolver(const Settings& settings, const FluidSystem& system);
    /// Reads the table above; `stiffness` comes from the type the registry was asked for.
    PredictiveCorrectiveSolver(const Dictionary& dict,
                               const FluidSystem& system,
                               Stiffness stiffness);

    std::string type() const override;
    PressureStats step(FluidSystem& system, Real dt) override;
    std::string describe() const override;

    const Settings& settings() const { return settings_; }
    /// PCISPH's k times dt^2 (m^2) for this system's kernel, spacing, mass and rho0.
    double stiffnessTimesDt2() const { return prototypeK_; }
    /// The per-particle stiffness of the last step (Pa m^3/kg = m^2/s^2), by fluid index.
    const std::vector<Real>& stiffness() const { return k_; }

    /// k dt^2 of eq. (11) (m^2) for a prototype particle whose neighbours fill the cubic
    /// lattice of `spacing` (m) within the support of `kernel`.
    static double prototypeStiffness(const sph::Kernel& kernel,
                                     double spacing,
                                     double mass,
                                     double restDensity);

    /// The density error of `rho` as FluidSystem::densityError() defines it (max(rho - rho0,
    /// 0) / rho0 in %, average and maximum), summed in fixed blocks so that the result, and
    /// so every convergence decision, is the same for every thread count.
    static DensityError densityError(std::span<const Real> rho, Real restDensity);

private:
    template <class K>
    void predictDensities(const K& kernel, const FluidSystem& system);
    template <class K>
    void localStiffness(const K& kernel, const FluidSystem& system, Real dt);

    Settings settings_;
    double prototypeK_ = 0;
    std::vector<Real> k_;
    std::vector<Real> rhoPredicted_;
    std::vector<Real> bestPressure_;   ///< the pressure of the smallest error this step
    std::vector<Real> restDensities_;  ///< rho0 per particle, the densities of eq. (11)
    sph::VectorField accelerationNonPressure_;
    sph::VectorField acceleration_;
    sph::VectorField velocityPredicted_;
    sph::VectorField positionPredicted_;
};

}  // namespace spindrift::solvers
