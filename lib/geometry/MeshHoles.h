#pragma once

#include "core/Types.h"
#include "geometry/TriangleMesh.h"

#include <cstddef>
#include <string>
#include <vector>

namespace spindrift::geometry {

/// Where a triangle mesh is not closed: its boundary edges (used by one triangle), grouped
/// into holes (chains of boundary edges that share vertices), and its non-manifold edges
/// (used by three triangles or more). A closed surface has neither. Used to refuse an open
/// mesh as a fluid region and to warn of one used as a wall, naming where the holes are.
struct MeshHoles {
    struct Hole {
        std::size_t edges = 0;         ///< boundary edges around it
        Vec3d centre = Vec3d::Zero();  ///< mean of its vertices (m)
        double span = 0;               ///< largest extent of its vertices' bounding box (m)
    };
    std::vector<Hole> holes;  ///< largest first
    std::size_t boundaryEdges = 0;
    std::size_t nonManifoldEdges = 0;

    bool closed() const { return boundaryEdges == 0 && nonManifoldEdges == 0; }
    /// "3 holes (48 boundary edges), the largest 0.2 m across around (1 0.5 0)"; with the
    /// non-manifold edges when there are any.
    std::string describe() const;
};

MeshHoles findHoles(const TriangleMesh& mesh);

}  // namespace spindrift::geometry
