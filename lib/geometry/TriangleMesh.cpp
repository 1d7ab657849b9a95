#include "geometry/TriangleMesh.h"

#include "core/Error.h"
#include "core/PositionLimit.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <sstream>
#include <unordered_map>

// The mesh itself: checks, transforms, measures. Its files: MeshImport.cpp (load) and
// MeshWriter.cpp (save).

namespace spindrift::geometry {

void TriangleMesh::checkConsistent(const std::string& what) const {
    const auto n = static_cast<long long>(vertices.size());
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        for (int k : triangles[t]) {
            if (k < 0 || k >= n) {
                throw Error::at({what, 0}, "",
                                "triangle " + std::to_string(t) + " has vertex index " +
                                    std::to_string(k) + ", expected 0.." + std::to_string(n - 1));
            }
        }
    }
    for (std::size_t v = 0; v < vertices.size(); ++v) {
        for (int c = 0; c < 3; ++c) {
            if (!admissibleCoordinate(vertices[v][c])) {
                std::ostringstream m;
                m << "vertex " << v << ": component "
                  << "xyz"[c] << " = " << vertices[v][c]
                  << ": expected a finite coordinate of at most " << maxPositionMagnitude
                  << " m in magnitude";
                throw Error::at({what, 0}, "", m.str());
            }
        }
    }
    if (!normals.empty() && normals.size() != vertices.size()) {
        throw Error::at({what, 0}, "",
                        "expected " + std::to_string(vertices.size()) + " normals, found " +
                            std::to_string(normals.size()));
    }
    for (const auto& [name, values] : attributes) {
        if (values.size() != vertices.size()) {
            throw Error::at({what, 0}, "",
                            "attribute '" + name + "': expected " +
                                std::to_string(vertices.size()) + " values, found " +
                                std::to_string(values.size()));
        }
    }
}

TriangleMesh& TriangleMesh::transform(const Eigen::Affine3d& t) {
    const Eigen::Matrix3d linear = t.linear();
    for (auto& v : vertices) {
        v = (t * v.cast<double>()).cast<float>();
    }
    if (!normals.empty()) {
        const Eigen::Matrix3d nm = linear.inverse().transpose();
        for (auto& n : normals) {
            n = (nm * n.cast<double>()).normalized().cast<float>();
        }
    }
    if (linear.determinant() < 0) {
        // A mirror turns counter-clockwise into clockwise; swap two corners to keep the outside
        // out.
        for (auto& tri : triangles) {
            std::swap(tri[1], tri[2]);
        }
    }
    return *this;
}

TriangleMesh& TriangleMesh::translate(const Vec3d& offset) {
    return transform(Eigen::Affine3d(Eigen::Translation3d(offset)));
}

TriangleMesh& TriangleMesh::scale(double factor) {
    return scale(Vec3d::Constant(factor));
}

TriangleMesh& TriangleMesh::scale(const Vec3d& factors) {
    return transform(Eigen::Affine3d(Eigen::Scaling(factors)));
}

TriangleMesh& TriangleMesh::rotate(const Vec3d& axis, double angle) {
    return rotate(Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix());
}

TriangleMesh& TriangleMesh::rotate(const Eigen::Matrix3d& rotation) {
    Eigen::Affine3d t = Eigen::Affine3d::Identity();
    t.linear() = rotation;
    return transform(t);
}

TriangleMesh& TriangleMesh::append(const TriangleMesh& other) {
    const int base = static_cast<int>(vertices.size());
    const bool keepNormals = (!normals.empty() || vertices.empty()) && !other.normals.empty();
    for (auto it = attributes.begin(); it != attributes.end();) {
        auto found = other.attributes.find(it->first);
        if (found == other.attributes.end()) {
            it = attributes.erase(it);
        } else {
            it->second.insert(it->second.end(), found->second.begin(), found->second.end());
            ++it;
        }
    }
    if (vertices.empty()) {
        attributes = other.attributes;
    }
    vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
    if (keepNormals) {
        normals.insert(normals.end(), other.normals.begin(), other.normals.end());
    } else {
        normals.clear();
    }
    for (const auto& t : other.triangles) {
        triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    }
    return *this;
}

TriangleMesh& TriangleMesh::flip() {
    for (auto& t : triangles) {
        std::swap(t[1], t[2]);
    }
    for (auto& n : normals) {
        n = -n;
    }
    return *this;
}

BoundingBox TriangleMesh::boundingBox() const {
    BoundingBox b;
    for (const auto& v : vertices) {
        b.extend(v.cast<double>());
    }
    return b;
}

double TriangleMesh::area() const {
    double a = 0;
    for (const auto& t : triangles) {
        const Vec3d p0 = vertices[t[0]].cast<double>();
        a += 0.5 *
             (vertices[t[1]].cast<double>() - p0).cross(vertices[t[2]].cast<double>() - p0).norm();
    }
    return a;
}

double TriangleMesh::volume() const {
    // Sum of signed tetrahedra (origin, triangle): exact for a closed surface. Centring on the
    // box avoids the cancellation a far-away origin would cause in float-sized coordinates.
    const Vec3d c = boundingBox().center();
    double v = 0;
    for (const auto& t : triangles) {
        const Vec3d a = vertices[t[0]].cast<double>() - c;
        const Vec3d b = vertices[t[1]].cast<double>() - c;
        const Vec3d d = vertices[t[2]].cast<double>() - c;
        v += a.dot(b.cross(d));
    }
    return v / 6.0;
}

Vec3d TriangleMesh::faceNormal(std::size_t t) const {
    const auto& tri = triangles[t];
    const Vec3d p0 = vertices[tri[0]].cast<double>();
    const Vec3d n =
        (vertices[tri[1]].cast<double>() - p0).cross(vertices[tri[2]].cast<double>() - p0);
    const double len = n.norm();
    return len > 0 ? Vec3d(n / len) : Vec3d::Zero();
}

void TriangleMesh::computeVertexNormals() {
    std::vector<Vec3d> acc(vertices.size(), Vec3d::Zero());
    for (const auto& t : triangles) {
        const Vec3d p0 = vertices[t[0]].cast<double>();
        // The unnormalised cross product weights each face by twice its area.
        const Vec3d n =
            (vertices[t[1]].cast<double>() - p0).cross(vertices[t[2]].cast<double>() - p0);
        for (int k : t) {
            acc[k] += n;
        }
    }
    normals.resize(vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i) {
        const double len = acc[i].norm();
        normals[i] = len > 0 ? Vec3f((acc[i] / len).cast<float>()) : Vec3f::Zero();
    }
}

bool TriangleMesh::isClosedManifold() const {
    // Each directed edge must appear exactly once and its reverse exactly once.
    std::unordered_map<std::uint64_t, int> directed;
    directed.reserve(triangles.size() * 3);
    auto key = [](int a, int b) {
        return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
               static_cast<std::uint32_t>(b);
    };
    for (const auto& t : triangles) {
        for (int k = 0; k < 3; ++k) {
            if (++directed[key(t[k], t[(k + 1) % 3])] > 1) {
                return false;
            }
        }
    }
    for (const auto& [edge, count] : directed) {
        const int a = static_cast<int>(edge >> 32);
        const int b = static_cast<int>(edge & 0xffffffffu);
        if (directed.find(key(b, a)) == directed.end()) {
            return false;
        }
    }
    return !triangles.empty();
}

}  // namespace spindrift::geometry
