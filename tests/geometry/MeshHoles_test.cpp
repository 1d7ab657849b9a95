#include "geometry/MeshHoles.h"

#include <gtest/gtest.h>

using spindrift::geometry::findHoles;
using spindrift::geometry::MeshHoles;
using spindrift::geometry::TriangleMesh;

namespace {

/// The unit cube [0,1]^3, outward wound, without the faces whose index is in `missing`
/// (0: z = 0, 1: z = 1, 2: y = 0, 3: y = 1, 4: x = 0, 5: x = 1).
TriangleMesh cubeWithout(std::initializer_list<int> missing) {
    TriangleMesh m;
    for (int i = 0; i < 8; ++i) {
        m.vertices.emplace_back(float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1));
    }
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (int f = 0; f < 6; ++f) {
        if (std::find(missing.begin(), missing.end(), f) != missing.end()) {
            continue;
        }
        const auto& q = quads[f];
        m.triangles.push_back({q[0], q[1], q[2]});
        m.triangles.push_back({q[0], q[2], q[3]});
    }
    return m;
}

}  // namespace

TEST(MeshHoles, ClosedCubeHasNone) {
    const MeshHoles h = findHoles(cubeWithout({}));
    EXPECT_TRUE(h.closed());
    EXPECT_TRUE(h.holes.empty());
    EXPECT_EQ(h.describe(), "");
}

TEST(MeshHoles, AnOpenTopIsOneHoleOfFourEdgesAtItsCentre) {
    const MeshHoles h = findHoles(cubeWithout({1}));
    EXPECT_FALSE(h.closed());
    ASSERT_EQ(h.holes.size(), 1u);
    EXPECT_EQ(h.boundaryEdges, 4u);
    EXPECT_EQ(h.holes[0].edges, 4u);
    EXPECT_DOUBLE_EQ(h.holes[0].span, 1.0);
    EXPECT_TRUE(h.holes[0].centre.isApprox(spindrift::Vec3d(0.5, 0.5, 1.0)));
    EXPECT_EQ(h.describe(), "1 hole (4 boundary edges), the largest 1 m across around (0.5 0.5 1)");
}

TEST(MeshHoles, OppositeOpenFacesAreTwoHoles) {
    // A tube open at both ends: the two rims share no vertex.
    const MeshHoles h = findHoles(cubeWithout({0, 1}));
    EXPECT_EQ(h.holes.size(), 2u);
    EXPECT_EQ(h.boundaryEdges, 8u);
}

TEST(MeshHoles, AThirdTriangleOnAnEdgeIsNonManifold) {
    TriangleMesh m = cubeWithout({});
    m.vertices.emplace_back(0.5f, -1.0f, 0.5f);
    m.triangles.push_back({0, 1, static_cast<int>(m.vertices.size() - 1)});
    const MeshHoles h = findHoles(m);
    EXPECT_FALSE(h.closed());
    EXPECT_EQ(h.nonManifoldEdges, 1u);
}
