#include "models/AkinciSurfaceTension.h"

#include "core/Parallel.h"

#include <cmath>
#include <sstream>

namespace spindrift::models {

namespace {

bool finiteNonNegative(double v) {
    return v >= 0 && std::isfinite(v);
}

}  // namespace

AkinciSurfaceTension::AkinciSurfaceTension(const Dictionary& dict)
    : gamma_(static_cast<Real>(dict.getCheck<double>("gamma", finiteNonNegative, "a number >= 0")))
    , beta_(static_cast<Real>(
          dict.getCheckOrDefault<double>("beta", 0.0, finiteNonNegative, "a number >= 0"))) {}

template <class K>
void AkinciSurfaceTension::apply(const K& k,
                                 const FluidView& view,
                                 std::span<const Real> rho,
                                 sph::VectorField& a) const {
    const auto n = static_cast<std::int64_t>(view.fluid.size());
    const Real H = k.support();
    const AkinciSplines spline(H);
    const Real m = view.mass;
    const Real rho0 = view.restDensity;
    const auto& x = view.fluid.positions();
    const Real *X = x.x(), *Y = x.y(), *Z = x.z();
    const auto& lists = view.search.fluidNeighbours();
    const std::int64_t* off = lists.offsets().data();
    const Index* idx = lists.indices().data();

    // n_i = H sum_j m / rho_j grad W_ij: zero inside, about 1 / (the surface's reach) at it.
    normals_.resize(view.fluid.size());
    Real *NX = normals_.x(), *NY = normals_.y(), *NZ = normals_.z();
    parallelFor(0, n, [&](std::int64_t i) {
        const Real xi = X[i], yi = Y[i], zi = Z[i];
        Real sx = 0, sy = 0, sz = 0;
        for (std::int64_t s = off[i]; s < off[i + 1]; ++s) {
            const Index j = idx[s];
            const Real dx = xi - X[j], dy = yi - Y[j], dz = zi - Z[j];
            const Real g = k.gradFactor(std::sqrt(dx * dx + dy * dy + dz * dz)) / rho[j];
            sx += g * dx;
            sy += g * dy;
            sz += g * dz;
        }
        NX[i] = H * m * sx;
        NY[i] = H * m * sy;
        NZ[i] = H * m * sz;
    });

    const auto& walls = view.boundary;
    const bool adhesive = beta_ > 0 && walls.size() > 0 && walls.has("psi");
    const Real* BX = walls.positions().x();
    const Real* BY = walls.positions().y();
    const Real* BZ = walls.positions().z();
    const Real* psi = adhesive ? walls.scalar("psi").data() : nullptr;
    const auto& wallLists = view.search.boundaryNeighbours();
    const std::int64_t* woff = adhesive ? wallLists.offsets().data() : nullptr;
    const Index* widx = adhesive ? wallLists.indices().data() : nullptr;
    Real *AX = a.x(), *AY = a.y(), *AZ = a.z();
    parallelFor(0, n, [&](std::int64_t i) {
        const Real xi = X[i], yi = Y[i], zi = Z[i];
        const Real nxi = NX[i], nyi = NY[i], nzi = NZ[i];
        Real sx = 0, sy = 0, sz = 0;
        for (std::int64_t s = off[i]; s < off[i + 1]; ++s) {
            const Index j = idx[s];
            const Real dx = xi - X[j], dy = yi - Y[j], dz = zi - Z[j];
            const Real r = std::sqrt(dx * dx + dy * dy + dz * dz);
            if (!(r > 0)) {
                continue;
            }
            // a_i = F_i / m_i: cohesion m_j C(r) along the unit x_ij, curvature n_i - n_j.
            const Real c = m * spline.cohesion(r) / r;
            const Real Kij = 2 * rho0 / (rho[i] + rho[j]);
            sx += Kij * (c * dx + (nxi - NX[j]));
            sy += Kij * (c * dy + (nyi - NY[j]));
            sz += Kij * (c * dz + (nzi - NZ[j]));
        }
        Real ax = -gamma_ * sx, ay = -gamma_ * sy, az = -gamma_ * sz;
        if (adhesive) {
            Real bx = 0, by = 0, bz = 0;
            for (std::int64_t s = woff[i]; s < woff[i + 1]; ++s) {
                const Index b = widx[s];
                const Real dx = xi - BX[b], dy = yi - BY[b], dz = zi - BZ[b];
                const Real r = std::sqrt(dx * dx + dy * dy + dz * dz);
                if (r > 0) {
                    const Real f = psi[b] * spline.adhesion(r) / r;
                    bx += f * dx;
                    by += f * dy;
                    bz += f * dz;
                }
            }
            ax -= beta_ * bx;
            ay -= beta_ * by;
            az -= beta_ * bz;
        }
        AX[i] += ax;
        AY[i] += ay;
        AZ[i] += az;
    });
}

void AkinciSurfaceTension::addAccelerations(const FluidView& view,
                                            std::span<const Real> rho,
                                            sph::VectorField& a) const {
    if (gamma_ <= 0 && beta_ <= 0) {
        return;
    }
    std::visit([&](const auto& k) { apply(k, view, rho, a); }, view.kernel);
}

std::string AkinciSurfaceTension::describe() const {
    std::ostringstream s;
    s << "akinci2013 (gamma " << gamma_ << ", beta " << beta_ << ")";
    return s.str();
}

}  // namespace spindrift::models
