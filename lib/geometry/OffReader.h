#pragma once

#include "geometry/TriangleMesh.h"

#include <filesystem>

namespace spindrift::geometry {

/// Reads an Object File Format mesh (`.off`, Princeton's and Geomview's): an optional
/// `OFF` header (`COFF`, `NOFF`, `CNOFF` too: the numbers after x y z on a vertex line
/// are ignored), the counts of vertices, faces and edges, the vertices, then each face as
/// its corner count and indices (and an optional colour); `#` starts a comment. Polygons
/// are fanned into triangles, points and edges dropped. Our own reader rather than
/// assimp's: assimp's OFF importer let a face index that is not a number through to a
/// post-processing step whose failed assertion aborted the process (found by fuzz_mesh).
/// Every count and index is checked against the file before it is used; a bad file is an
/// Error naming it and the line.
TriangleMesh readOff(const std::filesystem::path& file);

}  // namespace spindrift::geometry
