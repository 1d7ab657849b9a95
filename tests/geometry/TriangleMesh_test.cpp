#include "geometry/TriangleMesh.h"

#include "common/TestDir.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

using spindrift::Error;
using spindrift::Vec3d;
using spindrift::Vec3f;
using spindrift::geometry::TriangleMesh;
using spindrift::test::TestDir;

namespace {

/// The unit cube [0,1]^3, outward wound: 8 vertices, 12 triangles.
TriangleMesh unitCube() {
    TriangleMesh m;
    for (int i = 0; i < 8; ++i) {
        m.vertices.emplace_back(float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1));
    }
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
        m.triangles.push_back({q[0], q[1], q[2]});
        m.triangles.push_back({q[0], q[2], q[3]});
    }
    return m;
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(TriangleMesh, CubeMeasures) {
    const TriangleMesh cube = unitCube();
    // Sums of 12 exact float triangles: round-off only.
    EXPECT_NEAR(cube.volume(), 1.0, 1e-12);
    EXPECT_NEAR(cube.area(), 6.0, 1e-12);
    EXPECT_TRUE(cube.isClosedManifold());
    EXPECT_TRUE(cube.boundingBox().lo.isZero());
    EXPECT_TRUE(cube.boundingBox().hi.isOnes());
}

TEST(TriangleMesh, OpenOrInconsistentMeshIsNotClosed) {
    TriangleMesh open = unitCube();
    open.triangles.pop_back();
    EXPECT_FALSE(open.isClosedManifold());
    TriangleMesh flipped = unitCube();
    std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
    EXPECT_FALSE(flipped.isClosedManifold());
}

TEST(TriangleMesh, TransformsScaleVolumeAndKeepOrientation) {
    TriangleMesh m = unitCube();
    m.scale(Vec3d(2, 3, 4));
    EXPECT_NEAR(m.volume(), 24.0, 1e-9);  // det of the scale
    m.scale(Vec3d(-1, 1, 1));             // a mirror: winding must be swapped to stay outward
    EXPECT_NEAR(m.volume(), 24.0, 1e-9);
    EXPECT_TRUE(m.isClosedManifold());
    m.rotate(Vec3d(1, 1, 0), 0.7).translate(Vec3d(5, -2, 1));
    EXPECT_NEAR(m.volume(), 24.0, 1e-5);  // float vertices after a rotation: ~1e-7 relative
    EXPECT_NEAR(m.area(), 2 * (6 + 8 + 12), 1e-4);
}

TEST(TriangleMesh, NormalsFollowRotation) {
    TriangleMesh m = unitCube();
    m.computeVertexNormals();
    // Corner 7 (1,1,1): the area-weighted normal is the diagonal.
    EXPECT_NEAR((m.normals[7].cast<double>() - Vec3d::Ones().normalized()).norm(), 0, 1e-6);
    m.rotate(Vec3d::UnitZ(), std::numbers::pi / 2);
    EXPECT_NEAR((m.normals[7].cast<double>() - Vec3d(-1, 1, 1).normalized()).norm(), 0, 1e-6);
}

TEST(TriangleMesh, SaveLoadRoundTripsEveryFormat) {
    TestDir dir;
    TriangleMesh cube = unitCube();
    cube.translate(Vec3d(0.25, -0.5, 2));
    for (const char* name : {"cube.ply", "cube.obj", "cube.stl"}) {
        cube.save(dir / name);
        const TriangleMesh back = TriangleMesh::load(dir / name);
        EXPECT_EQ(back.triangleCount(), 12u) << name;
        EXPECT_EQ(back.vertexCount(), 8u)
            << name;  // STL shares corners after JoinIdenticalVertices
        EXPECT_NEAR(back.volume(), 1.0, 1e-6) << name;
        EXPECT_TRUE(back.isClosedManifold()) << name;
        EXPECT_NEAR((back.boundingBox().lo - Vec3d(0.25, -0.5, 2)).norm(), 0, 1e-6) << name;
    }
}

TEST(TriangleMesh, PlyKeepsNormalsAndAttributes) {
    TestDir dir;
    TriangleMesh m = unitCube();
    m.computeVertexNormals();
    std::vector<float> speed(8), ux(8);
    for (int i = 0; i < 8; ++i) {
        speed[i] = 0.5f * float(i);
        ux[i] = -float(i);
    }
    m.attributes["speed"] = speed;
    m.attributes["U.x"] = ux;
    m.save(dir / "a.ply");
    const TriangleMesh back = TriangleMesh::load(dir / "a.ply");
    ASSERT_EQ(back.vertexCount(), 8u);
    ASSERT_EQ(back.normals.size(), 8u);
    ASSERT_EQ(back.attributes.count("speed"), 1u);
    ASSERT_EQ(back.attributes.count("U.x"), 1u);
    for (int i = 0; i < 8; ++i) {
        EXPECT_EQ(back.attributes.at("speed")[i], speed[i]);
        EXPECT_EQ(back.attributes.at("U.x")[i], ux[i]);
        EXPECT_EQ(back.vertices[i], m.vertices[i]);
        EXPECT_EQ(back.normals[i], m.normals[i]);
    }
}

TEST(TriangleMesh, ReadsGltfAndFbx) {
    // Files made once from the unit cube with assimp's glTF 2 and FBX exporters.
    for (const char* name : {"cube.gltf", "cube.fbx"}) {
        const TriangleMesh m =
            TriangleMesh::load(std::filesystem::path(SPINDRIFT_TEST_DATA) / "geometry" / name);
        EXPECT_EQ(m.triangleCount(), 12u) << name;
        EXPECT_NEAR(std::abs(m.volume()), 1.0, 1e-5) << name;
    }
}

TEST(TriangleMesh, LoadErrorsNameTheFile) {
    TestDir dir;
    const auto missing = dir / "nothere.obj";
    EXPECT_EQ(errorOf([&] { TriangleMesh::load(missing); }),
              missing.string() + ": cannot read surface: no such file");
    const auto garbage = dir / "garbage.stl";
    std::ofstream(garbage) << "this is not a mesh\n";
    const std::string e = errorOf([&] { TriangleMesh::load(garbage); });
    EXPECT_EQ(e.rfind(garbage.string() + ": cannot read surface", 0), 0u) << e;
    EXPECT_EQ(errorOf([&] { unitCube().save(dir / "x.abc"); }),
              (dir / "x.abc").string() +
                  ": cannot write surface: unknown extension '.abc'; valid: .obj, .ply, .stl");
}

TEST(TriangleMesh, ChecksIndices) {
    TriangleMesh m = unitCube();
    m.triangles[3][1] = 8;
    EXPECT_EQ(errorOf([&] { m.checkConsistent("mesh"); }),
              "mesh: triangle 3 has vertex index 8, expected 0..7");
}

// A vertex at inf, nan or 1e30 in an imported mesh is refused with the file, before OpenVDB
// or Embree see it (issue 16: a mesh vertex at 1e30 made sphSample allocate until killed).
TEST(TriangleMesh, NonFiniteOrAbsurdVerticesAreRefused) {
    TestDir dir;
    for (const char* bad : {"inf", "nan", "1e30"}) {
        const auto file = dir / (std::string("bad_") + (bad[0] == '1' ? "huge" : bad) + ".obj");
        std::ofstream(file) << "v 0 0 0\nv 1 0 0\nv 0 " << bad << " 0\nv 0 0 1\n"
                            << "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
        const std::string e = errorOf([&] { TriangleMesh::load(file); });
        EXPECT_EQ(e.rfind(file.string() + ": vertex ", 0), 0u) << e;
        // (which vertex and component: assimp's import may reorder and spread a NaN)
        EXPECT_NE(e.find("expected a finite coordinate of at most 1e+09 m"), std::string::npos)
            << e;
    }
}

TEST(TriangleMesh, AppendKeepsSharedAttributes) {
    TriangleMesh a = unitCube();
    a.attributes["speed"] = std::vector<float>(8, 1.0f);
    a.attributes["only"] = std::vector<float>(8, 2.0f);
    TriangleMesh b = unitCube();
    b.translate(Vec3d(2, 0, 0));
    b.attributes["speed"] = std::vector<float>(8, 3.0f);
    a.append(b);
    EXPECT_EQ(a.vertexCount(), 16u);
    EXPECT_EQ(a.triangleCount(), 24u);
    EXPECT_NEAR(a.volume(), 2.0, 1e-9);
    EXPECT_TRUE(a.isClosedManifold());
    ASSERT_EQ(a.attributes.size(), 1u);  // "only" is not in both
    EXPECT_EQ(a.attributes.at("speed")[12], 3.0f);
    a.checkConsistent("appended");
}
