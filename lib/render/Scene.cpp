#include "render/Scene.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "geometry/TriangleMesh.h"
#include "render/OctahedralNormal.h"

#include <atomic>
#include <string>

namespace spindrift::render {

namespace {

RTCBuildQuality toEmbree(Scene::BuildQuality q) {
    switch (q) {
        case Scene::BuildQuality::low:
            return RTC_BUILD_QUALITY_LOW;
        case Scene::BuildQuality::medium:
            return RTC_BUILD_QUALITY_MEDIUM;
        case Scene::BuildQuality::high:
            return RTC_BUILD_QUALITY_HIGH;
    }
    return RTC_BUILD_QUALITY_MEDIUM;
}

const char* errorName(RTCError e) {
    switch (e) {
        case RTC_ERROR_NONE:
            return "no error";
        case RTC_ERROR_INVALID_ARGUMENT:
            return "invalid argument";
        case RTC_ERROR_INVALID_OPERATION:
            return "invalid operation";
        case RTC_ERROR_OUT_OF_MEMORY:
            return "out of memory";
        case RTC_ERROR_UNSUPPORTED_CPU:
            return "unsupported CPU";
        case RTC_ERROR_CANCELLED:
            return "cancelled";
        default:
            return "unknown error";
    }
}

/// Embree intersection filter of a culled mesh: rejects the hits on the culled side. Embree's
/// geometric normal Ng is (v1 - v0) x (v2 - v0), unnormalised (its API's convention: front
/// faces are counter-clockwise), the outward normal the renderer's shading uses; reading it
/// from the hit spares the filter the triangle's indices and vertices.
void cullFilter(const RTCFilterFunctionNArguments* args) {
    const auto* g = static_cast<const Scene::Geometry*>(args->geometryUserPtr);
    const bool front = g->culling == Scene::Culling::front;
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) {
            continue;
        }
        const float facing =  // < 0: the ray meets the front face
            RTCHitN_Ng_x(args->hit, args->N, i) * RTCRayN_dir_x(args->ray, args->N, i) +
            RTCHitN_Ng_y(args->hit, args->N, i) * RTCRayN_dir_y(args->ray, args->N, i) +
            RTCHitN_Ng_z(args->hit, args->N, i) * RTCRayN_dir_z(args->ray, args->N, i);
        if (front ? facing < 0.0f : facing > 0.0f) {
            args->valid[i] = 0;
        }
    }
}

}  // namespace

Scene::Scene(BuildQuality quality) : quality_(quality) {
    device_ = rtcNewDevice(nullptr);
    if (!device_) {
        throw Error(std::string("Embree: cannot create a device: ") +
                    errorName(rtcGetDeviceError(nullptr)));
    }
    all_ = rtcNewScene(device_);
    solid_ = rtcNewScene(device_);
    checkDevice("rtcNewScene");
}

Scene::~Scene() {
    for (RTCScene s : {all_, solid_}) {
        if (s) {
            rtcReleaseScene(s);
        }
    }
    if (device_) {
        rtcReleaseDevice(device_);
    }
}

void Scene::checkDevice(const char* what) const {
    const RTCError e = rtcGetDeviceError(device_);
    if (e != RTC_ERROR_NONE) {
        throw Error(std::string("Embree: ") + what + ": " + errorName(e));
    }
}

int Scene::addMaterial(const Material& m) {
    materials_.push_back(m);
    return int(materials_.size()) - 1;
}

void Scene::attach(RTCGeometry g, Geometry info, bool castsShadow, bool water) {
    // The entry lives behind a unique_ptr, so the address the filter callback holds is stable.
    auto entry = std::make_unique<Geometry>(std::move(info));
    rtcSetGeometryBuildQuality(g, toEmbree(quality_));
    rtcSetGeometryMask(g, visibleMask | (castsShadow ? shadowMask : 0u));
    if (entry->culling != Culling::none) {
        rtcSetGeometryUserData(g, entry.get());
        rtcSetGeometryIntersectFilterFunction(g, cullFilter);
    }
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(all_, g);
    if (!water) {
        rtcAttachGeometry(solid_, g);
        ++solidCount_;
    }
    rtcReleaseGeometry(g);
    checkDevice("attach geometry");
    if (id != geometries_.size()) {
        throw Error("Embree: unexpected geometry id " + std::to_string(id));
    }
    primitives_ += entry->count;
    geometries_.push_back(std::move(entry));
}

unsigned Scene::addMesh(std::span<const Vec3f> vertices,
                        std::span<const std::array<int, 3>> triangles,
                        std::span<const Vec3f> normals,
                        int material,
                        Culling culling,
                        bool castsShadow) {
    if (material < 0 || std::size_t(material) >= materials_.size()) {
        throw Error("render scene: mesh material " + std::to_string(material) + " was not added");
    }
    if (!normals.empty() && normals.size() != vertices.size()) {
        throw Error("render scene: expected " + std::to_string(vertices.size()) +
                    " vertex normals, found " + std::to_string(normals.size()));
    }
    if (triangles.empty()) {
        return RTC_INVALID_GEOMETRY_ID;
    }
    RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertices.size()));
    auto* t = static_cast<std::uint32_t*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(std::uint32_t), triangles.size()));
    if (!v || !t) {
        rtcReleaseGeometry(g);
        checkDevice("mesh buffers");
        throw Error("Embree: cannot allocate mesh buffers");
    }
    // Copied in parallel: the first touch of Embree's new buffers (page faults) is most of it.
    parallelFor(0, std::int64_t(vertices.size()), [&](std::int64_t i) {
        v[3 * i] = vertices[std::size_t(i)].x();
        v[3 * i + 1] = vertices[std::size_t(i)].y();
        v[3 * i + 2] = vertices[std::size_t(i)].z();
    });
    for (const Vec3f& p : vertices) {
        bounds_.extend(p.cast<double>());
    }
    const auto nv = std::int64_t(vertices.size());
    const auto valid = [nv](int idx) { return idx >= 0 && idx < nv; };
    std::atomic<bool> bad{false};
    parallelFor(0, std::int64_t(triangles.size()), [&](std::int64_t i) {
        for (int k = 0; k < 3; ++k) {
            const int idx = triangles[std::size_t(i)][k];
            if (!valid(idx)) {
                bad.store(true, std::memory_order_relaxed);
            }
            t[3 * i + k] = std::uint32_t(idx);
        }
    });
    if (bad) {
        for (std::size_t i = 0; i < triangles.size(); ++i) {
            for (int k = 0; k < 3; ++k) {
                if (!valid(triangles[i][k])) {
                    rtcReleaseGeometry(g);
                    throw Error("render scene: triangle " + std::to_string(i) +
                                " has vertex index " + std::to_string(triangles[i][k]) +
                                ", expected 0.." + std::to_string(nv - 1));
                }
            }
        }
    }
    Geometry info;
    info.kind = Kind::mesh;
    info.material = material;
    info.vertices = v;
    info.triangles = t;
    if (!normals.empty()) {
        std::vector<std::uint32_t> packed(normals.size());
        parallelFor(0, std::int64_t(normals.size()), [&](std::int64_t i) {
            packed[std::size_t(i)] = OctahedralNormal::encode(normals[std::size_t(i)]);
        });
        info.cornerNormals.resize(3 * triangles.size());
        parallelFor(0, std::int64_t(triangles.size()), [&](std::int64_t i) {
            for (int k = 0; k < 3; ++k) {
                info.cornerNormals[3 * std::size_t(i) + k] =
                    packed[std::size_t(triangles[std::size_t(i)][k])];
            }
        });
    }
    info.count = triangles.size();
    info.culling = culling;
    const bool water = materials_[material].type == Material::Type::water;
    attach(g, std::move(info), castsShadow && !water, water);
    return unsigned(geometries_.size() - 1);
}

unsigned Scene::addMesh(const geometry::TriangleMesh& mesh,
                        int material,
                        Culling culling,
                        bool castsShadow) {
    return addMesh(mesh.vertices, mesh.triangles, mesh.normals, material, culling, castsShadow);
}

unsigned Scene::addPoints(Kind kind,
                          std::span<const Vec3f> centres,
                          float radius,
                          std::span<const float> radii,
                          std::span<const Vec3f> colours,
                          int material) {
    if (kind == Kind::mesh) {
        throw Error("render scene: addPoints takes spheres or discs");
    }
    if (material < 0 || std::size_t(material) >= materials_.size()) {
        throw Error("render scene: point material " + std::to_string(material) + " was not added");
    }
    if (!radii.empty() && radii.size() != centres.size()) {
        throw Error("render scene: expected " + std::to_string(centres.size()) + " radii, found " +
                    std::to_string(radii.size()));
    }
    if (!colours.empty() && colours.size() != centres.size()) {
        throw Error("render scene: expected " + std::to_string(centres.size()) +
                    " colours, found " + std::to_string(colours.size()));
    }
    if (centres.empty()) {
        return RTC_INVALID_GEOMETRY_ID;
    }
    RTCGeometry g = rtcNewGeometry(device_, kind == Kind::spheres ? RTC_GEOMETRY_TYPE_SPHERE_POINT
                                                                  : RTC_GEOMETRY_TYPE_DISC_POINT);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), centres.size()));
    if (!v) {
        rtcReleaseGeometry(g);
        checkDevice("point buffer");
        throw Error("Embree: cannot allocate the point buffer");
    }
    for (std::size_t i = 0; i < centres.size(); ++i) {
        const float r = radii.empty() ? radius : radii[i];
        v[4 * i] = centres[i].x();
        v[4 * i + 1] = centres[i].y();
        v[4 * i + 2] = centres[i].z();
        v[4 * i + 3] = r;
        bounds_.extend((centres[i] - Vec3f::Constant(r)).cast<double>());
        bounds_.extend((centres[i] + Vec3f::Constant(r)).cast<double>());
    }
    Geometry info;
    info.kind = kind;
    info.material = material;
    info.vertices = v;
    info.colours.assign(colours.begin(), colours.end());
    info.count = centres.size();
    const bool water = materials_[material].type == Material::Type::water;
    attach(g, std::move(info), !water, water);
    return unsigned(geometries_.size() - 1);
}

void Scene::commit() {
    for (RTCScene s : {all_, solid_}) {
        rtcSetSceneBuildQuality(s, toEmbree(quality_));
        rtcCommitScene(s);
    }
    checkDevice("rtcCommitScene");
}

void Scene::intersect(RTCIntersectContext* context, RTCRayHit& rh) const {
    rtcIntersect1(all_, context, &rh);
}

void Scene::intersect16(const int* valid, RTCIntersectContext* context, RTCRayHit16& rh) const {
    rtcIntersect16(valid, all_, context, &rh);
}

void Scene::occluded(RTCIntersectContext* context, RTCRay& ray) const {
    if (solidCount_ > 0) {
        rtcOccluded1(solid_, context, &ray);
    }
}

void Scene::occluded16(const int* valid, RTCIntersectContext* context, RTCRay16& ray) const {
    if (solidCount_ > 0) {
        rtcOccluded16(valid, solid_, context, &ray);
    }
}

}  // namespace spindrift::render
