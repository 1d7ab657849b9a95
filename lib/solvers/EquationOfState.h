#pragma once

#include "core/Types.h"

#include <memory>
#include <span>
#include <string>

namespace spindrift::solvers {

/// Pressure from density for state-equation SPH (the survey's section 3.1, Ihmsen et al.
/// 2014): weakly compressible fluids whose pressure rises steeply as a particle is
/// compressed. Each model is one scalar function p(rho); `pressures` maps a whole array in
/// one virtual call so that the choice is made once per loop, not once per particle.
///
/// Negative pressures (rho < rho0, as at a free surface where the density sum is
/// truncated) attract particles and clump them; `clampNegative` sets them to zero, as
/// Becker and Teschner (2007) do.
class EquationOfState {
public:
    EquationOfState(Real restDensity, bool clampNegative)
        : rho0_(restDensity), clamp_(clampNegative) {}
    virtual ~EquationOfState() = default;

    /// p(rho) in Pa for one density in kg/m^3 (clamped when so configured).
    virtual Real pressure(Real rho) const = 0;

    /// `p[i] = pressure(rho[i])` for every i; `rho` and `p` have one entry per particle.
    virtual void pressures(std::span<const Real> rho, std::span<Real> p) const = 0;

    /// Speed of sound sqrt(dp/drho) at the rest density, m/s: the time-step bound of
    /// weakly compressible SPH (Monaghan 1992) and the scale of the density error.
    virtual Real soundSpeed() const = 0;

    /// The keyword that selects this model in `system/sphSolution`.
    virtual std::string type() const = 0;
    /// Its stiffness parameters with units, for the log ("k = 1e5 Pa, gamma = 7").
    virtual std::string describeStiffness() const = 0;

    Real restDensity() const { return rho0_; }
    bool clampsNegative() const { return clamp_; }

protected:
    Real clamped(Real p) const { return clamp_ && p < Real(0) ? Real(0) : p; }

private:
    Real rho0_;
    bool clamp_;
};

/// Tait's equation (the survey's eq. 9; Becker and Teschner 2007):
/// `p = k ((rho / rho0)^gamma - 1)`, with stiffness k in Pa and exponent gamma (7 for water).
/// Keyword `tait`.
class TaitEquationOfState final : public EquationOfState {
public:
    TaitEquationOfState(Real restDensity, Real k, Real gamma, bool clampNegative);

    Real pressure(Real rho) const override;
    void pressures(std::span<const Real> rho, std::span<Real> p) const override;
    /// c = sqrt(k gamma / rho0).
    Real soundSpeed() const override;
    std::string type() const override { return "tait"; }
    std::string describeStiffness() const override;

    Real stiffness() const { return k_; }
    Real exponent() const { return gamma_; }

private:
    Real k_;
    Real gamma_;
    int integerGamma_;  ///< gamma when it is a small whole number (repeated products), else 0
};

/// The two linear laws, one slope apart: `linear`, p = k (rho - rho0) (the ideal-gas-like law
/// of Desbrun and Gascuel 1996 and Mueller et al. 2003, k in m^2/s^2, a squared sound speed),
/// and `linearRatio`, p = k (rho / rho0 - 1) (Tait's equation with gamma = 1, so that k keeps
/// Tait's units, Pa, and meaning).
class LinearEquationOfState final : public EquationOfState {
public:
    enum class Form { absolute, ratio };

    LinearEquationOfState(Real restDensity, Real k, bool clampNegative, Form form = Form::absolute);

    Real pressure(Real rho) const override;
    void pressures(std::span<const Real> rho, std::span<Real> p) const override;
    /// c = sqrt(dp / drho) = sqrt(k) or sqrt(k / rho0).
    Real soundSpeed() const override;
    std::string type() const override { return form_ == Form::absolute ? "linear" : "linearRatio"; }
    std::string describeStiffness() const override;

    /// k as given, in m^2/s^2 (absolute) or Pa (ratio).
    Real stiffness() const { return k_; }

private:
    Real k_;
    Form form_;
    Real slope_;  ///< dp / drho, m^2/s^2
};

}  // namespace spindrift::solvers
