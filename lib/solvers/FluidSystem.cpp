#include "solvers/FluidSystem.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "core/Stopwatch.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace spindrift::solvers {

namespace {

// 2 (d + 2) of eq. (8) in three dimensions: the factor that makes the SPH sum equal the
// Laplacian of a velocity field (Monaghan 2005), so that nu is the physical viscosity.
constexpr Real kViscosityFactor = 10;

// The per-thread partial results of a reduction, one cache line apart.
template <class T>
struct alignas(64) Partial {
    T value{};
};

}  // namespace

void FluidSettings::readSchemes(const Dictionary& schemes) {
    if (const Dictionary* b = schemes.findDict("boundary")) {
        boundary = b->getChoiceOrDefault<BoundaryHandling>(
            "type", BoundaryHandling::akinci2012,
            {{"akinci2012", BoundaryHandling::akinci2012}, {"penalty", BoundaryHandling::penalty}});
        const auto nonNegative = [](double v) { return v >= 0 && std::isfinite(v); };
        const auto positive = [](double v) { return v > 0 && std::isfinite(v); };
        if (b->found("viscosity")) {
            boundaryNu = b->getCheck<double>("viscosity", nonNegative, "a viscosity >= 0 (m^2/s)");
        }
        if (boundary == BoundaryHandling::penalty) {
            if (b->found("r0")) {
                penaltyR0 = b->getCheck<double>("r0", positive, "a distance > 0 (m)");
            }
            if (b->found("D")) {
                penaltyD = b->getCheck<double>("D", positive, "a strength > 0 (m^2/s^2)");
            }
            penaltyP1 = b->getCheckOrDefault<double>("p1", 12.0, positive, "an exponent > 0");
            penaltyP2 = b->getCheckOrDefault<double>("p2", 4.0, positive, "an exponent > 0");
            if (penaltyP1 <= penaltyP2) {
                throw Error::at(
                    b->location("p1"), b->scopedKey("p1"),
                    "expected p1 > p2 (repulsive core), found p1 = " + std::to_string(penaltyP1) +
                        ", p2 = " + std::to_string(penaltyP2));
            }
        }
    }
    if (const Dictionary* v = schemes.findDict("viscosity")) {
        viscosity =
            v->getChoiceOrDefault<bool>("type", true, {{"laplacian", true}, {"none", false}});
    }
    if (const Dictionary* m = schemes.findDict("multiphase")) {
        phaseFormulation = m->getChoiceOrDefault<PhaseFormulation>(
            "formulation", PhaseFormulation::numberDensity,
            {{"numberDensity", PhaseFormulation::numberDensity},
             {"plain", PhaseFormulation::plain}});
    }
}

FluidSystem::FluidSystem(sph::ParticleSet fluid,
                         sph::ParticleSet boundary,
                         sph::Kernel kernel,
                         sph::NeighbourSearchSettings search,
                         FluidSettings settings,
                         std::vector<Motion> motions)
    : motions_(std::move(motions))
    , fluid_(std::move(fluid))
    , boundary_(std::move(boundary))
    , kernel_(std::move(kernel))
    , search_(sph::support(kernel_), search)
    , settings_(settings) {
    if (!(settings_.mass > 0) || !(settings_.spacing > 0) || !(settings_.restDensity > 0)) {
        throw Error("FluidSystem: mass, spacing and rest density must be positive");
    }
    settings_.boundaryNuGiven = settings_.boundaryNu >= 0;
    if (settings_.boundaryNu < 0) {
        settings_.boundaryNu = settings_.nu;
    }
    if (settings_.penaltyR0 <= 0) {
        settings_.penaltyR0 = settings_.spacing;
    }
    const std::size_t n = fluid_.size();
    if (!fluid_.has("U")) {
        throw Error("FluidSystem: the fluid has no velocity field U");
    }
    if (!fluid_.has("id")) {
        auto& id = fluid_.addLabel("id");
        for (std::size_t i = 0; i < n; ++i) {
            id[i] = static_cast<Index>(i);
        }
    }
    fluid_.addLabel("phase", 0);
    if (settings_.phases.size() > 1) {
        setUpPhases();
    }
    fluid_.addScalar("rho", restDensity());
    fluid_.addScalar("p", 0);
    fluid_.addVector("a", Vec3::Zero(), false);
    fluid_.addLabel("leaked", 0, false);

    if (settings_.boundary == BoundaryHandling::penalty && settings_.penaltyD <= 0) {
        // Monaghan (1994): D of the order of the largest squared speed, 5 g H for a
        // column of height H falling under gravity.
        const Vec3 g = gravity();
        const Real gNorm = g.norm();
        Real lo = std::numeric_limits<Real>::max();
        Real hi = std::numeric_limits<Real>::lowest();
        const Vec3 up = gNorm > 0 ? Vec3(-g / gNorm) : Vec3(0, 1, 0);
        for (std::size_t i = 0; i < n; ++i) {
            const Real h = fluid_.positions()[i].dot(up);
            lo = std::min(lo, h);
            hi = std::max(hi, h);
        }
        const Real height = n > 0 ? std::max(hi - lo, spacing()) : spacing();
        settings_.penaltyD = 5 * std::max(gNorm, Real(1)) * height;
    }

    if (!boundary_.empty()) {
        for (const char* name : {"volume", "normals"}) {
            if (!boundary_.has(name)) {
                throw Error("FluidSystem: boundary particles without '" + std::string(name) +
                            "' (run sphSample)");
            }
        }
        boundary_.addVector("U");
        auto& psi = boundary_.addScalar("psi", 0, false);
        const auto& volume = boundary_.scalar("volume");
        for (std::size_t b = 0; b < boundary_.size(); ++b) {
            psi[b] = restDensity() * volume[b];
        }
        boundary_.addScalar("depth", 0, false);
        auto& body = boundary_.addLabel("body", 0, false);
        for (std::size_t b = 0; b < boundary_.size(); ++b) {
            if (body[b] < 0 ||
                (!motions_.empty() && static_cast<std::size_t>(body[b]) >= motions_.size())) {
                throw Error("FluidSystem: boundary particle " + std::to_string(b) +
                            " belongs to body " + std::to_string(body[b]) + " of " +
                            std::to_string(motions_.size()));
            }
            moving_ = moving_ || (!motions_.empty() && motions_[body[b]].moving());
        }
        if (moving_) {
            boundary_.addVector("bodyPositions", Vec3::Zero(), false) = boundary_.positions();
            boundary_.addVector("bodyNormals", Vec3::Zero(), false) = boundary_.vector("normals");
        }
        computeBoundaryDepths();
        search_.setBoundary(boundary_, true);
    }
    scratch_.resize(n);
}

void FluidSystem::computeBoundaryDepths() {
    // The wall surface in front of each boundary particle: depth_b = max over same-wall
    // neighbours c (normals within 25 degrees) in a layer in front of b of
    // (x_c - x_b) . n_b + depth_c, iterated until it settles (one sweep per layer).
    sph::NeighbourSearch walls(sph::support(kernel_), [] {
        sph::NeighbourSearchSettings s;
        s.sortInterval = 0;
        return s;
    }());
    walls.update(boundary_.positions());
    const auto& lists = walls.fluidNeighbours();
    const auto& x = boundary_.positions();
    const auto& n = boundary_.vector("normals");
    auto& depth = boundary_.scalar("depth");
    const auto& body = boundary_.label("body");
    std::vector<Real> next(depth.size());
    const auto nb = static_cast<std::int64_t>(boundary_.size());
    std::vector<char> moved(static_cast<std::size_t>(nb), 0);
    const Real half = Real(0.5) * spacing();
    for (int sweep = 0; sweep < 64; ++sweep) {
        parallelFor(0, nb, [&](std::int64_t b) {
            const Vec3 nbv = n[b];
            const Vec3 xb = x[b];
            Real d = depth[b];
            for (const Index c : lists[static_cast<Index>(b)]) {
                // Only particles of a layer in front count: neighbours in the same layer of
                // a curved wall would otherwise creep the depth along the surface.
                const Real ahead = (x[c] - xb).dot(nbv);
                if (body[c] == body[b] && n[c].dot(nbv) > Real(0.9) && ahead > half) {
                    d = std::max(d, ahead + depth[c]);
                }
            }
            next[b] = d;
            moved[b] = d > depth[b] + Real(1e-6) * spacing();
        });
        depth.swap(next);
        if (std::find(moved.begin(), moved.end(), 1) == moved.end()) {
            break;
        }
    }
}

double FluidSystem::updateNeighbours() {
    const auto start = std::chrono::steady_clock::now();
    search_.update(fluid_, step_);
    return secondsSince(start);
}

FluidSystem::StepFields FluidSystem::beginDensityStep(double& searchSeconds) {
    searchSeconds = updateNeighbours();
    StepFields fields{fluid_.scalar("rho"), fluid_.scalar("p"), fluid_.vector("a")};
    computeDensities(fields.rho);
    return fields;
}

double FluidSystem::refreshNeighbours() {
    const auto start = std::chrono::steady_clock::now();
    search_.update(fluid_.positions());
    return secondsSince(start);
}

double FluidSystem::refreshWallNeighbours() {
    const auto start = std::chrono::steady_clock::now();
    search_.refreshBoundary();
    return secondsSince(start);
}

void FluidSystem::placeBoundaries(double t) {
    if (!moving_) {
        return;
    }
    std::vector<RigidPose> poses(motions_.size());
    for (std::size_t k = 0; k < motions_.size(); ++k) {
        poses[k] = k < bodyPoses_.size() && bodyPoses_[k] ? *bodyPoses_[k] : motions_[k].pose(t);
    }
    const auto& body = boundary_.label("body");
    const auto& xb = boundary_.vector("bodyPositions");
    const auto& nb = boundary_.vector("bodyNormals");
    auto& x = boundary_.positions();
    auto& n = boundary_.vector("normals");
    auto& u = boundary_.vector("U");
    parallelFor(0, static_cast<std::int64_t>(boundary_.size()), [&](std::int64_t b) {
        const Motion& m = motions_[static_cast<std::size_t>(body[b])];
        if (!m.moving()) {
            return;
        }
        const RigidPose& pose = poses[static_cast<std::size_t>(body[b])];
        const Vec3d world = pose.toWorld(xb[b].cast<double>());
        x.set(b, world.cast<Real>());
        n.set(b, pose.rotate(nb[b].cast<double>()).cast<Real>());
        u.set(b, pose.velocityAt(world).cast<Real>());
    });
    search_.setBoundary(boundary_, false);
}

void FluidSystem::setBodyPose(std::size_t body, const RigidPose& pose) {
    if (body >= motions_.size() || !motions_[body].dynamic()) {
        throw Error("FluidSystem::setBodyPose: body " + std::to_string(body) +
                    " is not a dynamic body");
    }
    bodyPoses_.resize(motions_.size());
    bodyPoses_[body] = pose;
}

bool FluidSystem::hasDynamicBodies() const {
    return std::any_of(motions_.begin(), motions_.end(),
                       [](const Motion& m) { return m.dynamic(); });
}

std::vector<FluidSystem::BodyLoad> FluidSystem::bodyLoads(const std::vector<Vec3d>& centres) const {
    std::vector<BodyLoad> loads(motions_.size());
    if (hasDynamicBodies() && !boundary_.empty() && size() > 0) {
        std::visit([&](const auto& k) { wallLoads<false>(k, loads); }, kernel_);
    }
    for (std::size_t b = 0; b < loads.size(); ++b) {
        if (b < frictionLoads_.size()) {
            loads[b].force += frictionLoads_[b].force;
            loads[b].torque += frictionLoads_[b].torque;
        }
        // Summed as moments about the origin; about the centre: T_c = T_0 - c x F.
        if (b < centres.size()) {
            loads[b].torque -= centres[b].cross(loads[b].force);
        }
    }
    return loads;
}

void FluidSystem::recordWallFriction() const {
    if (!hasDynamicBodies()) {
        return;
    }
    frictionLoads_.assign(motions_.size(), BodyLoad{});
    if (settings_.viscosity && !boundary_.empty() && size() > 0) {
        std::visit([&](const auto& k) { wallLoads<true>(k, frictionLoads_); }, kernel_);
    }
}

template <bool Friction, class K>
void FluidSystem::wallLoads(const K& k, std::vector<BodyLoad>& out) const {
    const PairView pv = pairs();
    if (!Friction && !pv.coupled) {
        return;
    }
    const Real m = mass();
    const Real eps = Real(0.01) * k.h() * k.h();
    const Real nuWall = settings_.viscosity ? kViscosityFactor * Real(settings_.boundaryNu) : 0;
    const auto& p = fluid_.scalar("p");
    const auto& rho = fluid_.scalar("rho");
    const Index* body = boundary_.label("body").data();
    // Multiphase: each phase's wall viscosity and wall pressure scale, as accelerations().
    const bool multi = multiphase();
    const Index* phase = multi ? fluid_.label("phase").data() : nullptr;
    const std::size_t bodies = motions_.size();
    std::vector<unsigned char> dynamic(bodies, 0);
    for (std::size_t b = 0; b < bodies; ++b) {
        dynamic[b] = motions_[b].dynamic();
    }
    // Fixed blocks of particles, each its own partial sums, added in block order.
    constexpr std::int64_t kBlock = 2048;
    const std::int64_t n = size();
    const std::int64_t blocks = (n + kBlock - 1) / kBlock;
    std::vector<BodyLoad> partial(static_cast<std::size_t>(blocks) * bodies);
    parallelFor(0, blocks, [&](std::int64_t blk) {
        BodyLoad* mine = partial.data() + blk * static_cast<std::int64_t>(bodies);
        for (std::int64_t i = blk * kBlock; i < std::min(n, (blk + 1) * kBlock); ++i) {
            Real nuI = nuWall, scale = 1;
            if (multi) {
                const auto pi = static_cast<std::size_t>(phase[i]);
                nuI = wallViscosity_[pi];
                scale = plainPhases_ ? densityRatio_[pi] : 1 / densityRatio_[pi];
            }
            const Real qi = Friction ? Real(0) : scale * p[i] / (rho[i] * rho[i]);
            pv.forWalls(i, [&](const NeighbourPair& ib) {
                const auto kb = static_cast<std::size_t>(body[ib.j]);
                if (!dynamic[kb]) {
                    return;
                }
                Real c;
                if constexpr (Friction) {
                    const Real viscous =
                        ((pv.UX[i] - pv.BUX[ib.j]) * ib.dx + (pv.UY[i] - pv.BUY[ib.j]) * ib.dy +
                         (pv.UZ[i] - pv.BUZ[ib.j]) * ib.dz) /
                        (ib.r2 + eps);
                    c = nuI * pv.volume[ib.j] * viscous;
                } else {
                    c = -2 * qi * pv.psi[ib.j];
                }
                // The acceleration of the fluid particle is c gradFactor x_ib; the wall
                // takes the opposite force.
                const double f = -double(m) * double(c) * double(k.gradFactor(ib.r()));
                const Vec3d force(f * ib.dx, f * ib.dy, f * ib.dz);
                const Vec3d xb(pv.BX[ib.j], pv.BY[ib.j], pv.BZ[ib.j]);
                mine[kb].force += force;
                mine[kb].torque += xb.cross(force);
            });
        }
    });
    for (std::int64_t blk = 0; blk < blocks; ++blk) {
        for (std::size_t b = 0; b < bodies; ++b) {
            out[b].force += partial[blk * static_cast<std::int64_t>(bodies) + b].force;
            out[b].torque += partial[blk * static_cast<std::int64_t>(bodies) + b].torque;
        }
    }
}

template <class K>
void FluidSystem::densities(const K& k, std::vector<Real>& rho) const {
    const PairView pv = pairs();
    rho.resize(fluid_.size());
    if (plainPhases_) {
        // sum_j m_j W_ij over phase i's ratio (the reference measure the solvers work in);
        // the walls take phase i's rest density, so their psi_b W_ib stays as it is.
        const Index* phase = fluid_.label("phase").data();
        const Real* ratio = densityRatio_.data();
        const Real m = mass();
        parallelFor(0, size(), [&](std::int64_t i) {
            const Real own = ratio[phase[i]];
            Real sum = own * k.W0();
            pv.forFluid(i,
                        [&](const NeighbourPair& ij) { sum += ratio[phase[ij.j]] * k.W(ij.r()); });
            Real value = m * sum / own;
            if (pv.coupled) {
                pv.forWalls(i,
                            [&](const NeighbourPair& ib) { value += pv.psi[ib.j] * k.W(ib.r()); });
            }
            rho[i] = value;
        });
        return;
    }
    parallelFor(0, size(), [&](std::int64_t i) { rho[i] = pv.density(i, k); });
}

void FluidSystem::computeDensities(std::vector<Real>& rho) const {
    std::visit([&](const auto& k) { densities(k, rho); }, kernel_);
}

void FluidSystem::setUpPhases() {
    const auto& phases = settings_.phases;
    const std::size_t np = phases.size();
    for (const Index p : fluid_.label("phase")) {
        if (p < 0 || static_cast<std::size_t>(p) >= np) {
            throw Error("FluidSystem: a particle of phase " + std::to_string(p) + " of " +
                        std::to_string(np));
        }
    }
    const Real on = settings_.viscosity ? kViscosityFactor : 0;
    plainPhases_ = settings_.phaseFormulation == PhaseFormulation::plain;
    densityRatio_.resize(np);
    phaseWeight_.resize(np);
    pairViscosity_.resize(np * np);
    wallViscosity_.resize(np);
    dispersedPhases_.clear();
    for (std::size_t a = 0; a < np; ++a) {
        // A dispersed phase moves with the carrier's inertia and weighs its own rho0.
        const double ratio = phases[a].rho0 / settings_.restDensity;
        const double inertia = phases[a].dispersed ? settings_.restDensity : phases[a].rho0;
        densityRatio_[a] = static_cast<Real>(phases[a].dispersed ? 1.0 : ratio);
        // A dispersed particle weighs its own rho0 (accelerations() adds its buoyancy).
        phaseWeight_[a] = static_cast<Real>(phases[a].dispersed ? ratio : 1.0);
        for (std::size_t b = 0; b < np; ++b) {
            const double ma = phases[a].rho0 * phases[a].nu, mb = phases[b].rho0 * phases[b].nu;
            const double mu = ma + mb > 0 ? 2 * ma * mb / (ma + mb) : 0.0;
            pairViscosity_[a * np + b] = on * static_cast<Real>(mu / inertia);
        }
        // Wall friction: the phase's own nu unless sphSchemes gives the walls one.
        wallViscosity_[a] =
            on * static_cast<Real>(settings_.boundaryNuGiven ? settings_.boundaryNu : phases[a].nu);
    }
    for (std::size_t a = 0; a < np; ++a) {
        if (phases[a].dispersed) {
            dispersedPhases_.resize(np, 0);
            dispersedPhases_[a] = 1;
        }
    }
}

void FluidSystem::scaleByPhaseDensity(std::vector<Real>& v) const {
    if (!multiphase()) {
        return;
    }
    const Index* phase = fluid_.label("phase").data();
    const Real* ratio = densityRatio_.data();
    parallelFor(0, size(), [&](std::int64_t i) { v[i] *= ratio[phase[i]]; });
}

template <class K, bool WithPressure, bool Multiphase>
void FluidSystem::accelerations(const K& k,
                                const std::vector<Real>& rho,
                                const std::vector<Real>* p,
                                sph::VectorField& a) const {
    const PairView pv = pairs();
    const Real m = mass();
    const Real h = k.h();
    const Real eps = Real(0.01) * h * h;
    const Real nuFluid = settings_.viscosity ? kViscosityFactor * Real(settings_.nu) : 0;
    const Real nuWall = settings_.viscosity ? kViscosityFactor * Real(settings_.boundaryNu) : 0;
    const bool coupled = pv.coupled;
    const bool penalty = pv.walls && settings_.boundary == BoundaryHandling::penalty;
    const Real r0 = static_cast<Real>(settings_.penaltyR0);
    const Real D = static_cast<Real>(settings_.penaltyD);
    const Real p1 = static_cast<Real>(settings_.penaltyP1);
    const Real p2 = static_cast<Real>(settings_.penaltyP2);
    const Vec3 g = gravity();
    const std::int64_t n = size();
    // Multiphase: each particle's phase selects its row of pair viscosities and its
    // inverse density ratio, which scales its pressure acceleration (number density); the
    // plain formulation weights each neighbour by its own mass instead.
    const Index* phase = Multiphase ? fluid_.label("phase").data() : nullptr;
    const std::size_t np = densityRatio_.size();
    const Real* ratio = densityRatio_.data();
    const bool plain = Multiphase && plainPhases_;
    const bool anyViscosity = Multiphase ? settings_.viscosity : nuFluid > 0;
    // p_j / rho_j^2 once per particle rather than once per pair (plain: the true density,
    // the ratio times the reference-measured one).
    const Real* q = nullptr;
    if constexpr (WithPressure) {
        scratch_.resize(fluid_.size());
        Real* out = scratch_.data();
        parallelFor(0, n, [&](std::int64_t i) {
            const Real r = plain ? rho[i] * ratio[phase[i]] : rho[i];
            out[i] = (*p)[i] / (r * r);
        });
        q = out;
    }
    a.resize(fluid_.size());
    Real *AX = a.x(), *AY = a.y(), *AZ = a.z();
    parallelFor(0, n, [&](std::int64_t i) {
        const Real ui = pv.UX[i], vi = pv.UY[i], wi = pv.UZ[i];
        Real ax = g.x(), ay = g.y(), az = g.z();
        Real qi = 0;
        if constexpr (WithPressure) {
            qi = q[i];
        }
        // -(pairScale m w_j (q_i + q_j) + wallScale 2 q_i psi_b) grad W: number density
        // pairScale = wallScale = 1 / ratio_i, w_j = 1; plain pairScale = 1, w_j = ratio_j,
        // and the mirrored wall takes phase i's density, wallScale = ratio_i.
        Real pairScale = 1, wallScale = 1;
        const Real* nuRow = nullptr;
        Real nuWallI = nuWall;
        if constexpr (Multiphase) {
            const auto pi = static_cast<std::size_t>(phase[i]);
            pairScale = plain ? Real(1) : 1 / ratio[pi];
            wallScale = plain ? ratio[pi] : 1 / ratio[pi];
            nuRow = pairViscosity_.data() + pi * np;
            nuWallI = wallViscosity_[pi];
            Real w = phaseWeight_[pi];
            if (!dispersedPhases_.empty() && dispersedPhases_[pi]) {
                // A dispersed particle takes no pressure from the fluid around it (so that
                // it passes between the carrier's particles, which it still pushes aside: it
                // counts in their densities; the walls still hold it), only the buoyancy
                // that pressure gives at rest, the carrier's weight, as far as it is immersed
                // (rho / rho0, at most 1): out of the water a bubble no longer rises.
                pairScale = 0;
                w -= std::min(Real(1), rho[i] / restDensity());
            }
            ax *= w;
            ay *= w;
            az *= w;
        }
        // sum over a list of pairs of c(pair) grad W: one kernel gradient per pair serves
        // viscosity (eq. 8) and pressure (eq. 6); v_ij . x_ij / (r^2 + eps) is the viscous
        // part's velocity factor.
        const auto addGradientSum = [&](const auto& forPairs, const auto& coefficient) {
            Real sx = 0, sy = 0, sz = 0;
            forPairs([&](const NeighbourPair& ij, Real vx, Real vy, Real vz) {
                const Real viscous = (vx * ij.dx + vy * ij.dy + vz * ij.dz) / (ij.r2 + eps);
                const Real f = coefficient(ij, viscous) * k.gradFactor(ij.r());
                sx += f * ij.dx;
                sy += f * ij.dy;
                sz += f * ij.dz;
            });
            ax += sx;
            ay += sy;
            az += sz;
        };
        if (anyViscosity || WithPressure) {
            const auto fluidPairs = [&](const auto& f) {
                pv.forFluid(i, [&](const NeighbourPair& ij) {
                    f(ij, ui - pv.UX[ij.j], vi - pv.UY[ij.j], wi - pv.UZ[ij.j]);
                });
            };
            addGradientSum(fluidPairs, [&](const NeighbourPair& ij, Real viscous) {
                Real nu = nuFluid;
                if constexpr (Multiphase) {
                    nu = nuRow[phase[ij.j]];
                }
                Real c = nu * (m / rho[ij.j]) * viscous;
                if constexpr (WithPressure) {
                    Real w = 1;
                    if constexpr (Multiphase) {
                        w = plain ? ratio[phase[ij.j]] : Real(1);
                    }
                    c -= pairScale * m * w * (qi + q[ij.j]);
                }
                return c;
            });
        }
        if ((coupled && nuWallI > 0) || (WithPressure && coupled && qi != 0)) {
            // Walls: friction towards their velocity, and the mirrored pressure (p_b = p_i,
            // rho_b = rho_i: both terms of the symmetric sum are p_i / rho_i^2).
            const auto wallPairs = [&](const auto& f) {
                pv.forWalls(i, [&](const NeighbourPair& ib) {
                    f(ib, ui - pv.BUX[ib.j], vi - pv.BUY[ib.j], wi - pv.BUZ[ib.j]);
                });
            };
            addGradientSum(wallPairs, [&](const NeighbourPair& ib, Real viscous) {
                Real c = nuWallI * pv.volume[ib.j] * viscous;
                if constexpr (WithPressure) {
                    c -= wallScale * 2 * qi * pv.psi[ib.j];
                }
                return c;
            });
        }
        if (penalty) {
            // Monaghan (1994): D ((r0/r)^p1 - (r0/r)^p2) x_ib / r^2 for r < r0.
            pv.forWalls(i, [&](const NeighbourPair& ib) {
                if (ib.r2 >= r0 * r0 || ib.r2 <= 0) {
                    return;
                }
                const Real reach = r0 / ib.r();
                const Real f = D * (std::pow(reach, p1) - std::pow(reach, p2)) / ib.r2;
                ax += f * ib.dx;
                ay += f * ib.dy;
                az += f * ib.dz;
            });
        }
        AX[i] = ax;
        AY[i] = ay;
        AZ[i] = az;
    });
}

void FluidSystem::computeNonPressureAccelerations(const std::vector<Real>& rho,
                                                  sph::VectorField& a) const {
    std::visit(
        [&](const auto& k) {
            using K = std::decay_t<decltype(k)>;
            if (multiphase()) {
                accelerations<K, false, true>(k, rho, nullptr, a);
            } else {
                accelerations<K, false, false>(k, rho, nullptr, a);
            }
        },
        kernel_);
    addModelAccelerations(rho, a);
    recordWallFriction();
}

void FluidSystem::computeAccelerations(const std::vector<Real>& rho,
                                       const std::vector<Real>& p,
                                       sph::VectorField& a) const {
    std::visit(
        [&](const auto& k) {
            using K = std::decay_t<decltype(k)>;
            if (multiphase()) {
                accelerations<K, true, true>(k, rho, &p, a);
            } else {
                accelerations<K, true, false>(k, rho, &p, a);
            }
        },
        kernel_);
    addModelAccelerations(rho, a);
    recordWallFriction();
}

void FluidSystem::addModelAccelerations(const std::vector<Real>& rho, sph::VectorField& a) const {
    if (!models_.empty()) {
        const models::FluidView v = view();
        for (const auto& m : models_) {
            m->addAccelerations(v, rho, a);
        }
    }
}

void FluidSystem::addModel(std::unique_ptr<models::FluidModel> model) {
    models_.push_back(std::move(model));
}

models::FluidView FluidSystem::view() const {
    return {fluid_,        boundary_, search_,   kernel_,         mass(),
            restDensity(), spacing(), gravity(), dispersedPhases_};
}

std::size_t FluidSystem::removeLeavingParticles() {
    if (models_.empty()) {
        return 0;
    }
    std::vector<unsigned char> remove(fluid_.size(), 0);
    std::size_t marked = 0;
    {
        const models::FluidView v = view();
        const auto& rho = fluid_.scalar("rho");
        for (const auto& m : models_) {
            marked += m->markRemovals(v, rho, remove);
        }
    }
    return marked == 0 ? 0 : removeParticles(remove);
}

std::size_t FluidSystem::removeParticles(const std::vector<unsigned char>& remove) {
    if (remove.size() != fluid_.size()) {
        throw Error("FluidSystem::removeParticles: " + std::to_string(remove.size()) +
                    " flags for " + std::to_string(fluid_.size()) + " particles");
    }
    std::vector<Index> kept;
    kept.reserve(fluid_.size());
    for (std::size_t i = 0; i < remove.size(); ++i) {
        if (!remove[i]) {
            kept.push_back(static_cast<Index>(i));
        }
    }
    const std::size_t removed = fluid_.size() - kept.size();
    if (removed > 0) {
        fluid_.keep(kept);
        ++particleChanges_;
    }
    return removed;
}

void FluidSystem::addParticles(const std::vector<Vec3>& x,
                               const std::vector<Vec3>& u,
                               const std::vector<Index>& id,
                               const std::vector<Index>& phase) {
    const std::size_t added = x.size();
    if (u.size() != added || id.size() != added || phase.size() != added) {
        throw Error(
            "FluidSystem::addParticles: positions, velocities, ids and phases differ "
            "in count");
    }
    if (added == 0) {
        return;
    }
    const std::size_t first = fluid_.size();
    fluid_.resize(first + added);
    auto& positions = fluid_.positions();
    auto& velocities = fluid_.vector("U");
    auto& ids = fluid_.label("id");
    auto& phases = fluid_.label("phase");
    auto& rho = fluid_.scalar("rho");
    for (std::size_t k = 0; k < added; ++k) {
        positions.set(first + k, x[k]);
        velocities.set(first + k, u[k]);
        ids[first + k] = id[k];
        phases[first + k] = phase[k];
        rho[first + k] = restDensity();
    }
    ++particleChanges_;
}

PairView FluidSystem::pairs() const {
    const auto components = [](const sph::VectorField& f, const Real*& x, const Real*& y,
                               const Real*& z) {
        x = f.x();
        y = f.y();
        z = f.z();
    };
    PairView v;
    components(fluid_.positions(), v.X, v.Y, v.Z);
    components(fluid_.vector("U"), v.UX, v.UY, v.UZ);
    const auto& fl = search_.fluidNeighbours();
    v.fluidOffsets = fl.offsets().data();
    v.fluidIndices = fl.indices().data();
    v.walls = !boundary_.empty();
    v.coupled = boundaryCoupled();
    if (v.walls) {
        const auto& bl = search_.boundaryNeighbours();
        v.wallOffsets = bl.offsets().data();
        v.wallIndices = bl.indices().data();
        components(boundary_.positions(), v.BX, v.BY, v.BZ);
        components(boundary_.vector("U"), v.BUX, v.BUY, v.BUZ);
        v.psi = boundary_.scalar("psi").data();
        v.volume = boundary_.scalar("volume").data();
    }
    v.mass = mass();
    return v;
}

template <class K>
void FluidSystem::pressure(const K& k,
                           const std::vector<Real>& p,
                           const std::vector<Real>& rho,
                           sph::VectorField& a) const {
    const PairView pv = pairs();
    const Real m = mass();
    const std::int64_t n = size();
    const Real* ratio = multiphase() ? densityRatio_.data() : nullptr;
    const Index* phase = ratio ? fluid_.label("phase").data() : nullptr;
    const bool plain = ratio && plainPhases_;
    scratch_.resize(fluid_.size());
    Real* q = scratch_.data();
    // As accelerations(): plain divides by the true density and weights by mass.
    parallelFor(0, n, [&](std::int64_t i) {
        const Real r = plain ? rho[i] * ratio[phase[i]] : rho[i];
        q[i] = p[i] / (r * r);
    });
    Real *AX = a.x(), *AY = a.y(), *AZ = a.z();
    parallelFor(0, n, [&](std::int64_t i) {
        const Real qi = q[i];
        Real sx, sy, sz;
        if (!dispersedPhases_.empty() && dispersedPhases_[phase[i]]) {
            sx = sy = sz = 0;  // a dispersed particle: the walls' pressure only
        } else if (plain) {
            pv.fluidGradientSum(
                i, k, m,
                [&](const NeighbourPair& ij, Real) { return ratio[phase[ij.j]] * (qi + q[ij.j]); },
                sx, sy, sz);
        } else {
            pv.fluidGradientSum(
                i, k, m, [&](const NeighbourPair& ij, Real) { return qi + q[ij.j]; }, sx, sy, sz);
        }
        // Mirrored: p_b = p_i and rho_b = rho_i, so the symmetric sum's two terms are equal
        // (plain: the wall of phase i's rest density, psi_b ratio_i).
        pv.addMirroredWallGradient(i, k, plain ? qi * ratio[phase[i]] : qi, sx, sy, sz);
        const Real r = ratio && !plain ? 1 / ratio[phase[i]] : Real(1);
        AX[i] -= r * sx;
        AY[i] -= r * sy;
        AZ[i] -= r * sz;
    });
}

void FluidSystem::addPressureAccelerations(const std::vector<Real>& p,
                                           const std::vector<Real>& rho,
                                           sph::VectorField& a) const {
    std::visit([&](const auto& k) { pressure(k, p, rho, a); }, kernel_);
}

void FluidSystem::predictDensities(const std::vector<Real>& rho,
                                   const sph::VectorField& v,
                                   Real dt,
                                   std::vector<Real>& out) const {
    std::visit(
        [&](const auto& k) {
            const PairView pv = pairs();
            const Real *VX = v.x(), *VY = v.y(), *VZ = v.z();
            const Real m = mass();
            // Plain phases: each neighbour's mass, over phase i's ratio (as densities()).
            const Real* ratio = plainPhases_ ? densityRatio_.data() : nullptr;
            const Index* phase = ratio ? fluid_.label("phase").data() : nullptr;
            out.resize(fluid_.size());
            parallelFor(0, size(), [&](std::int64_t i) {
                const Real ui = VX[i], vi = VY[i], wi = VZ[i];
                Real fluidSum = 0;
                pv.forFluidGradients(i, k, [&](const NeighbourPair& ij, Real g) {
                    const Index j = ij.j;
                    const Real w = ratio ? ratio[phase[j]] : Real(1);
                    fluidSum +=
                        w * g *
                        ((ui - VX[j]) * ij.dx + (vi - VY[j]) * ij.dy + (wi - VZ[j]) * ij.dz);
                });
                if (ratio) {
                    fluidSum /= ratio[phase[i]];
                }
                Real wallSum = 0;
                if (pv.coupled) {
                    pv.forWallGradients(i, k, [&](const NeighbourPair& ib, Real gradient) {
                        const Index b = ib.j;
                        const Real g = pv.psi[b] * gradient;
                        wallSum += g * ((ui - pv.BUX[b]) * ib.dx + (vi - pv.BUY[b]) * ib.dy +
                                        (wi - pv.BUZ[b]) * ib.dz);
                    });
                }
                out[i] = rho[i] + dt * (m * fluidSum + wallSum);
            });
        },
        kernel_);
}

void FluidSystem::integrate(const sph::VectorField& a, Real dt) {
    auto& u = fluid_.vector("U");
    {
        Real *UX = u.x(), *UY = u.y(), *UZ = u.z();
        const Real *AX = a.x(), *AY = a.y(), *AZ = a.z();
        parallelFor(0, size(), [&](std::int64_t i) {
            UX[i] += dt * AX[i];
            UY[i] += dt * AY[i];
            UZ[i] += dt * AZ[i];
        });
    }
    if (!models_.empty()) {
        const models::FluidView v = view();
        const auto& rho = fluid_.scalar("rho");
        for (const auto& m : models_) {
            m->correctVelocities(v, rho, u);
        }
    }
    auto& x = fluid_.positions();
    Real *X = x.x(), *Y = x.y(), *Z = x.z();
    const Real *UX = u.x(), *UY = u.y(), *UZ = u.z();
    parallelFor(0, size(), [&](std::int64_t i) {
        X[i] += dt * UX[i];
        Y[i] += dt * UY[i];
        Z[i] += dt * UZ[i];
    });
}

Real FluidSystem::latticeGradientSum() const {
    return std::visit(
        [&](const auto& k) {
            const Real d = spacing();
            const Real H = k.support();
            const int n = static_cast<int>(std::ceil(H / d));
            Real sum = 0;
            for (int a = -n; a <= n; ++a) {
                for (int b = -n; b <= n; ++b) {
                    for (int c = -n; c <= n; ++c) {
                        const Real r = d * std::sqrt(Real(a * a + b * b + c * c));
                        if (r > 0 && r < H) {
                            const Real g = mass() * k.gradFactor(r) * r;
                            sum += g * g;
                        }
                    }
                }
            }
            return sum;
        },
        kernel_);
}

Real FluidSystem::maxSpeed() const {
    const auto& u = fluid_.vector("U");
    const Real *UX = u.x(), *UY = u.y(), *UZ = u.z();
    std::vector<Partial<Real>> partial(static_cast<std::size_t>(threadCount()) + 1);
    parallelFor(0, size(), [&](std::int64_t i) {
        const Real s2 = UX[i] * UX[i] + UY[i] * UY[i] + UZ[i] * UZ[i];
        Real& m = partial[static_cast<std::size_t>(threadIndex())].value;
        m = std::max(m, s2);
    });
    Real m = 0;
    for (const auto& p : partial) {
        m = std::max(m, p.value);
    }
    return std::sqrt(m);
}

DensityError FluidSystem::densityError(const std::vector<Real>& rho) const {
    const Real rho0 = restDensity();
    struct Acc {
        double sum = 0;
        Real max = 0;
    };
    std::vector<Partial<Acc>> partial(static_cast<std::size_t>(threadCount()) + 1);
    parallelFor(0, size(), [&](std::int64_t i) {
        const Real e = std::max(rho[i] - rho0, Real(0));
        Acc& a = partial[static_cast<std::size_t>(threadIndex())].value;
        a.sum += e;
        a.max = std::max(a.max, e);
    });
    double sum = 0;
    Real mx = 0;
    for (const auto& p : partial) {
        sum += p.value.sum;
        mx = std::max(mx, p.value.max);
    }
    DensityError e;
    if (size() > 0) {
        e.average = 100.0 * sum / (static_cast<double>(size()) * rho0);
        e.maximum = 100.0 * static_cast<double>(mx) / rho0;
    }
    return e;
}

DensityError FluidSystem::relativeError(const std::vector<Real>& excess) const {
    // Blocks of a fixed size, each summed in index order, then the block sums in order:
    // the same additions in the same order whatever the thread count.
    constexpr std::int64_t block = 1024;
    const std::int64_t n = size();
    const std::int64_t blocks = (n + block - 1) / block;
    blockSums_.resize(static_cast<std::size_t>(blocks));
    blockMaxima_.resize(static_cast<std::size_t>(blocks));
    const Real* e = excess.data();
    parallelFor(0, blocks, [&](std::int64_t b) {
        double sum = 0;
        Real mx = 0;
        const std::int64_t end = std::min(n, (b + 1) * block);
        for (std::int64_t i = b * block; i < end; ++i) {
            sum += e[i];
            mx = std::max(mx, e[i]);
        }
        blockSums_[static_cast<std::size_t>(b)] = sum;
        blockMaxima_[static_cast<std::size_t>(b)] = mx;
    });
    double sum = 0;
    Real mx = 0;
    for (std::size_t b = 0; b < blockSums_.size(); ++b) {
        sum += blockSums_[b];
        mx = std::max(mx, blockMaxima_[b]);
    }
    DensityError r;
    if (n > 0) {
        r.average = 100.0 * sum / (static_cast<double>(n) * restDensity());
        r.maximum = 100.0 * static_cast<double>(mx) / restDensity();
    }
    return r;
}

long FluidSystem::countLeaks() {
    if (boundary_.empty()) {
        return 0;
    }
    const PairView pv = pairs();
    const auto& normals = boundary_.vector("normals");
    const Real *NX = normals.x(), *NY = normals.y(), *NZ = normals.z();
    const Real* depth = boundary_.scalar("depth").data();
    auto& flag = fluid_.label("leaked");
    std::vector<Partial<long>> now(static_cast<std::size_t>(threadCount()) + 1);
    std::vector<Partial<long>> fresh(now.size());
    std::visit(
        [&](const auto& k) {
            parallelFor(0, size(), [&](std::int64_t i) {
                Real weighted = 0;
                Real weights = 0;
                pv.forWalls(i, [&](const NeighbourPair& ib) {
                    const Index b = ib.j;
                    const Real w = k.W(ib.r());
                    weighted += w * (ib.dx * NX[b] + ib.dy * NY[b] + ib.dz * NZ[b] - depth[b]);
                    weights += w;
                });
                if (weights > 0 && weighted < 0) {
                    const auto t = static_cast<std::size_t>(threadIndex());
                    ++now[t].value;
                    if (!flag[i]) {
                        flag[i] = 1;
                        ++fresh[t].value;
                    }
                }
            });
        },
        kernel_);
    long count = 0;
    for (std::size_t t = 0; t < now.size(); ++t) {
        count += now[t].value;
        leakedEver_ += fresh[t].value;
    }
    return count;
}

BlowUp FluidSystem::findBlowUp(Real speedLimit) const {
    const auto& x = fluid_.positions();
    const auto& u = fluid_.vector("U");
    const Real limit2 = speedLimit * speedLimit;
    std::vector<Partial<Index>> first(static_cast<std::size_t>(threadCount()) + 1);
    for (auto& f : first) {
        f.value = std::numeric_limits<Index>::max();
    }
    parallelFor(0, size(), [&](std::int64_t i) {
        const Real s2 = u.x()[i] * u.x()[i] + u.y()[i] * u.y()[i] + u.z()[i] * u.z()[i];
        const bool finite = std::isfinite(x.x()[i]) && std::isfinite(x.y()[i]) &&
                            std::isfinite(x.z()[i]) && std::isfinite(s2);
        if (!finite || s2 > limit2) {
            Index& f = first[static_cast<std::size_t>(threadIndex())].value;
            f = std::min(f, static_cast<Index>(i));
        }
    });
    Index worst = std::numeric_limits<Index>::max();
    for (const auto& f : first) {
        worst = std::min(worst, f.value);
    }
    BlowUp b;
    if (worst == std::numeric_limits<Index>::max()) {
        return b;
    }
    b.index = worst;
    b.id = fluid_.label("id")[static_cast<std::size_t>(worst)];
    const Vec3 xi = x[static_cast<std::size_t>(worst)];
    const Vec3 ui = u[static_cast<std::size_t>(worst)];
    std::ostringstream s;
    if (!xi.allFinite()) {
        s << "position is not finite (" << xi.x() << " " << xi.y() << " " << xi.z() << ")";
    } else if (!ui.allFinite()) {
        s << "velocity is not finite (" << ui.x() << " " << ui.y() << " " << ui.z() << ")";
    } else {
        s << "speed " << ui.norm() << " m/s exceeds the blow-up limit " << speedLimit << " m/s";
    }
    b.what = s.str();
    return b;
}

std::size_t FluidSystem::memoryBytes() const {
    const auto setBytes = [](const sph::ParticleSet& s) {
        std::size_t bytes = 0;
        for (const std::string& name : s.attributeNames()) {
            switch (s.kindOf(name)) {
                case sph::AttributeKind::scalar:
                    bytes += s.scalar(name).capacity() * sizeof(Real);
                    break;
                case sph::AttributeKind::vector:
                    bytes += 3 * s.vector(name).size() * sizeof(Real);
                    break;
                case sph::AttributeKind::label:
                    bytes += s.label(name).capacity() * sizeof(Index);
                    break;
            }
        }
        return bytes;
    };
    const auto listBytes = [](const sph::NeighbourList& l) {
        return l.offsets().capacity() * sizeof(std::int64_t) +
               l.indices().capacity() * sizeof(Index);
    };
    return setBytes(fluid_) + setBytes(boundary_) + listBytes(search_.fluidNeighbours()) +
           listBytes(search_.boundaryNeighbours()) + search_.fluidGrid().memoryBytes() +
           search_.boundaryGrid().memoryBytes() + scratch_.capacity() * sizeof(Real);
}

}  // namespace spindrift::solvers
