#include "render/RenderSettings.h"

#include "core/Dictionary.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <string>

namespace spindrift::render {
namespace {

constexpr const char* minimal = R"(
views
{
    front
    {
        camera { position (0 -3 1); lookAt (0 0 0); }
        draw (surface geometry);
    }
}
)";

std::string errorOf(const std::string& text) {
    try {
        RenderSettings::read(Dictionary::parse(text, "system/renderDict"));
    } catch (const Error& e) {
        return e.what();
    }
    return "no error";
}

TEST(RenderSettings, DefaultsAndOneView) {
    const RenderSettings s = RenderSettings::read(Dictionary::parse(minimal, "system/renderDict"));
    EXPECT_EQ(s.options.samples, 4);
    EXPECT_EQ(s.toneMap.gamma, 0.0f);  // sRGB
    ASSERT_EQ(s.views.size(), 1u);
    const ViewSettings& v = s.views[0];
    EXPECT_EQ(v.name, "front");
    EXPECT_TRUE(v.draws(Layer::surface));
    EXPECT_TRUE(v.draws(Layer::geometry));
    EXPECT_FALSE(v.draws(Layer::volume));
    EXPECT_EQ(v.camera.width, 1280);
    EXPECT_EQ(v.camera.height, 720);
    EXPECT_EQ(v.camera.projection, Camera::Projection::perspective);
    EXPECT_EQ(s.surface.material.type, Material::Type::water);
    EXPECT_EQ(s.geometry.material.type, Material::Type::glossy);
    EXPECT_EQ(s.format, RenderSettings::Format::png);
    EXPECT_EQ(s.boundary.culling, Scene::Culling::front);  // a cutaway of sphSample's tank
    EXPECT_EQ(s.screenSpace.settings.smoothing, ScreenSpaceSettings::Smoothing::bilateral);
}

TEST(RenderSettings, ReadsEveryLayer) {
    const RenderSettings s = RenderSettings::read(Dictionary::parse(R"(
samples 9; maxBounces 2; minWeight 0.01; exposure -1; gamma 2.2; alpha yes; bvhQuality medium;
resolution (640 360); format exr;
background { type uniform; colour (0.1 0.2 0.3); }
sky { zenith (0 0 1); horizon (1 1 1); ground (0 0 0); up (0 1 0); intensity 2; }
sun { direction (1 1 1); colour (1 1 1); intensity 5; shadows no; }
surface { files "fluid*.ply"; material { type water; ior 1.5; absorption (1 2 3); } }
geometry { files (tank.stl); culling front; castShadows no;
           material { type diffuse; colour (0.5 0.5 0.5); } }
boundary { names (tank paddle); culling none; castShadows no; material { type diffuse; } }
volume { grid smoke; absorption (1 1 1); scattering (2 2 2); emission (0.1 0 0); stepSize 0.01;
         cutoff 0.01; jitter no; shadows no; shadowCellVoxels 2; maxStepFactor 8;
         thinStepDepth 0.3; }
levelSet { grid phi; material { type glossy; colour (1 0 0); specular 0.1; shininess 20; } }
particles { set fluid; field p; radius 0.01; shape disc; colourMap coolWarm; range (0 100);
            legend no; }
whitewater { set foam; radius 0.002; spray (1 0 0); foam (0 1 0); bubble (0 0 1); }
screenSpace { set fluid; radius 0.02; smoothing curvatureFlow; smoothingIterations 5;
              filterRadius 6; }
views
{
    top
    {
        camera { type orthographic; position (0 0 5); lookAt (0 0 0); up (0 1 0); height 2;
                 resolution (100 50); }
        draw (particles whitewater volume levelSet screenSpace boundary);
        samples 1;
    }
}
)",
                                                                    "renderDict"));
    EXPECT_EQ(s.options.samples, 9);
    EXPECT_EQ(s.options.maxBounces, 2);
    EXPECT_FLOAT_EQ(s.options.minWeight, 0.01f);
    EXPECT_FLOAT_EQ(s.toneMap.exposure, -1.0f);
    EXPECT_FLOAT_EQ(s.toneMap.gamma, 2.2f);
    EXPECT_TRUE(s.alpha);
    EXPECT_EQ(s.bvhQuality, Scene::BuildQuality::medium);
    EXPECT_EQ(s.background.type, Environment::Background::Type::uniform);
    EXPECT_TRUE(s.background.top.isApprox(Vec3f(0.1f, 0.2f, 0.3f)));
    EXPECT_FALSE(s.sun.shadows);
    EXPECT_EQ(s.surface.pattern, "fluid*.ply");
    EXPECT_FLOAT_EQ(s.surface.material.ior, 1.5f);
    EXPECT_EQ(s.geometry.files, std::vector<std::string>{"tank.stl"});
    EXPECT_EQ(s.geometry.material.type, Material::Type::diffuse);
    EXPECT_EQ(s.geometry.culling, Scene::Culling::front);
    EXPECT_FALSE(s.geometry.castShadows);
    EXPECT_EQ(s.volume.grid, "smoke");
    EXPECT_FLOAT_EQ(s.volume.settings.stepSize, 0.01f);
    EXPECT_EQ(s.volume.settings.shadowCellVoxels, 2);
    EXPECT_EQ(s.volume.settings.maxStepFactor, 8);
    EXPECT_FLOAT_EQ(s.volume.settings.thinStepDepth, 0.3f);
    EXPECT_EQ(s.levelSet.material.type, Material::Type::glossy);
    EXPECT_EQ(s.particles.shape, Scene::Kind::discs);
    ASSERT_TRUE(s.particles.range.has_value());
    EXPECT_FLOAT_EQ(s.particles.range->second, 100.0f);
    EXPECT_EQ(s.whitewater.set, "foam");
    EXPECT_EQ(s.screenSpace.settings.smoothingIterations, 5);
    EXPECT_EQ(s.screenSpace.settings.smoothing, ScreenSpaceSettings::Smoothing::curvatureFlow);
    EXPECT_EQ(s.format, RenderSettings::Format::exr);
    EXPECT_EQ(s.boundary.names, (std::vector<std::string>{"tank", "paddle"}));
    EXPECT_EQ(s.boundary.culling, Scene::Culling::none);
    EXPECT_FALSE(s.boundary.castShadows);
    EXPECT_EQ(s.boundary.material.type, Material::Type::diffuse);
    const ViewSettings& v = s.views.at(0);
    EXPECT_EQ(v.camera.projection, Camera::Projection::orthographic);
    EXPECT_FLOAT_EQ(v.camera.viewHeight, 2.0f);
    EXPECT_EQ(v.camera.width, 100);
    EXPECT_EQ(v.samples, 1);
    EXPECT_EQ(v.draw.size(), 6u);
    EXPECT_EQ(v.camera.camera().width(), 100);
}

TEST(RenderSettings, ShippedAnnotatedExampleReads) {
    const RenderSettings s = RenderSettings::read(
        Dictionary::read(std::string(SPINDRIFT_SOURCE_DIR) + "/etc/renderDict"));
    ASSERT_EQ(s.views.size(), 2u);
    EXPECT_EQ(s.views[0].name, "front");
    EXPECT_EQ(s.views[1].camera.projection, Camera::Projection::orthographic);
    // The example's defaults are the built-in ones.
    const RenderSettings d = RenderSettings::read(Dictionary::parse(minimal, "renderDict"));
    EXPECT_EQ(s.options.samples, d.options.samples);
    EXPECT_TRUE(s.sun.direction.isApprox(d.sun.direction));
    EXPECT_TRUE(s.surface.material.absorption.isApprox(d.surface.material.absorption));
    EXPECT_FLOAT_EQ(s.volume.settings.cutoff, d.volume.settings.cutoff);
    EXPECT_TRUE(s.volume.settings.scattering.isApprox(d.volume.settings.scattering));
}

TEST(RenderSettings, UpFollowsGravityUnlessGiven) {
    const RenderSettings s = RenderSettings::read(Dictionary::parse(minimal, "renderDict"));
    const RenderSettings y = orientToGravity(s, Vec3f(0.0f, -9.81f, 0.0f));
    EXPECT_TRUE(y.sky.up.isApprox(Vec3f::UnitY()));
    // The sun keeps its elevation above the new horizon and turns with it.
    const float elevation = s.sun.direction.normalized().dot(Vec3f::UnitZ());
    EXPECT_NEAR(y.sun.direction.normalized().dot(Vec3f::UnitY()), elevation, 1e-6f);
    const RenderSettings given =
        orientToGravity(RenderSettings::read(
                            Dictionary::parse(std::string("sky { up (0 0 1); }\n") + minimal, "r")),
                        Vec3f(0.0f, -9.81f, 0.0f));
    EXPECT_TRUE(given.sky.up.isApprox(Vec3f::UnitZ()));
    EXPECT_TRUE(orientToGravity(s, Vec3f::Zero()).sky.up.isApprox(Vec3f::UnitZ()));
}

TEST(RenderSettings, ErrorsNameFileLineKeyExpectedAndFound) {
    const std::string views = std::string(minimal);
    EXPECT_EQ(errorOf("samples -2;\n" + views),
              "system/renderDict:1: samples: expected a positive integer, found number -2");
    EXPECT_EQ(errorOf("smaples 2;\n" + views),
              "system/renderDict:1: 'smaples' is not a key of the top level (did you mean "
              "'samples'?)");
    EXPECT_EQ(
        errorOf("background { type gradiant; }\n" + views),
        "system/renderDict:1: background/type: unknown 'gradiant'; valid: gradient, sky, uniform "
        "(did you mean 'gradient'?)");
    EXPECT_EQ(
        errorOf("particles { colourMap jet; }\n" + views),
        "system/renderDict:1: particles/colourMap: unknown 'jet'; valid: coolWarm, grey, viridis");
    EXPECT_EQ(errorOf("surface { material { type water; colour (1 1 1); } }\n" + views),
              "system/renderDict:1: 'colour' is not a key of surface/material (keys read here: "
              "type, ior, absorption, shininess)");
    EXPECT_EQ(
        errorOf(
            R"(views { a { camera { position (0 -3 1); lookAt (0 0 0); } draw (surfaces); } })"),
        "system/renderDict:1: views/a/draw: unknown 'surfaces'; valid: boundary, geometry, "
        "levelSet, particles, screenSpace, surface, volume, whitewater (did you mean "
        "'surface'?)");
    EXPECT_EQ(
        errorOf(R"(views { a { camera { position (0 0 1); lookAt (0 0 0); } draw (surface); } })"),
        "system/renderDict:1: views/a/camera/up: expected a direction not parallel to the "
        "view direction");
    EXPECT_EQ(errorOf(R"(views { a { camera { type orthographic; position (0 0 1); lookAt (0 0 0);
                          up (0 1 0); } draw (surface); } })"),
              "system/renderDict:1: views/a/camera/height: missing key 'height' in views/a/camera "
              "(keys: type, position, lookAt, up)");
    EXPECT_NE(errorOf("resolution (640);\n" + views).find("resolution: expected (width height)"),
              std::string::npos);
    EXPECT_NE(errorOf("samples 2;").find("views"), std::string::npos);
}

}  // namespace
}  // namespace spindrift::render
