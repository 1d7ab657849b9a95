// libFuzzer target for the PLY reader: the header parser (canRead, hasVertexAttributes),
// the direct binary reader (read) and the general reader (readAny). Any input must give a
// mesh or a spindrift::Error, never a crash, a sanitizer report, a hang or an allocation the
// file's size does not justify. A mesh that passes checkConsistent must be safe to measure.
#include "core/Error.h"
#include "fuzz/FuzzFile.h"
#include "geometry/PlyReader.h"

#include <cstddef>
#include <cstdint>

using spindrift::geometry::PlyReader;
using spindrift::geometry::TriangleMesh;

namespace {

// What every consumer does next with a mesh it has checked: these index the vertices.
void measure(const TriangleMesh& mesh) {
    (void)mesh.area();
    (void)mesh.volume();
    (void)mesh.boundingBox();
    (void)mesh.isClosedManifold();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const spindrift::fuzz::FuzzFile file("fuzz_ply", ".ply", data, size);
    (void)PlyReader::canRead(file.path());
    try {
        (void)PlyReader::hasVertexAttributes(file.path());
    } catch (const spindrift::Error& e) {
        spindrift::fuzz::rejected(e);
    }
    try {
        // read() checks the mesh itself.
        measure(PlyReader::read(file.path()));
    } catch (const spindrift::Error& e) {
        spindrift::fuzz::rejected(e);
    }
    try {
        const TriangleMesh mesh = PlyReader::readAny(file.path());
        mesh.checkConsistent(file.path().string());
        measure(mesh);
    } catch (const spindrift::Error& e) {
        spindrift::fuzz::rejected(e);
    }
    return 0;
}
