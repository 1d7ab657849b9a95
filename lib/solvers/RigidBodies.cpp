#include "solvers/RigidBodies.h"

#include "bodies/BodySurface.h"
#include "core/Dictionary.h"
#include "core/Error.h"
#include "core/FormatNumber.h"

namespace spindrift::solvers {

namespace {

std::string vec(const Vec3d& v) {
    return formatNumber("(%.4g ", v.x()) + formatNumber("%.4g ", v.y()) +
           formatNumber("%.4g)", v.z());
}

}  // namespace

RigidBodies::RigidBodies(const std::filesystem::path& boundaryDir,
                         const std::vector<std::string>& names,
                         const std::vector<Motion>& motions,
                         const std::vector<std::optional<SolidProperties>>& solids,
                         const Vec3d& gravity,
                         double margin)
    : motions_(motions) {
    bool any = false;
    for (const Motion& m : motions) {
        any = any || m.dynamic();
    }
    if (!any) {
        return;
    }
    world_ = std::make_unique<bodies::RigidBodyWorld>(gravity, margin);
    for (std::size_t k = 0; k < names.size(); ++k) {
        const auto file = boundaryDir / (names[k] + ".ply");
        if (motions[k].moving() && !motions[k].dynamic()) {
            continue;  // a prescribed motion: the fluid's, not a contact partner (yet)
        }
        const bodies::BodySurface surface = bodies::BodySurface::read(file);
        if (!motions[k].dynamic()) {
            world_->addStatic(surface.vertices, surface.triangles);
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
        b.world = world_->addBody(mass, solid, surface.vertices);
        b.volume = solid.volume;
        bodies_.push_back(b);
    }
}

void RigidBodies::restore(const std::filesystem::path& timeDir, FluidSystem& system) {
    const auto file = timeDir / "uniform" / "rigidBodies";
    Dictionary saved;
    if (std::filesystem::is_regular_file(file)) {
        saved = Dictionary::read(file);
    }
    for (const Body& b : bodies_) {
        bodies::BodyState s = world_->state(b.world);
        if (const Dictionary* d = saved.findDict(b.name)) {
            s.centre = d->get<Vec3d>("centreOfMass");
            const std::vector<double> q = d->get<std::vector<double>>("orientation");
            if (q.size() != 4) {
                throw Error::at(d->location("orientation"), d->scopedKey("orientation"),
                                "expected a quaternion (w x y z), found " +
                                    std::to_string(q.size()) + " numbers");
            }
            s.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
            s.velocity = d->get<Vec3d>("velocity");
            s.angularVelocity = d->get<Vec3d>("angularVelocity");
        } else {
            const RigidPose start = motions_[b.boundary].pose(0);
            s.velocity = start.linearVelocity;
            s.angularVelocity = start.angularVelocity;
        }
        world_->setState(b.world, s);
        system.setBodyPose(b.boundary, world_->pose(b.world));
    }
    saved.markUsed();
}

void RigidBodies::step(FluidSystem& system, double dt) {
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
    for (const Body& b : bodies_) {
        system.setBodyPose(b.boundary, world_->pose(b.world));
    }
}

void RigidBodies::write(const std::filesystem::path& file) const {
    Dictionary d;
    for (const Body& b : bodies_) {
        const bodies::BodyState s = world_->state(b.world);
        Dictionary& one = d.subDictOrAdd(b.name);
        one.set("mass", world_->mass(b.world));
        one.set("centreOfMass", s.centre);
        one.set("orientation", std::vector<double>{s.orientation.w(), s.orientation.x(),
                                                   s.orientation.y(), s.orientation.z()});
        one.set("velocity", s.velocity);
        one.set("angularVelocity", s.angularVelocity);
        one.set("fluidForce", b.load.force);
        one.set("fluidTorque", b.load.torque);
    }
    d.write(file);
}

std::vector<std::string> RigidBodies::describe() const {
    std::vector<std::string> lines;
    for (const Body& b : bodies_) {
        const bodies::BodyState s = world_->state(b.world);
        lines.push_back(b.name + ": rigid body of " + formatNumber("%.4g", world_->mass(b.world)) +
                        " kg, volume " + formatNumber("%.4g", b.volume) + " m^3 (mean density " +
                        formatNumber("%.4g", world_->mass(b.world) / b.volume) +
                        " kg/m^3), centre of mass " + vec(s.centre));
    }
    return lines;
}

}  // namespace spindrift::solvers
