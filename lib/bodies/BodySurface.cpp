#include "bodies/BodySurface.h"

#include "geometry/PlyReader.h"
#include "geometry/SignedDistanceGrid.h"

namespace spindrift::bodies {

BodySurface BodySurface::read(const std::filesystem::path& file) {
    geometry::TriangleMesh mesh = geometry::PlyReader::load(file);
    BodySurface s;
    s.vertices = std::move(mesh.vertices);
    s.triangles = std::move(mesh.triangles);
    return s;
}

BodySurface BodySurface::forContact(const std::filesystem::path& vdb,
                                    const std::filesystem::path& ply) {
    if (!std::filesystem::is_regular_file(vdb)) {
        return read(ply);
    }
    geometry::TriangleMesh mesh = geometry::SignedDistanceGrid::read(vdb).isoSurface(0.0, 1.0);
    if (mesh.triangles.empty()) {
        return read(ply);
    }
    BodySurface s;
    s.vertices = std::move(mesh.vertices);
    s.triangles = std::move(mesh.triangles);
    return s;
}

}  // namespace spindrift::bodies
