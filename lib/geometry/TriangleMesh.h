#pragma once

#include "core/Types.h"
#include "geometry/BoundingBox.h"

#include <Eigen/Geometry>

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace spindrift::geometry {

/// An indexed triangle surface: the exchange type between sphSample (scene geometry),
/// sphSurface (meshes from particles) and sphRender (what it ray casts).
///
/// Plain data, as libigl's V/F pair: `vertices` (#V, m), `triangles` (#T vertex-index
/// triples, counter-clockwise seen from outside, so that normals point out of a closed
/// surface), optional `normals` (#V unit vectors, or empty) and named per-vertex float
/// `attributes` (each #V values; a vector attribute is stored as three scalars `U.x`, `U.y`,
/// `U.z`, as PLY properties are).
///
/// Reading goes through assimp (OBJ, STL, OFF, glTF/GLB, FBX and whatever else assimp
/// knows), with all meshes of a scene flattened into one, node transforms applied, triangulated
/// and identical vertices joined. PLY files are read by our own reader (PlyReader), so
/// attributes written by `save` come back (assimp drops them).
/// Writing is our own: binary little-endian PLY (with normals and attributes), OBJ (with
/// normals) and binary STL, chosen by extension; files appear atomically (temporary + rename).
class TriangleMesh {
public:
    using Triangle = std::array<int, 3>;

    std::vector<Vec3f> vertices;                           ///< #V positions, m
    std::vector<Triangle> triangles;                       ///< #T indices into `vertices`
    std::vector<Vec3f> normals;                            ///< #V unit normals, or empty
    std::map<std::string, std::vector<float>> attributes;  ///< name -> #V values

    /// Loads a surface file (any format assimp reads). Throws spindrift::Error naming the file
    /// when it is missing, unreadable, or holds no triangles.
    static TriangleMesh load(const std::filesystem::path& file);

    /// Writes by extension: `.ply` binary little-endian PLY (normals, attributes), `.obj`
    /// (normals; attributes are dropped), `.stl` binary STL. Written through an AtomicFile
    /// so readers never see half a file. Throws spindrift::Error for another
    /// extension or an I/O failure.
    void save(const std::filesystem::path& file) const;

    std::size_t vertexCount() const { return vertices.size(); }
    std::size_t triangleCount() const { return triangles.size(); }
    bool empty() const { return triangles.empty(); }

    /// Throws spindrift::Error (naming `what`, e.g. the file) when a triangle index is out of
    /// range or normals/attributes have the wrong length.
    void checkConsistent(const std::string& what) const;

    /// Transforms: each returns *this for chaining. Normals follow (inverse transpose), and a
    /// mirroring transform (negative determinant) swaps the winding so that the surface stays
    /// outward oriented.
    TriangleMesh& transform(const Eigen::Affine3d& t);
    TriangleMesh& translate(const Vec3d& offset);
    TriangleMesh& scale(double factor);
    TriangleMesh& scale(const Vec3d& factors);
    /// Rotation by `angle` radians about `axis` (need not be unit) through the origin.
    TriangleMesh& rotate(const Vec3d& axis, double angle);
    TriangleMesh& rotate(const Eigen::Matrix3d& rotation);

    /// Appends `other` (its attributes are kept only where both meshes have them).
    TriangleMesh& append(const TriangleMesh& other);
    /// Reverses every triangle's winding and negates the normals.
    TriangleMesh& flip();

    BoundingBox boundingBox() const;
    /// Total area, m^2.
    double area() const;
    /// Enclosed volume by the divergence theorem, m^3: positive for a closed, outward oriented
    /// surface, negative if inward; meaningless for an open surface.
    double volume() const;
    /// Unit face normal of triangle `t` (zero for a degenerate triangle).
    Vec3d faceNormal(std::size_t t) const;
    /// Fills `normals` with area-weighted averages of the face normals.
    void computeVertexNormals();

    /// True when every undirected edge is shared by exactly two triangles that traverse it in
    /// opposite directions: closed, edge-manifold and consistently oriented.
    bool isClosedManifold() const;
};

}  // namespace spindrift::geometry
