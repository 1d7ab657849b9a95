#include "solvers/EquationOfState.h"

#include "core/Parallel.h"

#include <cmath>
#include <sstream>

namespace spindrift::solvers {

namespace {

// x^n by repeated squaring: exact to rounding and several times faster than std::pow for
// the gamma = 7 used for water.
inline Real integerPower(Real x, int n) {
    Real result = 1;
    Real base = x;
    while (n > 0) {
        if (n & 1) {
            result *= base;
        }
        base *= base;
        n >>= 1;
    }
    return result;
}

template <class F>
void mapPressures(std::span<const Real> rho, std::span<Real> p, F&& f) {
    parallelFor(0, static_cast<std::int64_t>(rho.size()),
                [&](std::int64_t i) { p[i] = f(rho[i]); });
}

}  // namespace

TaitEquationOfState::TaitEquationOfState(Real restDensity, Real k, Real gamma, bool clampNegative)
    : EquationOfState(restDensity, clampNegative), k_(k), gamma_(gamma), integerGamma_(0) {
    if (gamma == std::round(gamma) && gamma >= 1 && gamma <= 16) {
        integerGamma_ = static_cast<int>(gamma);
    }
}

Real TaitEquationOfState::pressure(Real rho) const {
    const Real ratio = rho / restDensity();
    const Real power =
        integerGamma_ > 0 ? integerPower(ratio, integerGamma_) : std::pow(ratio, gamma_);
    return clamped(k_ * (power - Real(1)));
}

void TaitEquationOfState::pressures(std::span<const Real> rho, std::span<Real> p) const {
    mapPressures(rho, p, [this](Real r) { return pressure(r); });
}

Real TaitEquationOfState::soundSpeed() const {
    return std::sqrt(k_ * gamma_ / restDensity());
}

std::string TaitEquationOfState::describeStiffness() const {
    std::ostringstream s;
    s << "k = " << k_ << " Pa, gamma = " << gamma_;
    return s.str();
}

LinearEquationOfState::LinearEquationOfState(Real restDensity,
                                             Real k,
                                             bool clampNegative,
                                             Form form)
    : EquationOfState(restDensity, clampNegative)
    , k_(k)
    , form_(form)
    , slope_(form == Form::absolute ? k : k / restDensity) {}

Real LinearEquationOfState::pressure(Real rho) const {
    return clamped(slope_ * (rho - restDensity()));
}

void LinearEquationOfState::pressures(std::span<const Real> rho, std::span<Real> p) const {
    mapPressures(rho, p, [this](Real r) { return pressure(r); });
}

Real LinearEquationOfState::soundSpeed() const {
    return std::sqrt(slope_);
}

std::string LinearEquationOfState::describeStiffness() const {
    std::ostringstream s;
    s << "k = " << k_ << (form_ == Form::absolute ? " m^2/s^2" : " Pa");
    return s.str();
}

}  // namespace spindrift::solvers
