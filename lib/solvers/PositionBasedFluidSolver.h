#pragma once

#include "solvers/DensityTolerance.h"
#include "solvers/PressureSolver.h"
#include "sph/VectorField.h"

#include <string>
#include <vector>

namespace spindrift::solvers {

/// Position based fluids (PBF; Macklin and Mueller 2013): incompressibility as a density
/// constraint per particle, `C_i = rho_i / rho0 - 1`, solved on the predicted positions by
/// Jacobi iterations of position corrections, then velocities from the positions moved.
///
/// Per step: v* = v + dt g, x* = x + dt v*; the neighbour search on x*; then, until the
/// density error is below the tolerance (or maxIterations corrections), the constraint
/// multipliers (eq. 11, with the relaxation epsilon of the constraint-force mixing)
///
///     lambda_i = -C_i / (sum_k |grad_k C_i|^2 + epsilon D0)
///
/// and the position corrections (eqs. 12-14, with the tensile-instability term s_corr as
/// an option)
///
///     dx_i = (m / rho0) sum_j (lambda_i + lambda_j + s_corr) gradW_ij
///            + (1 / rho0) sum_b psi_b lambda_i gradW_ib,
///     s_corr = -k (W_ij / W(deltaQ H))^n / D0;
///
/// then v = (x* - x) / dt, the other non-pressure accelerations (viscosity eq. 8, wall
/// friction, models) as a velocity change, vorticity confinement (eqs. 15-16) and
/// XSPH viscosity (eq. 17) as options, and the models' velocity corrections.
///
/// Units: D0 = sum_k |grad_k C|^2 of a prototype particle with a full lattice
/// neighbourhood (1/m^2), so that `relaxation` and `k` are dimensionless (fractions of a
/// unit constraint) whatever the spacing. Akinci boundary particles (psi_b = rho0 V_b)
/// count in the constraint density and its gradient at i and receive no correction. C is
/// clamped at zero, as the suite's density error is: a free surface's deficit is not a
/// violation, so PBF has no tensile pressures to clump from and s_corr is off by
/// default. The written `p` is the pressure whose symmetric force (eq. 6, walls mirrored)
/// moves the particles by the step's corrections, to first order: the dx_i above is dt^2
/// times that force's acceleration for p_i = -rho0 lambda_i / dt^2, so p_i = -rho0 sum_k
/// lambda_i^k / dt^2 over the iterations k that were applied (s_corr left out: it is no
/// pressure); `rho` is the density of the final positions (the one checked).
///
/// Sweeps: one neighbour search per step (on the predicted positions); per iteration two
/// sweeps over the pairs (lambda with the density, corrections), plus one more density
/// sweep to check the last correction; after the iterations one sweep for the non-pressure
/// accelerations, two for vorticity confinement and one for XSPH when they are on.
///
/// Usage (`pressureSolver` in system/sphSolution):
///
/// | key                | meaning                                                  | default |
/// |--------------------|----------------------------------------------------------|---------|
/// | type               | PBF                                                      |         |
/// | maxDensityError    | tolerance, % of rho0                                     | 0.1     |
/// | errorNorm          | average or maximum                                       | average |
/// | minIterations      | at least this many corrections per step                  | 2       |
/// | maxIterations      | at most this many                                        | 100     |
/// | relaxation         | epsilon of eq. (11), in units of D0                      | 1e-4    |
/// | tensileInstability | the s_corr term of eq. (14)                              | off     |
/// | k                  | its strength, in units of a unit constraint              | 0.1     |
/// | n                  | its exponent                                             | 4       |
/// | deltaQ             | its reference distance, as a fraction of the support H   | 0.2     |
/// | xsph               | c of XSPH viscosity (eq. 17); 0: off                     | 0       |
/// | vorticity          | vorticity confinement (eq. 16)                           | off     |
/// | epsilon            | its strength, m/s (a = epsilon N x omega)                | 0.01    |
///
/// ```
/// pressureSolver { type PBF; maxDensityError 0.1; maxIterations 100; relaxation 1e-4;
///                  tensileInstability on; k 0.1; n 4; deltaQ 0.2; xsph 0.01;
///                  vorticity on; epsilon 0.01; }
/// ```
class PositionBasedFluidSolver final : public PressureSolver {
public:
    /// The stopping rule (DensityTolerance: maxDensityError, errorNorm, minIterations,
    /// maxIterations), then this solver's own keys.
    struct Settings : DensityTolerance {
        double relaxation = 1e-4;
        bool tensileInstability = false;
        double k = 0.1;
        double n = 4;
        double deltaQ = 0.2;
        double xsph = 0;
        bool vorticity = false;
        double epsilon = 0.01;  ///< m/s
    };

    PositionBasedFluidSolver(const Settings& settings, const FluidSystem& system);
    /// Reads the table above.
    PositionBasedFluidSolver(const Dictionary& dict, const FluidSystem& system);

    std::string type() const override { return "PBF"; }
    PressureStats step(FluidSystem& system, Real dt) override;
    std::string describe() const override;

    const Settings& settings() const { return settings_; }
    /// D0 (1/m^2): sum_k |grad_k C|^2 of the prototype particle.
    double prototypeGradientNorm() const { return d0_; }

private:
    template <class K>
    void multipliers(const K& kernel, const FluidSystem& system);
    template <class K>
    void corrections(const K& kernel, const FluidSystem& system);
    template <class K>
    void vorticity(const K& kernel, FluidSystem& system, Real dt);
    template <class K>
    void xsph(const K& kernel, FluidSystem& system);

    Settings settings_;
    double d0_ = 0;
    std::vector<Real> lambda_;
    std::vector<Real> lambdaSum_;  ///< sum of the applied lambda_i this step
    std::vector<Real> density_;
    std::vector<Real> scratch_;
    sph::VectorField delta_;
    sph::VectorField omega_;
};

}  // namespace spindrift::solvers
