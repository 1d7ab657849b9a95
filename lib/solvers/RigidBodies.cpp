#include "solvers/RigidBodies.h"

#include "bodies/BodySurface.h"
#include "core/FormatNumber.h"
#include "core/RigidBodyRecord.h"

#include <algorithm>

namespace spindrift::solvers {

RigidBodies::RigidBodies(const std::filesystem::path& boundaryDir,
                         const std::vector<std::string>& names,
                         const std::vector<Motion>& motions,
                         const std::vector<std::optional<SolidProperties>>& solids,
                         const Vec3d& gravity,
                         double margin)
    : motions_(motions) {
    if (std::none_of(motions.begin(), motions.end(), [](const Motion& m) { return m.dynamic(); })) {
        return;
    }
    world_ = std::make_unique<bodies::RigidBodyWorld>(gravity, margin);
    for (std::size_t k = 0; k < names.size(); ++k) {
        const auto file = boundaryDir / (names[k] + ".ply");
        if (!motions[k].moving()) {
            const bodies::BodySurface wall =
                bodies::BodySurface::forContact(boundaryDir / (names[k] + ".vdb"), file);
            world_->addStatic(wall.vertices, wall.triangles);
            continue;
        }
        const bodies::BodySurface surface = bodies::BodySurface::read(file);
        if (!motions[k].dynamic()) {
            // A prescribed motion: its surface is in its body frame, placed each step.
            walls_.push_back({k, world_->addMovingWall(surface.vertices, surface.triangles)});
            continue;
        }
        const SolidProperties solid =
            k < solids.size() && solids[k]
                ? *solids[k]
                : SolidProperties::ofSurface(surface.vertices, surface.triangles);
        const double mass =
            motions[k].mass() > 0 ? motions[k].mass() : motions[k].density() * solid.volume;
        Body b;
        b.name = names[k];
        b.boundary = k;
        b.world = world_->addBody(mass, solid, surface.vertices, motions[k].planeNormal());
        b.volume = solid.volume;
        b.state = world_->state(b.world);
        bodies_.push_back(b);
    }
}

void RigidBodies::restore(const std::filesystem::path& timeDir, double t, FluidSystem& system) {
    for (const auto& [boundary, wall] : walls_) {
        world_->setWallPose(wall, motions_[boundary].pose(t), true);
    }
    const auto file = timeDir / "uniform" / "rigidBodies";
    std::map<std::string, RigidBodyRecord> saved;
    if (std::filesystem::is_regular_file(file)) {
        saved = RigidBodyRecord::read(file);
    }
    for (Body& b : bodies_) {
        bodies::BodyState s = world_->state(b.world);
        if (const auto it = saved.find(b.name); it != saved.end()) {
            s.centre = it->second.centreOfMass;
            s.orientation = it->second.orientation;
            s.velocity = it->second.velocity;
            s.angularVelocity = it->second.angularVelocity;
        } else {
            const RigidPose start = motions_[b.boundary].pose(0);
            s.velocity = start.linearVelocity;
            s.angularVelocity = start.angularVelocity;
        }
        world_->setState(b.world, s);
        b.state = s;
        system.setBodyPose(b.boundary, world_->pose(b.world));
    }
}

void RigidBodies::step(FluidSystem& system, double t, double dt) {
    for (const auto& [boundary, wall] : walls_) {
        world_->setWallPose(wall, motions_[boundary].pose(t));
    }
    std::vector<Vec3d> centres(motions_.size(), Vec3d::Zero());
    for (const Body& b : bodies_) {
        centres[b.boundary] = world_->state(b.world).centre;
    }
    const std::vector<FluidSystem::BodyLoad> loads = system.bodyLoads(centres);
    for (Body& b : bodies_) {
        b.load = loads[b.boundary];
        world_->applyLoad(b.world, b.load.force, b.load.torque);
    }
    world_->step(dt);
    for (Body& b : bodies_) {
        // The state goes on from what a restart would read: Bullet's rotation matrix set
        // again from the orientation written (a quaternion does not give the matrix it
        // came from back to the bit), so a restarted run steps from the same bits.
        b.state = world_->state(b.world);
        world_->setState(b.world, b.state);
        system.setBodyPose(b.boundary, world_->pose(b.world));
    }
}

void RigidBodies::write(const std::filesystem::path& file) const {
    std::map<std::string, RigidBodyRecord> out;
    for (const Body& b : bodies_) {
        const bodies::BodyState& s = b.state;
        RigidBodyRecord& r = out[b.name];
        r.mass = world_->mass(b.world);
        r.centreOfMass = s.centre;
        r.position = world_->pose(b.world).position;
        r.orientation = s.orientation;
        r.velocity = s.velocity;
        r.angularVelocity = s.angularVelocity;
        r.fluidForce = b.load.force;
        r.fluidTorque = b.load.torque;
    }
    RigidBodyRecord::write(file, out);
}

std::vector<std::string> RigidBodies::describe() const {
    std::vector<std::string> lines;
    for (const Body& b : bodies_) {
        const bodies::BodyState& s = b.state;
        lines.push_back(b.name + ": rigid body of " + formatNumber("%.4g", world_->mass(b.world)) +
                        " kg, volume " + formatNumber("%.4g", b.volume) + " m^3 (mean density " +
                        formatNumber("%.4g", world_->mass(b.world) / b.volume) +
                        " kg/m^3), centre of mass " + formatVector("%.4g", s.centre));
    }
    return lines;
}

}  // namespace spindrift::solvers
