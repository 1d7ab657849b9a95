#include "core/AtomicFile.h"
#include "core/Error.h"
#include "geometry/FileExtension.h"
#include "geometry/TriangleMesh.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>

// TriangleMesh::save: the mesh file formats out, written by hand (binary PLY with the
// vertex attributes, OBJ, binary STL), each through an AtomicFile.

namespace spindrift::geometry {

namespace {

/// Writes through `write(stream)` into a temporary sibling and renames it over `file`.
void atomicWrite(const std::filesystem::path& file,
                 const std::function<void(std::ofstream&)>& write) {
    AtomicFile atomic(file);
    {
        std::ofstream out(atomic.path(), std::ios::binary | std::ios::trunc);
        if (!out) {
            throw Error::at({file.string(), 0}, "",
                            std::string("cannot open for writing: ") + std::strerror(errno));
        }
        write(out);
        out.flush();
        if (!out) {
            // errno is the failed write(2)'s: EFBIG, ENOSPC, EDQUOT, EIO.
            throw Error::at({file.string(), 0}, "",
                            std::string("write failed (disk full?): ") + std::strerror(errno));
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

}  // namespace spindrift::geometry
