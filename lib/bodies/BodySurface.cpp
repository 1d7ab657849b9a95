#include "bodies/BodySurface.h"

#include "geometry/PlyReader.h"

namespace spindrift::bodies {

BodySurface BodySurface::read(const std::filesystem::path& file) {
    geometry::TriangleMesh mesh = geometry::PlyReader::load(file);
    BodySurface s;
    s.vertices = std::move(mesh.vertices);
    s.triangles = std::move(mesh.triangles);
    return s;
}

}  // namespace spindrift::bodies
