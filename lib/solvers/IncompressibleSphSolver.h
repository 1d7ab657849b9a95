#pragma once

#include "solvers/PressurePoissonMatrix.h"
#include "solvers/PressureSolver.h"
#include "sph/VectorField.h"

#include <string>
#include <vector>

namespace spindrift::solvers {

/// Incompressible SPH (ISPH), the survey's Algorithm 4 (Ihmsen et al. 2014, section 3.3;
/// Cummins and Rudman 1999): the non-pressure accelerations give the intermediate velocity
/// v* = v + dt a_nonp and the density rho* it would produce (continuity equation); the
/// pressure Poisson equation dt^2 laplacian(p) = rho0 - rho* (eq. 15; or rho - rho*, the
/// velocity divergence of eq. 14) is assembled as a sparse matrix (PressurePoissonMatrix)
/// and solved directly with SuiteSparse (UMFPACK LU, CHOLMOD Cholesky) or iteratively with
/// Eigen (conjugate gradient, BiCGSTAB, Jacobi-preconditioned, warm-started from the
/// previous step's pressure); then a = a_nonp + a_p (eq. 6) and symplectic Euler.
///
/// With `laplacian iisph` the matrix is exactly the operator IISPH (Ihmsen et al. 2014)
/// relaxes, so ISPH solved directly is the reference IISPH's converged pressure must meet.
///
/// Negative pressures (`clampPressure on`): the particles whose solved pressure is negative
/// are made Dirichlet particles (p = 0, row and column removed) and the system is solved
/// again; a clamped particle that the others' pressures leave compressed (rho* + (A p)_i >
/// rho0) is released. This active-set solve of the complementarity problem p >= 0, rho <=
/// rho0 where p = 0 (the fixed point IISPH's clamped Jacobi approaches) stops when the set
/// no longer changes, after at most `clampRounds` solves; what is still negative is then
/// set to 0. The set starts from the one the field p carries from the last step (its zeros),
/// so that a step usually needs one solve. `laplacian brookshaw` also holds the particles
/// of density below freeSurfaceDensity rho0 at p = 0 (the free surface, Lee et al. 2008),
/// and pins one particle of any connected group that has none (a closed box full of fluid
/// fixes the pressure only up to a constant).
///
/// The pressure acceleration is G p / dt^2 with the G the matrix was built from, so the
/// step applies exactly the pressure force the equation assumed.
///
/// Known limits (docs/sphSolve.md): solved exactly, D G shows its near-null modes (on a
/// lattice the odd-even pressure mode in each axis gives no symmetric-gradient force), and
/// Brookshaw's one-sided Laplacian at Neumann walls gives about half the hydrostatic slope
/// for the walls' share of the source. The default (D G, umfpack) keeps a resting column at
/// rest (the conformance test); brookshaw does not.
///
/// Cost: D G has about 130 entries per row at a support of 2 spacings (two rings of
/// neighbours; Brookshaw's matrix 26) and its LU fills in: the direct solvers are a
/// reference and a solver for small scenes, the Krylov solvers scale. Indices are 32-bit
/// (Eigen and UMFPACK's int interface): up to about 16 million particles with D G.
///
/// Usage (`pressureSolver` in system/sphSolution):
///
/// | key                | meaning                                        | default          |
/// |--------------------|------------------------------------------------|------------------|
/// | type               | ISPH                                           |                  |
/// | laplacian          | iisph (A = D G), brookshaw (SPH Laplacian)     | iisph            |
/// | source             | densityInvariant (eq. 15), velocityDivergence  | densityInvariant |
/// | densityRelaxation  | alpha: b = rho - rho* + alpha (rho0 - rho)     | 1                |
/// | linearSolver       | umfpack, cholmod, conjugateGradient, biCGSTAB  | see below        |
/// | tolerance          | relative residual of the iterative solvers     | 1e-8             |
/// | maxIterations      | iterations of the iterative solvers per solve  | 1000             |
/// | clampPressure      | no negative pressures (active set, see above)  | on               |
/// | clampRounds        | solves at most, with clampPressure             | 8                |
/// | freeSurfaceDensity | brookshaw: Dirichlet below this times rho0     | 0.98             |
/// | boundaryPressure   | walls' term in G: mirrored (c = 2), akinci (1) | mirrored         |
///
/// linearSolver defaults to umfpack for iisph and cholmod for brookshaw; cholmod and
/// conjugateGradient need a symmetric positive definite matrix: brookshaw only.
/// velocityDivergence is alpha = 0.
///
/// ```
/// pressureSolver
/// {
///     type            ISPH;
///     laplacian       iisph;
///     source          densityInvariant;
///     linearSolver    umfpack;
///     clampPressure   on;
/// }
/// ```
class IncompressibleSphSolver final : public PressureSolver {
public:
    enum class Laplacian { iisph, brookshaw };
    enum class Source { densityInvariant, velocityDivergence };
    enum class LinearSolver { umfpack, cholmod, conjugateGradient, biCGSTAB };
    /// The walls' pressure in the gradient: mirrored (p_b = p_i, rho_b = rho_i in both
    /// halves of the symmetric sum, as FluidSystem::addPressureAccelerations) or akinci
    /// (the single term of Akinci et al. 2012, eq. 10, as ImplicitIncompressibleSolver).
    enum class BoundaryPressure { mirrored, akinci };

    struct Settings {
        Laplacian laplacian = Laplacian::iisph;
        Source source = Source::densityInvariant;
        LinearSolver linearSolver = LinearSolver::umfpack;
        double tolerance = 1e-8;
        int maxIterations = 1000;
        bool clampPressure = true;
        int clampRounds = 8;
        double freeSurfaceDensity = 0.98;
        double densityRelaxation = 1;  ///< alpha: b = rho - rho* + alpha (rho0 - rho)
        BoundaryPressure boundaryPressure = BoundaryPressure::mirrored;
    };

    /// What the last step's pressure solve did.
    struct SolveInfo {
        Index unknowns = 0;           ///< pressures solved for (non-Dirichlet), last round
        std::int64_t nonZeros = 0;    ///< entries of the full matrix A
        int rounds = 0;               ///< linear solves (clamping rounds)
        int iterations = 0;           ///< iterative solvers: iterations, all rounds
        Index dirichlet = 0;          ///< particles held at p = 0, last round
        Index pinned = 0;             ///< of those, pinned groups without a free surface
        double relativeResidual = 0;  ///< |A p - b| / |b| over the unknowns, last round
        double assemblyTime = 0;      ///< s: the matrix
        double solveTime = 0;         ///< s: factorisations or iterations, all rounds
    };

    /// Throws an Error when the linear solver cannot solve the laplacian's matrix.
    explicit IncompressibleSphSolver(const Settings& settings);
    /// Reads the table above.
    IncompressibleSphSolver(const Dictionary& dict, const FluidSystem& system);

    std::string type() const override { return "ISPH"; }
    PressureStats step(FluidSystem& system, Real dt) override;
    std::string describe() const override;

    const Settings& settings() const { return settings_; }
    const SolveInfo& lastSolve() const { return info_; }
    /// Per fluid particle, where the last solve held p = 0 (Dirichlet): 0 not (an unknown),
    /// 1 clamped (its pressure came out negative), 2 held (no coupling, brookshaw's free
    /// surface, pinned).
    const std::vector<char>& dirichlet() const { return fixed_; }

    /// The pressure solve of a step on the current state without moving anything: needs
    /// current neighbour lists and densities in the fluid's `rho`, and the non-pressure
    /// accelerations in `a`; writes the pressures (Pa) into the fluid's `p`, whose values
    /// on entry are the iterative solvers' first guess.
    void solvePressure(FluidSystem& system, Real dt);

    /// The matrix of the settings' laplacian for the current state (kg/m^3 per Pa) and the
    /// source b (kg/m^3), for `rho` (the fluid's densities) and the non-pressure
    /// accelerations `a`. `volume`: brookshaw's row scale (empty for iisph). Also builds the
    /// gradient G that step() applies the pressure with (a_p = G p / dt^2).
    void assemble(const FluidSystem& system,
                  const std::vector<Real>& rho,
                  const sph::VectorField& a,
                  Real dt,
                  PressurePoissonMatrix::Matrix& A,
                  std::vector<double>& b,
                  std::vector<double>& volume);

private:
    Settings settings_;
    SolveInfo info_;
    std::vector<char> fixed_;
    PressurePoissonMatrix::Matrix gradient_;
    sph::VectorField velocity_;
    std::vector<Real> predicted_;
};

/// The keyword of `s` (`umfpack`, ...).
std::string linearSolverName(IncompressibleSphSolver::LinearSolver s);

}  // namespace spindrift::solvers
