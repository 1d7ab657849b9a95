#include "core/Error.h"
#include "geometry/FileExtension.h"
#include "geometry/OffReader.h"
#include "geometry/PlyReader.h"
#include "geometry/TriangleMesh.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <unordered_map>

// TriangleMesh::load: the mesh file formats in, through assimp (and PlyReader for PLY
// files, whose vertex attributes assimp drops).

namespace spindrift::geometry {

namespace {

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

}  // namespace

TriangleMesh TriangleMesh::load(const std::filesystem::path& file) {
    if (!std::filesystem::is_regular_file(file)) {
        throw Error::at({file.string(), 0}, "", "cannot read surface: no such file");
    }
    // Every PLY goes to PlyReader: assimp drops per-vertex attributes (U.x, ...), and its
    // PLY importer aborts the process (a failed ai_assert) on some malformed files.
    // OFF goes to readOff: assimp's OFF importer aborts on a face index that is no number.
    TriangleMesh mesh;
    if (lowerExtension(file) == ".ply") {
        mesh = PlyReader::canRead(file) ? PlyReader::read(file) : PlyReader::readAny(file);
    } else if (lowerExtension(file) == ".off") {
        mesh = readOff(file);
    } else {
        mesh = loadWithAssimp(file);
    }
    if (lowerExtension(file) == ".stl") {
        weldByPosition(mesh);
    }
    if (mesh.triangles.empty()) {
        throw Error::at({file.string(), 0}, "", "cannot read surface: no triangles in the file");
    }
    mesh.checkConsistent(file.string());
    return mesh;
}

}  // namespace spindrift::geometry
