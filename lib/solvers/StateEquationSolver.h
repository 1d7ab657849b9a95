#pragma once

#include "solvers/EquationOfState.h"
#include "solvers/PressureSolver.h"
#include "sph/VectorField.h"

#include <memory>
#include <vector>

namespace spindrift::solvers {

/// State-equation SPH (SESPH), the survey's Algorithm 1 (Ihmsen et al. 2014, section 3.1;
/// Becker and Teschner 2007): density from the neighbours, pressure from an equation of
/// state (EquationOfState: Tait's eq. 9, `k (rho - rho0)` or `k (rho/rho0 - 1)`), forces
/// from the symmetric pressure gradient (eq. 6), viscosity and gravity, symplectic Euler.
///
/// With `splitting on`, Algorithm 2: the non-pressure forces act first, the density that
/// the resulting velocities would produce is predicted with the continuity equation, and
/// the pressure comes from that predicted density, which lets the pressure react to the
/// compression gravity and viscosity are about to cause rather than one step late.
///
/// Weakly compressible fluids are stable for steps below the acoustic CFL limit
/// `dt <= lambda d / (c + |v|max)` (Monaghan 1992), c the equation's speed of sound, which
/// maxDeltaT() returns.
///
/// Usage (`pressureSolver` in system/sphSolution):
///
/// | key                           | meaning                                          | default |
/// |-------------------------------|--------------------------------------------------|---------|
/// | type                          | SESPH                                            |         |
/// | splitting                     | Algorithm 2 instead of Algorithm 1               | off     |
/// | acousticCfl                   | lambda of the acoustic limit                     | 0.4     |
/// | equationOfState/type          | tait, linear, linearRatio                        | tait    |
/// | equationOfState/k             | stiffness (Pa; linear: m^2/s^2), (0, 1e15]       | k or c  |
/// | equationOfState/soundSpeed    | c (m/s) in (0, 15000], instead of k (see below)  | k or c  |
/// | equationOfState/gamma         | Tait exponent, in (0, 15]                        | 7       |
/// | equationOfState/clampNegative | negative pressures set to zero                   | on      |
///
/// With soundSpeed c, k = rho0 c^2 / gamma (tait), c^2 (linear) or rho0 c^2 (linearRatio).
///
/// ```
/// pressureSolver
/// {
///     type            SESPH;
///     splitting       off;
///     equationOfState { type tait; soundSpeed 40; gamma 7; }
/// }
/// ```
class StateEquationSolver final : public PressureSolver {
public:
    StateEquationSolver(std::unique_ptr<EquationOfState> eos, bool splitting, double acousticCfl);
    /// Reads the table above.
    StateEquationSolver(const Dictionary& dict, const FluidSystem& system);

    std::string type() const override { return "SESPH"; }
    PressureStats step(FluidSystem& system, Real dt) override;
    double maxDeltaT(const FluidSystem& system) const override;
    std::string describe() const override;
    bool carriesDensityRatios() const override { return true; }

    const EquationOfState& equationOfState() const { return *eos_; }
    bool splitting() const { return splitting_; }

    /// Reads an `equationOfState` dictionary for fluid of rest density `rho0` (kg/m^3).
    static std::unique_ptr<EquationOfState> readEquationOfState(const Dictionary& d, double rho0);

private:
    std::unique_ptr<EquationOfState> eos_;
    bool splitting_ = false;
    double acousticCfl_ = 0.4;
    sph::VectorField predictedVelocity_;
    std::vector<Real> predictedDensity_;
};

}  // namespace spindrift::solvers
