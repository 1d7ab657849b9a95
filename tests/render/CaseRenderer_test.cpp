#include "render/CaseRenderer.h"

#include "common/TestDir.h"
#include "core/Case.h"
#include "core/Dictionary.h"
#include "core/Error.h"
#include "core/RigidBodyRecord.h"
#include "render/DensityVolume.h"
#include "render/Image.h"
#include "render/RenderSettings.h"
#include "render/TestMeshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

namespace spindrift::render {
namespace {

void writeText(const std::filesystem::path& file, const std::string& text) {
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file) << text;
}

/// A case with two walls as sphSample leaves them: `floor` (static) and `paddle`, a unit cube
/// in its body frame moving at 2 m/s along x; one empty time folder.
void writeWallCase(const std::filesystem::path& root) {
    std::filesystem::create_directories(root / "constant/boundary");
    test::box({-2, -2, -0.2f}, {2, 2, 0}).save(root / "constant/boundary/floor.ply");
    test::box({0, 0, 0}, {1, 1, 1}).save(root / "constant/boundary/paddle.ply");
    writeText(root / "constant/particleProperties", R"(
FoamFile { version 2.0; format ascii; class dictionary; object particleProperties; }
particleSpacing 0.05;
boundaries
{
    floor { count 1; layers 1; frame world; motion { type none; } }
    paddle { count 1; layers 1; frame body;
             motion { type constantVelocity; velocity (2 0 0); origin (0 0 0); } }
}
)");
    std::filesystem::create_directories(root / "0.5");
}

RenderSettings settingsFor(const std::string& text) {
    return RenderSettings::read(Dictionary::parse(text, "system/renderDict"));
}

TEST(CaseRenderer, WallsMoveWithTheirBodyMotion) {
    spindrift::test::TestDir dir;
    writeWallCase(dir.path());
    const Case run(dir.path());
    CaseRenderer renderer(run, settingsFor(R"(
views { top { camera { position (0 0 5); lookAt (0 0 0); up (0 1 0); } draw (boundary); } }
)"));
    ASSERT_EQ(renderer.boundaryFiles().size(), 2u);
    const auto at0 = renderer.boundaryMeshes(Instant{0.0, "0"});
    const auto at05 = renderer.boundaryMeshes(Instant{0.5, "0.5"});
    ASSERT_EQ(at05.size(), 2u);
    // Sorted by name: floor, then paddle. The floor stays; the paddle moves 2 m/s x 0.5 s.
    const auto floor = at05[0].boundingBox();
    EXPECT_NEAR(floor.lo.x(), -2.0, 1e-6);  // float vertices, exact small integers
    const auto p0 = at0[1].boundingBox();
    const auto p1 = at05[1].boundingBox();
    EXPECT_NEAR(p0.lo.x(), 0.0, 1e-6);  // pose(0) is the body frame
    EXPECT_NEAR(p1.lo.x(), 1.0, 1e-6);  // x = origin + v t, float rounding only
    EXPECT_NEAR(p1.hi.x(), 2.0, 1e-6);
    EXPECT_NEAR(p1.lo.y(), 0.0, 1e-6);
    EXPECT_NEAR(p1.lo.z(), 0.0, 1e-6);
}

TEST(CaseRenderer, RigidBodiesSitWhereTheirRecordPutsThem) {
    spindrift::test::TestDir dir;
    const auto root = dir.path();
    std::filesystem::create_directories(root / "constant/boundary");
    test::box({0, 0, 0}, {1, 1, 1}).save(root / "constant/boundary/crate.ply");
    writeText(root / "constant/particleProperties", R"(
FoamFile { version 2.0; format ascii; class dictionary; object particleProperties; }
particleSpacing 0.05;
boundaries { crate { count 1; layers 1; frame body; motion { type rigidBody; density 500; } } }
)");
    // Turned a quarter about z and lifted: x = (3 0 1) + R x0 puts (1 0 0) at (3 1 1).
    std::filesystem::create_directories(root / "0.5/uniform");
    RigidBodyRecord turned;
    turned.position = Vec3d(3, 0, 1);
    turned.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vec3d::UnitZ()));
    RigidBodyRecord::write(root / "0.5/uniform/rigidBodies", {{"crate", turned}});
    const Case run(root);
    CaseRenderer renderer(run, settingsFor(R"(
views { top { camera { position (0 0 5); lookAt (0 0 0); up (0 1 0); } draw (boundary); } }
)"));
    // No record at 0 (sphSolve has not written one): the start frame.
    const auto start = renderer.boundaryMeshes(Instant{0.0, "0"})[0].boundingBox();
    EXPECT_NEAR(start.lo.x(), 0.0, 1e-6);
    EXPECT_NEAR(start.hi.y(), 1.0, 1e-6);
    const auto moved = renderer.boundaryMeshes(Instant{0.5, "0.5"})[0].boundingBox();
    EXPECT_NEAR(moved.lo.x(), 2.0, 1e-6);  // the unit box turned: x in [3-1, 3]
    EXPECT_NEAR(moved.hi.x(), 3.0, 1e-6);
    EXPECT_NEAR(moved.lo.y(), 0.0, 1e-6);  // y in [0, 1]
    EXPECT_NEAR(moved.hi.y(), 1.0, 1e-6);
    EXPECT_NEAR(moved.lo.z(), 1.0, 1e-6);  // lifted by 1
}

TEST(CaseRenderer, BoundaryMaterialNamesAnUnknownBoundary) {
    spindrift::test::TestDir dir;
    writeWallCase(dir.path());
    const Case run(dir.path());
    try {
        CaseRenderer renderer(run, settingsFor(R"(
boundary { materials { padle { type diffuse; colour (0.6 0.4 0.2); } } }
views { top { camera { position (0 0 5); lookAt (0 0 0); up (0 1 0); } draw (boundary); } }
)"));
        FAIL() << "a material for a boundary that is not there was accepted";
    } catch (const Error& e) {
        EXPECT_NE(
            std::string(e.what()).find("boundary/materials/padle: expected the name of a "
                                       "boundary drawn, found 'padle' (drawn: floor, paddle)"),
            std::string::npos)
            << e.what();
    }
    // The right name is taken.
    CaseRenderer renderer(run, settingsFor(R"(
boundary { materials { paddle { type diffuse; colour (0.6 0.4 0.2); } } }
views { top { camera { position (0 0 5); lookAt (0 0 0); up (0 1 0); } draw (boundary); } }
)"));
    EXPECT_EQ(renderer.boundaryFiles().size(), 2u);
}

TEST(CaseRenderer, ExrFramesDecodeWithTheRequestedSize) {
    spindrift::test::TestDir dir;
    writeWallCase(dir.path());
    const Case run(dir.path());
    CaseRenderer renderer(run, settingsFor(R"(
format exr; samples 1;
boundary { culling none; }
views { top { camera { type orthographic; position (0 0 5); lookAt (0 0 0); up (0 1 0);
                       height 6; resolution (48 32); } draw (boundary); } }
)"));
    const Instant t{0.5, "0.5"};
    const auto& view = renderer.settings().views.at(0);
    const auto results = renderer.render(t, {&view}, 0);
    ASSERT_EQ(results.size(), 1u);
    EXPECT_EQ(results[0].file.extension(), ".exr");
    EXPECT_EQ(results[0].triangles, 24u);  // two boxes of 12 triangles
    const Image img = Image::readExr(results[0].file);
    EXPECT_EQ(img.width(), 48);
    EXPECT_EQ(img.height(), 32);
    // The floor covers the middle of the image (coverage 1), the corners see the background.
    EXPECT_FLOAT_EQ(img.alpha()[16 * 48 + 24], 1.0f);
    EXPECT_FLOAT_EQ(img.alpha()[0], 0.0f);
    renderer.writeSequence("top");
    std::ifstream list(results[0].file.parent_path() / "top.ffconcat");
    std::string text((std::istreambuf_iterator<char>(list)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("file 'top_0.5.exr'"), std::string::npos) << text;
}

TEST(CaseRenderer, VolumeFrameTransmitsTheBackgroundThroughTheBlock) {
    // A block of density 1, n voxels deep, absorbing only, against a white background with no
    // sky or sun, seen straight through orthographically: the centre pixel is exp(-sigma n h)
    // (the trilinear density falls to zero over one voxel at each face, so the block's optical
    // depth is sigma n h). The volume's per-frame cache is built while the scene is (the two
    // overlap): the frame must not depend on that, so two renders write the same bytes.
    spindrift::test::TestDir dir;
    const int n = 10;
    const float h = 0.1f;
    std::vector<float> ones(std::size_t(n * n * n), 1.0f);
    DensityVolume::fromDense(Vec3f::Zero(), h, {n, n, n}, ones)
        ->write(dir / "0.5/surface/density.vdb");
    const Case run(dir.path());
    CaseRenderer renderer(run, settingsFor(R"(
format exr; samples 4;
background { type uniform; colour (1 1 1); }
sky { intensity 0; }
sun { intensity 0; }
volume { absorption (2 2 2); scattering (0 0 0); emission (0 0 0); }
views { through { camera { type orthographic; position (0.45 0.45 5); lookAt (0.45 0.45 0);
                           up (0 1 0); height 2; resolution (32 32); } draw (volume); } }
)"));
    const auto& view = renderer.settings().views.at(0);
    const auto first = renderer.render(Instant{0.5, "0.5"}, {&view}, 0);
    ASSERT_EQ(first.size(), 1u);
    const Image img = Image::readExr(first[0].file);
    const float expected = std::exp(-2.0f * float(n) * h);
    // 1%: the jittered one-voxel steps through the two faces' linear ramps, and half floats.
    EXPECT_NEAR(img.at(16, 16).x(), expected, 0.01f * expected);
    EXPECT_NEAR(img.at(0, 0).x(), 1.0f, 1e-3f);  // the corner misses the block: background
    const std::string bytes = [&] {
        std::ifstream in(first[0].file, std::ios::binary);
        return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    }();
    const auto second = renderer.render(Instant{0.5, "0.5"}, {&view}, 0);
    std::ifstream again(second[0].file, std::ios::binary);
    EXPECT_EQ(bytes, std::string((std::istreambuf_iterator<char>(again)),
                                 std::istreambuf_iterator<char>()));
}

TEST(CaseRenderer, MissingWallsNameWhatMakesThem) {
    spindrift::test::TestDir dir;
    std::filesystem::create_directories(dir / "0.5");
    const Case run(dir.path());
    CaseRenderer renderer(run, settingsFor(R"(
views { top { camera { position (0 0 5); lookAt (0 0 0); up (0 1 0); } draw (boundary); } }
)"));
    const auto& view = renderer.settings().views.at(0);
    try {
        renderer.check(Instant{0.5, "0.5"}, {&view});
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("constant/boundary/*.ply: no wall surface (run "
                                             "sphSample)"),
                  std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace spindrift::render
