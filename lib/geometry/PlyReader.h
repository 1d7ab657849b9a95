#pragma once

#include "geometry/TriangleMesh.h"

#include <filesystem>

namespace spindrift::geometry {

/// The one PLY reader of the suite, with one header parser and two ways through the data.
///
/// The direct way, for the binary PLY meshes Spindrift writes (TriangleMesh::save, hence
/// sphSurface's `<t>/surface/*.ply`): `format binary_little_endian`, a `vertex` element of
/// `float` scalars only (x, y, z, optionally nx, ny, nz, then any named attributes such as
/// `U.x`), and a `face` element whose only property is `list uchar int vertex_indices` (or
/// `uint`/`vertex_index`). Such a file is read in one block and unpacked in parallel, which
/// for a 2M-triangle surface takes a small fraction of the time assimp needs (the render
/// loads one per frame). Polygons with more than three corners are fan triangulated.
///
/// The general way, readAny(), reads any PLY (ascii or binary of either byte order, any
/// scalar types) one value at a time, keeping named vertex attributes, which assimp drops:
/// TriangleMesh::load uses it for every PLY the direct reader does not take. load() takes the direct way when it can and
/// TriangleMesh::load (assimp for other formats) otherwise, so it reads every file
/// TriangleMesh does.
///
/// ```cpp
/// TriangleMesh m = PlyReader::load(run.setPath(t, "surface") / "surface.ply");
/// ```
class PlyReader {
public:
    /// True when `file` is a PLY whose header the direct reader handles (reads the header only).
    static bool canRead(const std::filesystem::path& file);

    /// Reads `file` with the direct reader. Throws spindrift::Error naming the file when it is
    /// missing, its header is not of the form above, the data is truncated, an index is out of
    /// range, or it holds no triangles.
    static TriangleMesh read(const std::filesystem::path& file);

    /// `read` when canRead(file), else TriangleMesh::load(file).
    static TriangleMesh load(const std::filesystem::path& file);

    /// Whether the PLY `file`'s vertices carry scalar properties beyond x, y, z and nx, ny,
    /// nz (reads the header only). Throws spindrift::Error when it is not a PLY header.
    static bool hasVertexAttributes(const std::filesystem::path& file);

    /// Reads any PLY `file` the general way (no checks beyond the format's own: the caller
    /// checks the mesh). Throws spindrift::Error naming the file on a malformed one.
    static TriangleMesh readAny(const std::filesystem::path& file);
};

}  // namespace spindrift::geometry
