// The fuzzers' corpora, replayed with the normal build: the seeds of tests/data/{ply,mesh,
// vdb}/valid read, and every input of the hostile corpora (what fuzz_ply, fuzz_mesh and
// fuzz_vdb found, and the cases found beside them; issue 16) is a spindrift::Error naming the
// file, never a crash, a hang or gigabytes allocated.
#include "common/TestDir.h"
#include "core/Error.h"
#include "geometry/OpenVdb.h"
#include "geometry/PlyReader.h"
#include "geometry/TriangleMesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using spindrift::Error;
using spindrift::geometry::PlyReader;
using spindrift::geometry::TriangleMesh;

fs::path data(const std::string& kind) {
    return fs::path(SPINDRIFT_TEST_DATA) / kind;
}

std::vector<fs::path> files(const fs::path& dir) {
    std::vector<fs::path> list;
    for (const auto& e : fs::directory_iterator(dir)) {
        if (e.is_regular_file()) {
            list.push_back(e.path());
        }
    }
    std::sort(list.begin(), list.end());
    return list;
}

/// A test name from a corpus file's name: "indexBeyondInt.ply" gives "indexBeyondInt" (the
/// default names print the parameters' pointers, which change from build to build).
std::string stem(const char* file) {
    return fs::path(file).stem().string();
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST(ReaderCorpus, ValidMeshSeedsReadAsTheTetrahedron) {
    // Every seed but the quad is the unit corner tetrahedron, outward wound: volume 1/6.
    int seeds = 0;
    for (const char* kind : {"ply", "mesh"}) {
        for (const fs::path& f : files(data(kind) / "valid")) {
            const TriangleMesh m = TriangleMesh::load(f);
            if (f.stem() == "quadAttributesAscii") {
                EXPECT_EQ(m.triangleCount(), 3u);  // a quad fanned into two, and a triangle
                EXPECT_EQ(m.attributes.count("T"), 1u);
            } else {
                EXPECT_EQ(m.triangleCount(), 4u) << f;
                EXPECT_EQ(m.vertexCount(), 4u) << f;
                EXPECT_NEAR(m.volume(), 1.0 / 6.0, 1e-6) << f;
            }
            ++seeds;
        }
    }
    EXPECT_GE(seeds, 8);
}

TEST(ReaderCorpus, ValidVdbSeedsRead) {
    int seeds = 0;
    // Written by tests/fuzz/makeVdbSeeds.cpp.
    for (const fs::path& f : files(data("vdb") / "valid")) {
        EXPECT_GT(spindrift::vdb::readFloatGrid(f, "surface", "")->activeVoxelCount(), 0u) << f;
        ++seeds;
    }
    EXPECT_EQ(seeds, 3);
    EXPECT_EQ(spindrift::vdb::readFloatGrid(data("vdb") / "valid" / "twoGrids.vdb", "density", "")
                  ->activeVoxelCount(),
              1u);
}

TEST(ReaderCorpus, EveryHostileFileIsAnErrorNamingIt) {
    int inputs = 0;
    for (const char* kind : {"ply", "mesh"}) {
        for (const fs::path& f : files(data(kind) / "hostile")) {
            const std::string e = errorOf([&] { TriangleMesh::load(f); });
            // "file: ..." or "file:line: ...".
            EXPECT_EQ(e.rfind(f.string() + ":", 0), 0u) << e;
            if (f.extension() == ".ply") {
                EXPECT_EQ(errorOf([&] { PlyReader::read(f); }).rfind(f.string() + ": ", 0), 0u);
            }
            ++inputs;
        }
    }
    for (const fs::path& f : files(data("vdb") / "hostile")) {
        const std::string e = errorOf([&] { spindrift::vdb::readFloatGrid(f, "surface", ""); });
        EXPECT_EQ(e.rfind(f.string() + ": cannot read OpenVDB file: ", 0), 0u) << e;
        ++inputs;
    }
    EXPECT_GE(inputs, 15);
}

struct Hostile {
    const char* file;  ///< under tests/data/ply/hostile
    bool direct;       ///< PlyReader::read, else readAny
    const char* message;
};

class PlyCorpus : public testing::TestWithParam<Hostile> {};

TEST_P(PlyCorpus, GivesItsMessage) {
    const fs::path f = data("ply") / "hostile" / GetParam().file;
    const std::string e = errorOf([&] {
        if (GetParam().direct) {
            PlyReader::read(f);
        } else {
            PlyReader::readAny(f);
        }
    });
    EXPECT_EQ(e, f.string() + ": cannot read PLY: " + GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    Messages,
    PlyCorpus,
    testing::Values(
        // fuzz_ply's finding: a uint index past int was cast to int (undefined behaviour).
        Hostile{"indexBeyondInt.ply", false,
                "vertex index 4.02653e+09 is not an integer of at most 32 bits"},
        // Counts sized allocations and loops before any data was read.
        Hostile{"vertexCountHuge.ply", false,
                "truncated data: element 'vertex' has 1000000000000000000 items of at least 3 "
                "bytes, but only 26 bytes are left"},
        Hostile{"vertexCountNegative.ply", false, "element 'vertex': expected a count, found '-1'"},
        Hostile{"listLengthNegative.ply", false,
                "list length -3 is not a count the rest of the file can hold"},
        Hostile{"unknownType.ply", false, "property 'z': unknown type 'floot'"},
        // count * size wrapped around past the direct reader's truncation checks.
        Hostile{"directVertexCountWraps.ply", true,
                "truncated data: expected 4611686018427387905 vertices of 3 floats"},
        Hostile{"directFaceCountWraps.ply", true,
                "truncated data: expected 1418980313362273202 faces"}),
    [](const testing::TestParamInfo<Hostile>& param) { return stem(param.param.file); });

TEST(ReaderCorpus, AnElementWithoutPropertiesIsNotLoopedOver) {
    // 10^18 faces of nothing used to be 10^18 turns of an empty loop.
    const fs::path f = data("ply") / "hostile" / "emptyElementHuge.ply";
    EXPECT_EQ(PlyReader::readAny(f).triangleCount(), 0u);
    EXPECT_EQ(errorOf([&] { TriangleMesh::load(f); }),
              f.string() + ": cannot read surface: no triangles in the file");
}

TEST(ReaderCorpus, AssimpNeverSeesAnOff) {
    // fuzz_mesh's findings: assimp's OFF importer took "3 dae 1" (and a coordinate of NUL
    // bytes) for data, and a failed ai_assert in its post-processing aborted the process.
    const fs::path hostile = data("mesh") / "hostile";
    EXPECT_EQ(errorOf([&] { TriangleMesh::load(hostile / "offIndexNotANumberShort.off"); }),
              (hostile / "offIndexNotANumberShort.off").string() +
                  ":7: cannot read OFF: a face of 3 corners lists 2 numbers");
    EXPECT_EQ(errorOf([&] { TriangleMesh::load(hostile / "offIndexNotANumber.off"); })
                  .rfind((hostile / "offIndexNotANumber.off").string() +
                             ":5: cannot read OFF: expected a coordinate, found '",
                         0),
              0u);
}

TEST(ReaderCorpus, AssimpNeverSeesAPly) {
    // fuzz_mesh's finding: assimp's PLY importer let a file with an unknown property type
    // through to TriangulateProcess, whose failed ai_assert aborted the process.
    const fs::path f = data("mesh") / "hostile" / "assimpAbortUnknownType.ply";
    EXPECT_EQ(errorOf([&] { TriangleMesh::load(f); }),
              f.string() + ": cannot read PLY: property 'y': unknown type 'doubAle'");
}

class VdbCorpus : public testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(VdbCorpus, GivesItsMessage) {
    const fs::path f = data("vdb") / "hostile" / GetParam().first;
    EXPECT_EQ(errorOf([&] { spindrift::vdb::readFloatGrid(f, "surface", ""); }),
              f.string() + ": cannot read OpenVDB file: " + GetParam().second);
}

// Each is valid/oneVoxel.vdb with one number changed; OpenVDB 10 itself (vdb_print) takes
// 3 to 4.5 GB or runs past 10 s on each.
INSTANTIATE_TEST_SUITE_P(
    Messages,
    VdbCorpus,
    testing::Values(
        // fuzz_vdb's finding: GridDescriptor::read allocated the 1.4 GB name it was told of.
        std::pair{"gridNameTooLong.vdb",
                  "a grid name: a string of 1399681647 bytes, but only 9876 are left in the "
                  "file"},
        std::pair{"metadataStringHuge.vdb",
                  "the metadata of grid 'surface': 'name' has 4294967040 bytes, but only 9525 "
                  "are left in the file"},
        std::pair{"delayedLoadCountHuge.vdb",
                  "the metadata of grid 'surface': file_delayed_load: 4294967280 leaf nodes, "
                  "more than the file holds"},
        std::pair{"descriptorLoops.vdb",
                  "grid 'surface': offsets 124, 9876, 65 do not lie in order within the file's "
                  "9945 bytes"},
        std::pair{"rootTilesHuge.vdb",
                  "grid 'surface': a root node of 4294967295 tiles and 1 children needs at least "
                  "73014452219 bytes, more than the grid's"},
        // fuzz_vdb's findings, refused by the walk of the nodes before OpenVDB reads them: a
        // raw block longer than its node's values (OpenVDB 10 read it into the node's buffer
        // and compared the sizes afterwards: a heap overflow), and block sizes OpenVDB
        // allocated as given (5.6e18 bytes, 1 TB).
        std::pair{"rawBlockLongerThanItsNode.vdb",
                  "grid 'surface': a node's raw block of 72340172838141952 bytes, where its 0 "
                  "values take 0"},
        std::pair{"bloscSizeHuge.vdb",
                  "grid 'surface': its topology runs past the start of its buffers"},
        std::pair{"zipSize1TB.vdb",
                  "grid 'surface': a node's block of 1099511627776 bytes at byte 18788 runs past "
                  "byte 19869, the end of its part of the file"},
        std::pair{"rootChildrenHuge.vdb",
                  "grid 'surface': a root node of 0 tiles and 4294967295 children needs at "
                  "least 35235911688180 bytes, more than the grid's"}),
    [](const testing::TestParamInfo<std::pair<const char*, const char*>>& param) {
        return stem(param.param.first);
    });

TEST(ReaderCorpus, FindGridFileSkipsAHostileVdb) {
    spindrift::test::TestDir dir;
    // Sorted first, the hostile file is tried first and must be passed over, not read.
    fs::copy_file(data("vdb") / "hostile" / "gridNameTooLong.vdb", dir / "a.vdb");
    fs::copy_file(data("vdb") / "valid" / "oneVoxel.vdb", dir / "b.vdb");
    EXPECT_EQ(spindrift::vdb::findGridFile(dir.path(), "surface", ""), dir / "b.vdb");
}
