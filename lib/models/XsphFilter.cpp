#include "models/XsphFilter.h"

#include "core/Parallel.h"

#include <cmath>
#include <sstream>
#include <utility>

namespace spindrift::models {

XsphFilter::XsphFilter(const Dictionary& dict)
    : epsilon_(static_cast<Real>(dict.getCheckOrDefault<double>(
          "epsilon", 0.05, [](double e) { return e >= 0 && e <= 1; }, "a number in [0, 1]"))) {}

template <class K>
void XsphFilter::apply(const K& k,
                       const FluidView& view,
                       std::span<const Real> rho,
                       sph::VectorField& u) {
    const auto n = static_cast<std::int64_t>(view.fluid.size());
    corrected_.resize(view.fluid.size());
    const auto& x = view.fluid.positions();
    const Real *X = x.x(), *Y = x.y(), *Z = x.z();
    const Real *UX = u.x(), *UY = u.y(), *UZ = u.z();
    Real *OX = corrected_.x(), *OY = corrected_.y(), *OZ = corrected_.z();
    const auto& lists = view.search.fluidNeighbours();
    const std::int64_t* off = lists.offsets().data();
    const Index* idx = lists.indices().data();
    const Real scale = 2 * epsilon_ * view.mass;
    // With a dispersed phase (bubbles), pairs across it are left to its drag.
    const bool split = !view.dispersed.empty();
    const Index* phase = split ? view.fluid.label("phase").data() : nullptr;
    const unsigned char* dispersed = view.dispersed.data();
    parallelFor(0, n, [&](std::int64_t i) {
        const Real xi = X[i], yi = Y[i], zi = Z[i];
        const Real ui = UX[i], vi = UY[i], wi = UZ[i];
        const Real rhoi = rho[i];
        const unsigned char own = split ? dispersed[phase[i]] : 0;
        Real sx = 0, sy = 0, sz = 0;
        for (std::int64_t s = off[i]; s < off[i + 1]; ++s) {
            const Index j = idx[s];
            if (split && dispersed[phase[j]] != own) {
                continue;
            }
            const Real dx = xi - X[j], dy = yi - Y[j], dz = zi - Z[j];
            const Real w = k.W(std::sqrt(dx * dx + dy * dy + dz * dz)) / (rhoi + rho[j]);
            sx += w * (UX[j] - ui);
            sy += w * (UY[j] - vi);
            sz += w * (UZ[j] - wi);
        }
        OX[i] = ui + scale * sx;
        OY[i] = vi + scale * sy;
        OZ[i] = wi + scale * sz;
    });
    std::swap(u, corrected_);
}

void XsphFilter::correctVelocities(const FluidView& view,
                                   std::span<const Real> rho,
                                   sph::VectorField& u) {
    if (epsilon_ <= 0) {
        return;
    }
    std::visit([&](const auto& k) { apply(k, view, rho, u); }, view.kernel);
}

std::string XsphFilter::describe() const {
    std::ostringstream s;
    s << "xsph (epsilon " << epsilon_ << ")";
    return s.str();
}

}  // namespace spindrift::models
