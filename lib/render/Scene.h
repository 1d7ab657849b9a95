#pragma once

#include "core/Types.h"
#include "geometry/BoundingBox.h"
#include "render/Material.h"

#include <embree3/rtcore.h>

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace spindrift::geometry {
class TriangleMesh;
}

namespace spindrift::render {

/// What a renderer ray casts: triangle meshes and point primitives (spheres, ray-facing discs)
/// in one Embree 3 scene (Wald et al. 2014, "Embree: a kernel framework for efficient CPU ray
/// tracing"), each geometry with a material and, for points, optional per-point colours.
///
/// Geometries are added, then `commit` builds the BVH at the quality given to the constructor
/// (for the scene and for each geometry: Embree builds a geometry's BVH at the geometry's own
/// quality, medium unless set). A scene whose meshes change every frame (the fluid surface)
/// wants BuildQuality::low: Embree's Morton builder takes about a quarter of the time of the
/// medium (SAH) builder, for slightly slower traversal. Water geometries carry no shadow-ray mask
/// bit: water refracts sunlight instead of blocking it, and caustics are beyond this renderer.
///
/// Two Embree scenes hold the geometries: one with all of them, for camera and secondary rays
/// (one traversal per ray: tracing a solid scene and then a water scene cost an API call, a ray
/// set-up and a second traversal each, 7% of the shaded water benchmark's CPU time), and one
/// without water, for shadow rays, which so never traverse the fluid surface (a mask test only
/// comes at the leaves). A solid geometry is attached to both, so its BVH is built twice; water,
/// the large and changing mesh, once.
class Scene {
public:
    enum class BuildQuality { low, medium, high };
    enum class Kind { mesh, spheres, discs };
    /// Which faces of a mesh camera and secondary rays ignore: `front` faces (whose outward
    /// normal faces the ray) or `back` faces. Culling the front faces of a closed tank opens
    /// its near walls to the camera, a cutaway. Shadow rays do not cull.
    enum class Culling { none, front, back };

    /// Ray-mask bits: camera and secondary rays see everything, shadow rays only casters.
    static constexpr unsigned visibleMask = 0x1u;
    static constexpr unsigned shadowMask = 0x2u;

    /// What the shader needs to know about one geometry.
    struct Geometry {
        Kind kind = Kind::mesh;
        int material = 0;
        const float* vertices = nullptr;           ///< mesh: #V x 3 (Embree buffer); points: #P x 4
        const std::uint32_t* triangles = nullptr;  ///< mesh: #T x 3 (Embree buffer)
        /// mesh: #T x 3 vertex normals, each triangle's three corners in order, packed by
        /// OctahedralNormal; empty: shaded flat. Per triangle, so that shading a hit reads one
        /// 12-byte record (the vertex buffer and indices are not needed: Embree gives the
        /// geometric normal).
        std::vector<std::uint32_t> cornerNormals;
        std::vector<Vec3f> colours;       ///< points: #P linear RGB, or empty (material)
        std::size_t count = 0;            ///< #triangles or #points
        Culling culling = Culling::none;  ///< mesh: faces camera rays ignore
    };

    explicit Scene(BuildQuality quality = BuildQuality::low);
    ~Scene();
    Scene(const Scene&) = delete;
    Scene& operator=(const Scene&) = delete;

    /// Adds a material; returns its index for the add* calls.
    int addMaterial(const Material& m);

    /// Adds a triangle mesh (vertices in m). Normals (#V) are used for smooth shading when
    /// given, else faces are shaded flat. Returns the Embree geometry id, or
    /// RTC_INVALID_GEOMETRY_ID for a mesh without triangles (nothing is added). Throws
    /// spindrift::Error for an out-of-range index or material. `castsShadow` false leaves the
    /// mesh out of shadow rays (water never casts one).
    unsigned addMesh(std::span<const Vec3f> vertices,
                     std::span<const std::array<int, 3>> triangles,
                     std::span<const Vec3f> normals,
                     int material,
                     Culling culling = Culling::none,
                     bool castsShadow = true);
    unsigned addMesh(const geometry::TriangleMesh& mesh,
                     int material,
                     Culling culling = Culling::none,
                     bool castsShadow = true);

    /// Adds #P spheres (or discs facing each ray) of centres `centres` (m) and one `radius` (m)
    /// or per-point `radii` (#P, m; empty: all `radius`). `colours` (#P linear RGB) overrides
    /// the material's colour when not empty. Returns the geometry id, or
    /// RTC_INVALID_GEOMETRY_ID when there are no points.
    unsigned addPoints(Kind kind,
                       std::span<const Vec3f> centres,
                       float radius,
                       std::span<const float> radii,
                       std::span<const Vec3f> colours,
                       int material);

    /// Builds the acceleration structure; call once after the last add. Throws
    /// spindrift::Error carrying Embree's message when the build fails.
    void commit();

    /// Nearest hit; `geomID` is the index of geometry().
    void intersect(RTCIntersectContext* context, RTCRayHit& rayHit) const;
    /// As intersect, for the lanes of `valid` (-1 active, 0 inactive).
    void intersect16(const int* valid, RTCIntersectContext* context, RTCRayHit16& rayHit) const;
    /// Shadow rays: the non-water scene only (tfar becomes -inf where occluded).
    void occluded(RTCIntersectContext* context, RTCRay& ray) const;
    void occluded16(const int* valid, RTCIntersectContext* context, RTCRay16& ray) const;
    /// The non-water Embree scene (everything that can cast a shadow).
    RTCScene solidHandle() const { return solid_; }
    const Geometry& geometry(unsigned id) const { return *geometries_[id]; }
    std::size_t geometryCount() const { return geometries_.size(); }
    const Material& material(int index) const { return materials_[std::size_t(index)]; }
    std::size_t materialCount() const { return materials_.size(); }
    /// Bounds of everything added, m.
    const geometry::BoundingBox& bounds() const { return bounds_; }
    /// Number of triangles and points added.
    std::size_t primitiveCount() const { return primitives_; }

private:
    void attach(RTCGeometry g, Geometry info, bool castsShadow, bool water);
    void checkDevice(const char* what) const;

    BuildQuality quality_;
    RTCDevice device_ = nullptr;
    RTCScene all_ = nullptr;      ///< every geometry; its geometry ids are geometries_' indices
    RTCScene solid_ = nullptr;    ///< everything but water: what shadow rays can hit
    std::size_t solidCount_ = 0;  ///< geometries in solid_
    /// Stable addresses: Embree's filter callbacks hold a pointer to their geometry's entry.
    std::vector<std::unique_ptr<Geometry>> geometries_;
    std::vector<Material> materials_;
    geometry::BoundingBox bounds_;
    std::size_t primitives_ = 0;
};

}  // namespace spindrift::render
