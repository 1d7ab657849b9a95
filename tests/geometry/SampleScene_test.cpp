#include "geometry/SampleScene.h"

#include "common/TestDir.h"
#include "core/Dictionary.h"
#include "core/Error.h"
#include "core/Log.h"
#include "geometry/PointGrid.h"
#include "geometry/TriangleMesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

using namespace spindrift::geometry;
using spindrift::Dictionary;
using spindrift::Error;
using spindrift::FluidProperties;
using spindrift::Log;
using spindrift::Vec3d;
using spindrift::test::TestDir;

namespace {

const char* phasesText = "phases (water oil); water { rho0 1000; } oil { rho0 800; }";

/// A tank of 1 x 1 x 1 m with a 0.4 m water cube in it, y up; `extra` is appended.
std::string tankCase(const std::string& extra = "", const std::string& fluid = "") {
    return "particleSpacing 0.05;\n"
           "domain { min (0 0 0); max (1 1 1); }\n"
           "boundaries { tank { type box; min (0 0 0); max (1 1 1); inverted true; } }\n"
           "fluid\n{\n" +
           (fluid.empty()
                ? std::string(
                      "    water { type box; min (0.1 0.1 0.1); max (0.5 0.5 0.5); U (1 0 0); }\n")
                : fluid) +
           "}\n" + extra;
}

SampleResult sample(const std::string& text, const std::filesystem::path& caseDir = ".") {
    const Dictionary d = Dictionary::parse(text, "sampleDict");
    const FluidProperties fp(Dictionary::parse(phasesText, "fluidProperties"));
    std::ostringstream out, err;
    Log log("sphSample", out, err);
    SampleScene scene(d, fp, Vec3d(0, -9.81, 0), caseDir);
    return scene.sample(log);
}

std::string errorOf(const std::string& text, const std::filesystem::path& caseDir = ".") {
    try {
        sample(text, caseDir);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(SampleScene, DamBreakInATank) {
    const SampleResult r = sample(tankCase());
    // Lattice origin at s/2: the cube [0.1, 0.5]^3 holds 8^3 points, none near the walls.
    EXPECT_EQ(r.fluid.size(), 512u);
    EXPECT_EQ(r.removedNearBoundaries, 0u);
    ASSERT_EQ(r.boundaries.size(), 1u);
    // Two layers by default (support 2s, gap s/2): the tank's surface grid and the box grown
    // by one spacing around it.
    EXPECT_EQ(r.boundaries[0].particles.size(),
              (21u * 21u * 21u - 19u * 19u * 19u) + (23u * 23u * 23u - 21u * 21u * 21u));
    for (const Vec3d& u : r.fluid.velocities) {
        EXPECT_EQ(u, Vec3d(1, 0, 0));
    }
    EXPECT_EQ(r.particleProperties.get<double>("particleSpacing"), 0.05);
    EXPECT_NEAR(r.particleProperties.get<double>("particleVolume"), 1.25e-4, 1e-18);
    EXPECT_EQ(r.particleProperties.get<long>("fluid/count"), 512);
    EXPECT_NEAR(r.particleProperties.get<double>("fluid/phases/water/mass"), 0.125, 1e-12);
    EXPECT_EQ(r.particleProperties.get<std::string>("boundaries/tank/motion/type"), "none");
    EXPECT_NEAR(r.regions[0].sampledVolume, 0.064, 1e-12);
    EXPECT_NEAR(r.regions[0].referenceVolume, 0.064, 1e-12);
    // The distance grid of the tank: negative in the walls, positive in the water.
    EXPECT_LT(r.boundaries[0].distance.value(Vec3d(-0.05, 0.5, 0.5)), 0);
    EXPECT_GT(r.boundaries[0].distance.value(Vec3d(0.05, 0.5, 0.5)), 0);
}

TEST(SampleScene, GapHoldsForEveryParticle) {
    // Water filling the whole tank, jittered: the wall layer of the lattice goes.
    const SampleResult r = sample(
        tankCase("jitter 0.3; gap 0.06;", "    all { type box; min (0 0 0); max (1 1 1); }\n"));
    EXPECT_GT(r.removedNearBoundaries, 0u);
    std::vector<Vec3d> wall = r.boundaries[0].particles.positions;
    const PointGrid grid(wall, 0.06);
    for (const Vec3d& p : r.fluid.positions) {
        EXPECT_FALSE(grid.anyCloserThan(p, 0.06));
    }
}

TEST(SampleScene, MovingBoundaryIsStoredInTheBodyFrame) {
    const SampleResult r = sample(tankCase(
        "boundaries { paddle { type box; min (0.6 0.1 0.1); max (0.7 0.5 0.9);"
        " motion { type constantVelocity; velocity (0.1 0 0); origin (0.65 0.3 0.5); } } }"));
    ASSERT_EQ(r.boundaries.size(), 2u);
    const SampledBoundary& paddle = r.boundaries[1];
    EXPECT_EQ(paddle.name, "paddle");
    EXPECT_EQ(r.particleProperties.get<std::string>("boundaries/paddle/frame"), "body");
    BoundingBox b;
    for (const Vec3d& p : paddle.particles.positions) {
        b.extend(p);
    }
    EXPECT_NEAR((b.lo - Vec3d(-0.05, -0.2, -0.4)).norm(), 0, 1e-12);
    EXPECT_NEAR((b.hi - Vec3d(0.05, 0.2, 0.4)).norm(), 0, 1e-12);
    EXPECT_EQ(r.particleProperties.get<std::string>("boundaries/paddle/motion/type"),
              "constantVelocity");
}

// A paddle 0.03 m thick at 0.05 m voxels can fall between the voxel centres (the waveTank
// tutorial at a coarse spacing did): the voxel is halved until the body shows, and its
// surface mesh spans the paddle to within a voxel.
TEST(SampleScene, ThinBoundaryGetsFinerVoxels) {
    const std::string text =
        tankCase("boundaries { paddle { type box; min (0.611 0.1 0.1); max (0.641 0.5 0.9); } }");
    const Dictionary d = Dictionary::parse(text, "sampleDict");
    const FluidProperties fp(Dictionary::parse(phasesText, "fluidProperties"));
    std::ostringstream out, err;
    Log log("sphSample", out, err);
    const SampleResult r = SampleScene(d, fp, Vec3d(0, -9.81, 0), ".").sample(log);
    ASSERT_EQ(r.boundaries.size(), 2u);
    const TriangleMesh& surface = r.boundaries[1].surface;
    ASSERT_FALSE(surface.triangles.empty());
    BoundingBox b;
    for (const auto& v : surface.vertices) {
        b.extend(v.cast<double>());
    }
    // The finer voxel is 0.025 m (one halving); the mesh lies within one of the box.
    EXPECT_NEAR(b.lo.x(), 0.611, 0.025);
    EXPECT_NEAR(b.hi.x(), 0.641, 0.025);
    EXPECT_NEAR(b.hi.z(), 0.9, 0.025);
    EXPECT_NE(err.str().find("boundaries/paddle: thinner than distanceVoxelSize 0.05 m"),
              std::string::npos)
        << err.str();
}

TEST(SampleScene, MeshRegionVolumeIsLogged) {
    TestDir dir;
    // An octahedron |x| + |y| + |z| <= r, r = 0.3, centred in the tank: volume 4 r^3 / 3.
    TriangleMesh m;
    for (const Vec3d& v : {Vec3d(1, 0, 0), Vec3d(-1, 0, 0), Vec3d(0, 1, 0), Vec3d(0, -1, 0),
                           Vec3d(0, 0, 1), Vec3d(0, 0, -1)}) {
        m.vertices.push_back(v.cast<float>());
    }
    m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                   {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    m.save(dir / "octahedron.obj");
    const SampleResult r = sample(tankCase("",
                                           "    gem { type mesh; file \"octahedron.obj\"; scale "
                                           "0.3; translate (0.5 0.5 0.5); phase oil; }\n"),
                                  dir.path());
    ASSERT_EQ(r.regions.size(), 1u);
    EXPECT_NEAR(r.regions[0].referenceVolume, 4.0 * 0.027 / 3.0, 1e-6);
    // r / s = 6: lattice error of a polyhedron of this size, ~ area * s / 4 at worst: 15%.
    EXPECT_NEAR(r.regions[0].sampledVolume, 0.036, 0.15 * 0.036);
    for (int phase : r.fluid.phase) {
        EXPECT_EQ(phase, 1);
    }
}

TEST(SampleScene, MeshBoundaryLayersLieInTheSolid) {
    TestDir dir;
    // The octahedron |x| + |y| + |z| <= 0.25 about (0.7 0.5 0.5) as a wall, two layers.
    TriangleMesh m;
    for (const Vec3d& v : {Vec3d(1, 0, 0), Vec3d(-1, 0, 0), Vec3d(0, 1, 0), Vec3d(0, -1, 0),
                           Vec3d(0, 0, 1), Vec3d(0, 0, -1)}) {
        m.vertices.push_back(v.cast<float>());
    }
    m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                   {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    m.save(dir / "rock.stl");
    const SampleResult r =
        sample(tankCase("boundaries { rock { type mesh; file \"rock.stl\"; scale 0.25;"
                        " translate (0.7 0.5 0.5); layers 2; } }"),
               dir.path());
    ASSERT_EQ(r.boundaries.size(), 2u);
    const SampledBoundary& rock = r.boundaries[1];
    ASSERT_GT(rock.particles.size(), 100u);
    const Vec3d c(0.7, 0.5, 0.5);
    for (std::size_t i = 0; i < rock.particles.size(); ++i) {
        const Vec3d q = rock.particles.positions[i] - c;
        // Distance to the face planes |x|+|y|+|z| = 0.25, inward positive, for a point near a face.
        const double depth = (0.25 - q.cwiseAbs().sum()) / std::sqrt(3.0);
        // Layer 0 on the facets; layer 1 on the level set at -s (half a voxel of grid error,
        // more where the offset surface rounds the octahedron's edges).
        const double expected = 0.05 * rock.particles.layer[i];
        EXPECT_NEAR(depth, expected, rock.particles.layer[i] == 0 ? 1e-6 : 0.02) << i;
        EXPECT_GT(rock.particles.normals[i].dot(q.normalized()), 0.3);  // out of the rock
    }
    // The water cube is clear of the rock.
    for (const Vec3d& p : r.fluid.positions) {
        EXPECT_GT((p - c).cwiseAbs().sum(), 0.25);
    }
}

TEST(SampleScene, ErrorsNameTheEntry) {
    TestDir dir;
    EXPECT_EQ(errorOf("particleSpacing 0;\n" + tankCase().substr(tankCase().find('\n') + 1)),
              "sampleDict:1: particleSpacing: expected a positive length (m), found number 0");
    EXPECT_EQ(errorOf(tankCase("", "    ship { type mesh; file \"missing.stl\"; }\n"), dir.path()),
              "sampleDict:6: fluid/ship/file: " + (dir / "missing.stl").string() +
                  ": cannot read surface: no such file");
    EXPECT_EQ(
        errorOf(tankCase("", "    big { type box; min (0.5 0.5 0.5); max (1.5 0.9 0.9); }\n")),
        "sampleDict:6: fluid/big: the region spans (0.5 0.5 0.5) to (1.5 0.9 0.9), which is not "
        "inside the "
        "domain (0 0 0) to (1 1 1)");
    EXPECT_EQ(
        errorOf(tankCase("", "    drop { type sphere; centre (0.5 0.5 0.5); radius 0.01; }\n")),
        "sampleDict:6: fluid/drop: no particle lies inside this region at particleSpacing 0.05 (is "
        "it thinner "
        "than the spacing, or outside the domain?)");
    EXPECT_EQ(
        errorOf(tankCase("",
                         "    a { type box; min (0.1 0.1 0.1); max (0.5 0.5 0.5); }\n"
                         "    b { type sphere; centre (0.5 0.5 0.5); radius 0.2; phase oil; }\n")),
        "sampleDict:7: fluid/b: overlaps fluid/a (phase 'water') with phase 'oil', e.g. at (0.475 "
        "0.425 "
        "0.325); regions of different phases must not overlap");
    EXPECT_EQ(errorOf(tankCase("", "    a { type bx; min (0.1 0.1 0.1); max (0.5 0.5 0.5); }\n")),
              "sampleDict:6: fluid/a/type: unknown 'bx'; valid: box, cylinder, difference, "
              "halfSpace, intersection, "
              "mesh, plane, sphere, union");
    EXPECT_EQ(errorOf(tankCase(
                  "", "    a { type box; min (0.1 0.1 0.1); max (0.5 0.5 0.5); phase air; }\n")),
              "sampleDict:6: fluid/a/phase: unknown phase 'air'; valid (constant/fluidProperties): "
              "water, oil");
    EXPECT_EQ(errorOf(tankCase("lattce hcp;")),
              "sampleDict:8: 'lattce' is not a key of the top level (did you mean 'lattice'?)");
}
