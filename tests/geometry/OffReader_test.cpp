// readOff (lib/geometry/OffReader): the OFF variants and comments meshes come with, and
// the errors of files that do not hold what their counts say.
#include "geometry/OffReader.h"

#include "common/TestDir.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace spindrift::geometry {
namespace {

std::filesystem::path write(const test::TestDir& dir, const std::string& text) {
    const auto file = dir / "mesh.off";
    std::ofstream(file) << text;
    return file;
}

std::string errorOf(const std::filesystem::path& file) {
    try {
        readOff(file);
    } catch (const Error& e) {
        return e.what();
    }
    return "no error";
}

TEST(OffReader, ReadsCommentsColoursAndPolygons) {
    test::TestDir dir;
    // A unit square as a quad (fanned into two triangles) with vertex colours (COFF), a
    // point and an edge (dropped), comments and blank lines.
    const auto file = write(dir,
                            "COFF # coloured\n\n4 3 0\n0 0 0 1 0 0 1\n1 0 0 1 0 0 1\n"
                            "1 1 0 1 0 0 1\n0 1 0 1 0 0 1\n4 0 1 2 3 255 0 0\n1 0\n2 0 1\n");
    const TriangleMesh m = readOff(file);
    ASSERT_EQ(m.vertexCount(), 4u);
    ASSERT_EQ(m.triangleCount(), 2u);
    EXPECT_EQ(m.triangles[0], (std::array<int, 3>{0, 1, 2}));
    EXPECT_EQ(m.triangles[1], (std::array<int, 3>{0, 2, 3}));
    EXPECT_NEAR(m.area(), 1.0, 1e-6);
}

TEST(OffReader, TheHeaderIsOptional) {
    test::TestDir dir;
    const TriangleMesh m = readOff(write(dir, "3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
    EXPECT_EQ(m.triangleCount(), 1u);
}

TEST(OffReader, CountsTheFileCannotHoldAreRefusedBeforeAnythingIsAllocated) {
    test::TestDir dir;
    const auto file = write(dir, "OFF\n1000000000000 1 0\n0 0 0\n");
    EXPECT_EQ(errorOf(file), file.string() +
                                 ":2: cannot read OFF: 1000000000000 vertices and 1 faces, but "
                                 "only 1 lines are left in the file");
}

TEST(OffReader, IndicesOutOfRangeAndWordsThatAreNoNumbersNameTheLine) {
    test::TestDir dir;
    auto file = write(dir, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
    EXPECT_EQ(errorOf(file), file.string() + ":6: cannot read OFF: vertex index 3 of 3 vertices");
    file = write(dir, "OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n");
    EXPECT_EQ(errorOf(file),
              file.string() + ":4: cannot read OFF: expected a coordinate, found 'x'");
    file = write(dir, "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    EXPECT_EQ(errorOf(file), file.string() +
                                 ":2: cannot read OFF: 3 vertices and 2 faces, but only 4 lines "
                                 "are left in the file");
}

}  // namespace
}  // namespace spindrift::geometry
