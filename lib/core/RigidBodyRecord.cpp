#include "core/RigidBodyRecord.h"

#include "core/Dictionary.h"
#include "core/Error.h"

#include <vector>

namespace spindrift {

RigidPose RigidBodyRecord::pose() const {
    RigidPose p;
    p.position = position;
    p.orientation = orientation;
    p.angularVelocity = angularVelocity;
    p.linearVelocity = velocity + angularVelocity.cross(position - centreOfMass);
    return p;
}

std::map<std::string, RigidBodyRecord> RigidBodyRecord::read(const std::filesystem::path& file) {
    const Dictionary d = Dictionary::read(file);
    std::map<std::string, RigidBodyRecord> out;
    for (const std::string& name : d.keys()) {
        if (!d.isDict(name)) {
            throw Error::at(d.location(name), name,
                            "expected a body's subdictionary, found a plain entry");
        }
        const Dictionary& one = d.subDict(name);
        RigidBodyRecord r;
        r.mass = one.get<double>("mass");
        r.centreOfMass = one.get<Vec3d>("centreOfMass");
        r.position = one.get<Vec3d>("position");
        const std::vector<double> q = one.get<std::vector<double>>("orientation");
        if (q.size() != 4) {
            throw Error::at(
                one.location("orientation"), one.scopedKey("orientation"),
                "expected a quaternion (w x y z), found " + std::to_string(q.size()) + " numbers");
        }
        r.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
        r.velocity = one.get<Vec3d>("velocity");
        r.angularVelocity = one.get<Vec3d>("angularVelocity");
        r.fluidForce = one.getOrDefault<Vec3d>("fluidForce", Vec3d::Zero());
        r.fluidTorque = one.getOrDefault<Vec3d>("fluidTorque", Vec3d::Zero());
        out.emplace(name, r);
    }
    d.markUsed();
    return out;
}

void RigidBodyRecord::write(const std::filesystem::path& file,
                            const std::map<std::string, RigidBodyRecord>& bodies) {
    Dictionary d;
    for (const auto& [name, r] : bodies) {
        Dictionary& one = d.subDictOrAdd(name);
        one.set("mass", r.mass);
        one.set("centreOfMass", r.centreOfMass);
        one.set("position", r.position);
        one.set("orientation", std::vector<double>{r.orientation.w(), r.orientation.x(),
                                                   r.orientation.y(), r.orientation.z()});
        one.set("velocity", r.velocity);
        one.set("angularVelocity", r.angularVelocity);
        one.set("fluidForce", r.fluidForce);
        one.set("fluidTorque", r.fluidTorque);
    }
    d.write(file);
}

}  // namespace spindrift
