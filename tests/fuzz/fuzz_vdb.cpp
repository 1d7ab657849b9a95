// libFuzzer target for readFloatGrid, how sphRender and the tools read .vdb files: any
// input must give a checked float grid or a spindrift::Error, never a crash, a sanitizer
// report, a hang or a memory blow-up. OpenVDB itself is not instrumented: the fuzzer steers
// by our code's coverage and sees OpenVDB's failures as crashes.
#include "core/Error.h"
#include "fuzz/FuzzFile.h"
#include "geometry/OpenVdb.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const spindrift::fuzz::FuzzFile file("fuzz_vdb", ".vdb", data, size);
    try {
        const openvdb::FloatGrid::Ptr grid =
            spindrift::vdb::readFloatGrid(file.path(), "surface", "run sphSurface");
        // What the renderer does first with the grid it was given.
        (void)spindrift::vdb::activeWorldBounds(*grid);
    } catch (const spindrift::Error& e) {
        spindrift::fuzz::rejected(e);
    }
    return 0;
}
