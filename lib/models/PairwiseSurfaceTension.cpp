#include "models/PairwiseSurfaceTension.h"

#include "core/Parallel.h"
#include "models/LatticeTension.h"

#include <cmath>
#include <sstream>

namespace spindrift::models {

PairwiseSurfaceTension::PairwiseSurfaceTension(const Dictionary& dict)
    : sigma_(static_cast<Real>(dict.getCheck<double>(
          "sigma", [](double v) { return v >= 0 && std::isfinite(v); }, "a tension >= 0 (N/m)"))) {}

double PairwiseSurfaceTension::tensionPerStrength(double range, double spacing) {
    const PairwiseShape shape(static_cast<Real>(range));
    return latticeTensionPerStrength([&](double r) { return shape.potential(r); }, range, spacing);
}

double PairwiseSurfaceTension::strength(double range, double spacing) const {
    return sigma_ / tensionPerStrength(range, spacing);
}

template <class K>
void PairwiseSurfaceTension::apply(const K& k,
                                   const FluidView& view,
                                   std::span<const Real> rho,
                                   sph::VectorField& a) const {
    (void)rho;
    const auto n = static_cast<std::int64_t>(view.fluid.size());
    const PairwiseShape shape(k.support());
    // a_i = F / m_i; s from sigma at the case's own spacing and support, once per sweep.
    const Real s = static_cast<Real>(strength(k.support(), view.spacing)) / view.mass;
    const auto& x = view.fluid.positions();
    const Real *X = x.x(), *Y = x.y(), *Z = x.z();
    const auto& lists = view.search.fluidNeighbours();
    const std::int64_t* off = lists.offsets().data();
    const Index* idx = lists.indices().data();
    Real *AX = a.x(), *AY = a.y(), *AZ = a.z();
    parallelFor(0, n, [&](std::int64_t i) {
        const Real xi = X[i], yi = Y[i], zi = Z[i];
        Real sx = 0, sy = 0, sz = 0;
        for (std::int64_t t = off[i]; t < off[i + 1]; ++t) {
            const Index j = idx[t];
            const Real dx = xi - X[j], dy = yi - Y[j], dz = zi - Z[j];
            const Real r = std::sqrt(dx * dx + dy * dy + dz * dz);
            if (r > 0) {
                const Real f = shape.phi(r) / r;
                sx += f * dx;
                sy += f * dy;
                sz += f * dz;
            }
        }
        AX[i] += s * sx;
        AY[i] += s * sy;
        AZ[i] += s * sz;
    });
}

void PairwiseSurfaceTension::addAccelerations(const FluidView& view,
                                              std::span<const Real> rho,
                                              sph::VectorField& a) const {
    if (sigma_ <= 0) {
        return;
    }
    std::visit([&](const auto& k) { apply(k, view, rho, a); }, view.kernel);
}

std::string PairwiseSurfaceTension::describe() const {
    std::ostringstream s;
    s << "pairwise (sigma " << sigma_ << " N/m)";
    return s.str();
}

}  // namespace spindrift::models
