#include "geometry/TriangleMesh.h"

#include "core/AtomicFile.h"
#include "core/Error.h"
#include "geometry/PlyReader.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <unordered_map>

namespace spindrift::geometry {

namespace {

std::string lowerExtension(const std::filesystem::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

void collectNode(const aiScene* scene,
                 const aiNode* node,
                 const aiMatrix4x4& parent,
                 TriangleMesh& out) {
    const aiMatrix4x4 m = parent * node->mTransformation;
    aiMatrix3x3 nm(m);
    nm.Inverse().Transpose();
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
        const aiMesh* mesh = scene->mMeshes[node->mMeshes[k]];
        if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) {
            continue;
        }
        const int base = static_cast<int>(out.vertices.size());
        const bool keepNormals = mesh->HasNormals() && (base == 0 || !out.normals.empty());
        if (!keepNormals) {
            out.normals.clear();
        }
        for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
            const aiVector3D p = m * mesh->mVertices[v];
            out.vertices.emplace_back(p.x, p.y, p.z);
            if (keepNormals) {
                aiVector3D n = nm * mesh->mNormals[v];
                n.Normalize();
                out.normals.emplace_back(n.x, n.y, n.z);
            }
        }
        for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
            const aiFace& face = mesh->mFaces[f];
            // Points and lines survive triangulation as 1- and 2-index faces; they bound nothing.
            if (face.mNumIndices != 3) {
                continue;
            }
            out.triangles.push_back({base + static_cast<int>(face.mIndices[0]),
                                     base + static_cast<int>(face.mIndices[1]),
                                     base + static_cast<int>(face.mIndices[2])});
        }
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) {
        collectNode(scene, node->mChildren[c], m, out);
    }
}

TriangleMesh loadWithAssimp(const std::filesystem::path& file) {
    Assimp::Importer importer;
    // Points and lines are dropped by the importer instead of reaching us as degenerate faces.
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                                aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    const aiScene* scene =
        importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                             aiProcess_SortByPType);
    if (scene == nullptr || scene->mRootNode == nullptr) {
        throw Error::at({file.string(), 0}, "",
                        std::string("cannot read surface: ") + importer.GetErrorString());
    }
    TriangleMesh mesh;
    collectNode(scene, scene->mRootNode, aiMatrix4x4(), mesh);
    return mesh;
}

/// STL stores each triangle's corners apart, with face normals that keep assimp from
/// joining them: merge corners at the same position so the surface is connected again.
void weldByPosition(TriangleMesh& mesh) {
    struct Hash {
        std::size_t operator()(const Vec3f& v) const {
            std::uint32_t b[3];
            std::memcpy(b, v.data(), sizeof b);
            return (std::size_t(b[0]) * 73856093u) ^ (std::size_t(b[1]) * 19349663u) ^
                   (std::size_t(b[2]) * 83492791u);
        }
    };
    std::unordered_map<Vec3f, int, Hash> index;
    std::vector<int> remap(mesh.vertices.size());
    std::vector<Vec3f> welded;
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        const auto [it, added] = index.emplace(mesh.vertices[i], static_cast<int>(welded.size()));
        if (added) {
            welded.push_back(mesh.vertices[i]);
        }
        remap[i] = it->second;
    }
    for (auto& t : mesh.triangles) {
        for (int& k : t) {
            k = remap[k];
        }
    }
    mesh.vertices = std::move(welded);
    mesh.normals.clear();  // face normals: not per vertex
    mesh.attributes.clear();
}

/// Writes through `write(stream)` into a temporary sibling and renames it over `file`.
void atomicWrite(const std::filesystem::path& file,
                 const std::function<void(std::ofstream&)>& write) {
    AtomicFile atomic(file);
    {
        std::ofstream out(atomic.path(), std::ios::binary | std::ios::trunc);
        if (!out) {
            throw Error::at({file.string(), 0}, "", "cannot open for writing");
        }
        write(out);
        out.flush();
        if (!out) {
            throw Error::at({file.string(), 0}, "", "write failed (disk full?)");
        }
    }
    atomic.commit();
}

template <class T>
void putLittle(std::ofstream& out, T v) {
    static_assert(std::endian::native == std::endian::little,
                  "big-endian hosts need a byte swap here");
    out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}

void writePly(const TriangleMesh& m, std::ofstream& out) {
    const bool withNormals = !m.normals.empty();
    out << "ply\nformat binary_little_endian 1.0\ncomment written by Spindrift\n";
    out << "element vertex " << m.vertices.size() << "\n";
    out << "property float x\nproperty float y\nproperty float z\n";
    if (withNormals) {
        out << "property float nx\nproperty float ny\nproperty float nz\n";
    }
    for (const auto& [name, values] : m.attributes) {
        out << "property float " << name << "\n";
    }
    out << "element face " << m.triangles.size() << "\n";
    out << "property list uchar int vertex_indices\nend_header\n";
    std::vector<const std::vector<float>*> attrs;
    for (const auto& [name, values] : m.attributes) {
        attrs.push_back(&values);
    }
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
        for (int c = 0; c < 3; ++c)
            putLittle(out, m.vertices[i][c]);
        if (withNormals) {
            for (int c = 0; c < 3; ++c)
                putLittle(out, m.normals[i][c]);
        }
        for (const auto* a : attrs)
            putLittle(out, (*a)[i]);
    }
    for (const auto& t : m.triangles) {
        putLittle(out, std::uint8_t{3});
        for (int c = 0; c < 3; ++c)
            putLittle(out, static_cast<std::int32_t>(t[c]));
    }
}

void writeObj(const TriangleMesh& m, std::ofstream& out) {
    const bool withNormals = !m.normals.empty();
    out << "# written by Spindrift\n";
    char buf[128];
    for (const auto& v : m.vertices) {
        std::snprintf(buf, sizeof buf, "v %.9g %.9g %.9g\n", v.x(), v.y(), v.z());
        out << buf;
    }
    if (withNormals) {
        for (const auto& n : m.normals) {
            std::snprintf(buf, sizeof buf, "vn %.7g %.7g %.7g\n", n.x(), n.y(), n.z());
            out << buf;
        }
    }
    for (const auto& t : m.triangles) {
        if (withNormals) {
            out << "f " << t[0] + 1 << "//" << t[0] + 1 << ' ' << t[1] + 1 << "//" << t[1] + 1
                << ' ' << t[2] + 1 << "//" << t[2] + 1 << '\n';
        } else {
            out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
        }
    }
}

void writeStl(const TriangleMesh& m, std::ofstream& out) {
    char header[80] = {};
    std::snprintf(header, sizeof header, "binary STL written by Spindrift");
    out.write(header, sizeof header);
    putLittle(out, static_cast<std::uint32_t>(m.triangles.size()));
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
        const Vec3f n = m.faceNormal(t).cast<float>();
        for (int c = 0; c < 3; ++c)
            putLittle(out, n[c]);
        for (int k = 0; k < 3; ++k) {
            for (int c = 0; c < 3; ++c)
                putLittle(out, m.vertices[m.triangles[t][k]][c]);
        }
        putLittle(out, std::uint16_t{0});
    }
}

}  // namespace

TriangleMesh TriangleMesh::load(const std::filesystem::path& file) {
    if (!std::filesystem::is_regular_file(file)) {
        throw Error::at({file.string(), 0}, "", "cannot read surface: no such file");
    }
    // assimp drops a PLY's per-vertex attributes (U.x, ...): such files go to PlyReader.
    TriangleMesh mesh = lowerExtension(file) == ".ply" && PlyReader::hasVertexAttributes(file)
                            ? PlyReader::readAny(file)
                            : loadWithAssimp(file);
    if (lowerExtension(file) == ".stl") {
        weldByPosition(mesh);
    }
    if (mesh.triangles.empty()) {
        throw Error::at({file.string(), 0}, "", "cannot read surface: no triangles in the file");
    }
    mesh.checkConsistent(file.string());
    return mesh;
}

void TriangleMesh::save(const std::filesystem::path& file) const {
    checkConsistent(file.string());
    const std::string ext = lowerExtension(file);
    if (ext == ".ply") {
        atomicWrite(file, [this](std::ofstream& out) { writePly(*this, out); });
    } else if (ext == ".obj") {
        atomicWrite(file, [this](std::ofstream& out) { writeObj(*this, out); });
    } else if (ext == ".stl") {
        atomicWrite(file, [this](std::ofstream& out) { writeStl(*this, out); });
    } else {
        throw Error::at(
            {file.string(), 0}, "",
            "cannot write surface: unknown extension '" + ext + "'; valid: .obj, .ply, .stl");
    }
}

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
