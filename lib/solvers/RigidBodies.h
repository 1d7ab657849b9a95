#pragma once

#include "bodies/RigidBodyWorld.h"
#include "core/Motion.h"
#include "solvers/FluidSystem.h"

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace spindrift::solvers {

/// The case's dynamic bodies (boundaries whose motion is `rigidBody`) coupled two-way to
/// the fluid after Akinci et al. 2012: after each fluid step the fluid's pressure and
/// friction on each body's wall particles (FluidSystem::bodyLoads) and gravity move it,
/// with its contacts against the other bodies and the static walls resolved by Bullet
/// (bodies::RigidBodyWorld); its wall particles then carry its velocity back into the
/// fluid. Mass, centre and inertia come from the body's closed surface
/// (`constant/boundary/<name>.ply`) and its density or mass; each time folder gets
/// `<time>/uniform/rigidBodies` (each body's mass, centre, orientation, velocities and the
/// fluid's last load), which a restart reads back and sphRender draws the body by.
class RigidBodies {
public:
    /// `names` and `motions`: every boundary of the case in body order; `boundaryDir`:
    /// constant/boundary; `margin`: Bullet's contact margin (m).
    /// `solids`: each body's solid as sphSample recorded it (from its shape), else its
    /// surface mesh's is used.
    RigidBodies(const std::filesystem::path& boundaryDir,
                const std::vector<std::string>& names,
                const std::vector<Motion>& motions,
                const std::vector<std::optional<SolidProperties>>& solids,
                const Vec3d& gravity,
                double margin);

    bool empty() const { return bodies_.empty(); }
    /// Sets the bodies' state from `<timeDir>/uniform/rigidBodies` when there is one,
    /// else from their motions' start velocities, and hands their poses to `system`.
    /// The walls with a prescribed motion go to where they are at `t` (s), the start.
    void restore(const std::filesystem::path& timeDir, double t, FluidSystem& system);
    /// After a fluid step of dt (s) that ended at t (s): the fluid's loads and gravity move
    /// the bodies, against the walls with a prescribed motion where they are at t, and
    /// their new poses go to `system` (placeBoundaries() then moves their particles).
    void step(FluidSystem& system, double t, double dt);
    void write(const std::filesystem::path& file) const;
    std::vector<std::string> describe() const;

private:
    struct Body {
        std::string name;
        std::size_t boundary;  ///< its index among the case's boundaries
        std::size_t world;     ///< its index in the world
        double volume;
        FluidSystem::BodyLoad load;  ///< the fluid's, last step
        bodies::BodyState state;     ///< as written, and as the world was last set
    };
    std::unique_ptr<bodies::RigidBodyWorld> world_;
    std::vector<Body> bodies_;
    std::vector<Motion> motions_;
    /// Walls with a prescribed motion: (boundary index, index among the world's walls).
    std::vector<std::pair<std::size_t, std::size_t>> walls_;
};

}  // namespace spindrift::solvers
