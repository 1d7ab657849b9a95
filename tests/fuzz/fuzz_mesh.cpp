// libFuzzer target for TriangleMesh::load, the mesh import through assimp (with its STL
// weld) and PlyReader: the first input byte picks the format, the rest is written to a
// temporary file with that extension, since assimp picks its importer by extension. Any
// input must give a consistent mesh or a spindrift::Error, never a crash, a sanitizer report,
// a hang or a memory blow-up.
#include "core/Error.h"
#include "fuzz/FuzzFile.h"
#include "geometry/TriangleMesh.h"

#include <array>
#include <cstddef>
#include <cstdint>

using spindrift::geometry::TriangleMesh;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // The formats a scene's `file` names in practice; the seeds start with their byte.
    static constexpr std::array<const char*, 4> extensions = {".obj", ".stl", ".off", ".ply"};
    if (size == 0) {
        return 0;
    }
    const char* extension = extensions[data[0] % extensions.size()];
    const spindrift::fuzz::FuzzFile file("fuzz_mesh", extension, data + 1, size - 1);
    try {
        const TriangleMesh mesh = TriangleMesh::load(file.path());
        // load() promises a checked mesh: measuring it must be safe.
        (void)mesh.area();
        (void)mesh.volume();
        (void)mesh.isClosedManifold();
    } catch (const spindrift::Error& e) {
        spindrift::fuzz::rejected(e);
    }
    return 0;
}
