#include "solvers/PressurePoissonMatrix.h"

#include "core/Parallel.h"
#include "solvers/FluidSystem.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace spindrift::solvers {

namespace {

// One fluid neighbour j of particle i: grad W_ij and the Brookshaw weight x_ij . grad W_ij
// / (|x_ij|^2 + 0.01 h^2).
struct Pair {
    Index j;
    Real gx, gy, gz;
    Real laplace;
};

// Per-thread scratch for one row's neighbours sorted by index: Eigen's compressed matrices
// keep each row's columns ascending, the neighbour lists follow the grid's cell order.
class RowScratch {
public:
    RowScratch() : buffers_(static_cast<std::size_t>(threadCount()) + 1) {}

    // The neighbours of fluid particle i sorted by index, with their kernel terms, and the
    // wall sum sum_b psi_b grad W_ib (zero when the walls are not coupled).
    template <class K>
    const std::vector<Pair>& row(const K& k, const FluidSystem& s, Index i, Vec3& wall) {
        std::vector<Pair>& out = buffers_[static_cast<std::size_t>(threadIndex())];
        out.clear();
        const auto& x = s.fluid().positions();
        const Real *X = x.x(), *Y = x.y(), *Z = x.z();
        const Real eps = Real(0.01) * k.h() * k.h();
        const Real xi = X[i], yi = Y[i], zi = Z[i];
        for (const Index j : s.search().fluidNeighbours()[i]) {
            const Real dx = xi - X[j], dy = yi - Y[j], dz = zi - Z[j];
            const Real r2 = dx * dx + dy * dy + dz * dz;
            const Real g = k.gradFactor(std::sqrt(r2));
            out.push_back({j, g * dx, g * dy, g * dz, g * r2 / (r2 + eps)});
        }
        std::sort(out.begin(), out.end(), [](const Pair& a, const Pair& b) { return a.j < b.j; });
        wall.setZero();
        if (s.boundaryCoupled()) {
            const auto& bx = s.boundary().positions();
            const Real* psi = s.boundary().scalar("psi").data();
            for (const Index b : s.search().boundaryNeighbours()[i]) {
                const Real dx = xi - bx.x()[b], dy = yi - bx.y()[b], dz = zi - bx.z()[b];
                const Real g = psi[b] * k.gradFactor(std::sqrt(dx * dx + dy * dy + dz * dz));
                wall += Vec3(g * dx, g * dy, g * dz);
            }
        }
        return out;
    }

private:
    std::vector<std::vector<Pair>> buffers_;
};

// The number of entries before row block i when every particle's block holds `per` entries
// per member of {i} u N(i): per (offsets[i] + i).
std::int64_t blockStart(const std::vector<std::int64_t>& offsets, Index i, int per) {
    return per * (offsets[static_cast<std::size_t>(i)] + i);
}

// Calls put(col, e) for the members of {i} u N(i) in ascending column order, e the pair of
// a neighbour and nullptr for the diagonal, which goes where it sorts among the neighbours
// (`row` is sorted by index).
template <class Put>
void forRowInOrder(Index i, const std::vector<Pair>& row, Put&& put) {
    bool placed = false;
    for (const Pair& e : row) {
        if (!placed && e.j > i) {
            put(i, nullptr);
            placed = true;
        }
        put(e.j, &e);
    }
    if (!placed) {
        put(i, nullptr);
    }
}

// The frame the three matrices share: `rowsPer` rows per particle, `per` entries per
// member of {i} u N(i) in each particle's block, `cols` columns. fill(i, row, wall, outer,
// inner, value) writes particle i's block, rows and entries from blockStart(offsets, i, per),
// in parallel over particles, with the kernel's terms in `row` and `wall`.
template <class Fill>
PressurePoissonMatrix::Matrix assemble(
    const FluidSystem& system, Index rowsPer, Index cols, int per, Fill&& fill) {
    const Index n = system.size();
    const auto& offsets = system.search().fluidNeighbours().offsets();
    const std::int64_t nonZeros = n == 0 ? 0 : blockStart(offsets, n, per);
    PressurePoissonMatrix::Matrix M;
    M.resize(rowsPer * n, cols);
    M.resizeNonZeros(static_cast<Index>(nonZeros));
    int* outer = M.outerIndexPtr();
    int* inner = M.innerIndexPtr();
    double* value = M.valuePtr();
    std::visit(
        [&](const auto& k) {
            RowScratch scratch;
            parallelFor(0, n, [&](std::int64_t i64) {
                const auto i = static_cast<Index>(i64);
                Vec3 wall;
                const std::vector<Pair>& row = scratch.row(k, system, i, wall);
                fill(i, row, wall, outer, inner, value);
            });
        },
        system.kernel());
    outer[rowsPer * n] = static_cast<int>(nonZeros);
    return M;
}

// sum_j m grad W_ij over a sorted row, in double.
Vec3d fluidGradientSum(const std::vector<Pair>& row) {
    Vec3d sum = Vec3d::Zero();
    for (const Pair& e : row) {
        sum += Vec3d(e.gx, e.gy, e.gz);
    }
    return sum;
}

}  // namespace

PressurePoissonMatrix::Matrix PressurePoissonMatrix::gradient(const FluidSystem& system,
                                                              const std::vector<Real>& rho,
                                                              double dt,
                                                              double wallFactor) {
    const auto& offsets = system.search().fluidNeighbours().offsets();
    const double m = system.mass();
    const double dt2 = dt * dt;
    return assemble(system, 3, system.size(), 3,
                    [&](Index i, const std::vector<Pair>& row, const Vec3& wall, int* outer,
                        int* inner, double* value) {
                        const auto width = static_cast<std::int64_t>(row.size()) + 1;
                        const double qi = dt2 / (double(rho[i]) * rho[i]);
                        // a_p,i = -sum_j m (p_i/rho_i^2 + p_j/rho_j^2) grad W_ij - c
                        // (p_i/rho_i^2) sum_b psi_b grad W_ib, times dt^2 (c = wallFactor).
                        const Vec3d diagonal =
                            -qi * (m * fluidGradientSum(row) + wallFactor * wall.cast<double>());
                        for (int c = 0; c < 3; ++c) {
                            std::int64_t at = blockStart(offsets, i, 3) + c * width;
                            outer[3 * i + c] = static_cast<int>(at);
                            forRowInOrder(i, row, [&](Index col, const Pair* e) {
                                inner[at] = col;
                                if (e == nullptr) {
                                    value[at++] = diagonal[c];
                                    return;
                                }
                                const double g = c == 0 ? e->gx : (c == 1 ? e->gy : e->gz);
                                value[at++] = -dt2 * m / (double(rho[col]) * rho[col]) * g;
                            });
                        }
                    });
}

PressurePoissonMatrix::Matrix PressurePoissonMatrix::divergence(const FluidSystem& system) {
    const auto& offsets = system.search().fluidNeighbours().offsets();
    const double m = system.mass();
    return assemble(system, 1, 3 * system.size(), 3,
                    [&](Index i, const std::vector<Pair>& row, const Vec3& wall, int* outer,
                        int* inner, double* value) {
                        // drho_i = sum_j m (dx_i - dx_j) . grad W_ij + sum_b psi_b dx_i .
                        // grad W_ib.
                        const Vec3d diagonal = m * fluidGradientSum(row) + wall.cast<double>();
                        std::int64_t at = blockStart(offsets, i, 3);
                        outer[i] = static_cast<int>(at);
                        forRowInOrder(i, row, [&](Index col, const Pair* e) {
                            const Vec3d v =
                                e == nullptr ? diagonal : Vec3d(-m * Vec3d(e->gx, e->gy, e->gz));
                            for (int c = 0; c < 3; ++c) {
                                inner[at] = 3 * col + c;
                                value[at++] = v[c];
                            }
                        });
                    });
}

PressurePoissonMatrix::Matrix PressurePoissonMatrix::iisph(const FluidSystem& system,
                                                           const std::vector<Real>& rho,
                                                           double dt,
                                                           double wallFactor) {
    const Matrix D = divergence(system);
    const Matrix G = gradient(system, rho, dt, wallFactor);
    return D * G;
}

PressurePoissonMatrix::Matrix PressurePoissonMatrix::brookshaw(const FluidSystem& system,
                                                               const std::vector<Real>& rho,
                                                               double dt,
                                                               std::vector<double>& volume) {
    const Index n = system.size();
    const auto& offsets = system.search().fluidNeighbours().offsets();
    volume.resize(static_cast<std::size_t>(n));
    const double m = system.mass();
    for (Index i = 0; i < n; ++i) {
        volume[i] = m / rho[i];
    }
    const double dt2 = dt * dt;
    return assemble(system, 1, n, 1,
                    [&](Index i, const std::vector<Pair>& row, const Vec3&, int* outer, int* inner,
                        double* value) {
                        double diagonal = 0;
                        for (const Pair& e : row) {
                            diagonal += 2 * volume[e.j] * e.laplace;
                        }
                        std::int64_t at = blockStart(offsets, i, 1);
                        outer[i] = static_cast<int>(at);
                        forRowInOrder(i, row, [&](Index col, const Pair* e) {
                            inner[at] = col;
                            value[at++] =
                                e == nullptr ? dt2 * diagonal : -dt2 * 2 * volume[col] * e->laplace;
                        });
                    });
}

}  // namespace spindrift::solvers
