#include "core/ControlSettings.h"

#include "common/TestDir.h"
#include "core/Case.h"

#include <gtest/gtest.h>

#include <fstream>

namespace spindrift {
namespace {

ControlSettings output(const std::string& text) {
    const Dictionary d = Dictionary::parse(text, "system/controlDict");
    return ControlSettings::readOutput(&d);
}

std::string errorOf(const std::string& text) {
    try {
        output(text);
    } catch (const Error& e) {
        return e.what();
    }
    return "no error";
}

// The one default of every application: ascii, as OpenFOAM writes without writeFormat.
TEST(ControlSettings, DefaultsAreOpenFoamsWithOrWithoutAFile) {
    for (const ControlSettings& s : {ControlSettings::readOutput(nullptr), output("")}) {
        EXPECT_EQ(s.writeFormat, FieldFormat::ascii);
        EXPECT_EQ(s.writePrecision, 6);
        EXPECT_EQ(s.timeName(0.04), "0.04");
        EXPECT_EQ(s.timeName.format(), TimeFormat::general);
        EXPECT_EQ(s.timeName.precision(), 6);
    }
}

// sphSample, sphSurface and the others need no time loop: endTime and deltaT are not asked.
TEST(ControlSettings, OutputNeedsNoRunKeys) {
    const ControlSettings s =
        output("writeFormat binary; writePrecision 9; timeFormat fixed; timePrecision 3;");
    EXPECT_EQ(s.writeFormat, FieldFormat::binary);
    EXPECT_EQ(s.fieldWriteOptions().format, FieldFormat::binary);
    EXPECT_EQ(s.fieldWriteOptions().precision, 9);
    EXPECT_EQ(s.timeName(0.04), "0.040");
    const Dictionary noLoop = Dictionary::parse("writeFormat binary;", "system/controlDict");
    EXPECT_THROW(ControlSettings::read(noLoop), Error);  // sphSolve's reader requires them
}

TEST(ControlSettings, KeywordsFailWithTheRegistrysMessage) {
    EXPECT_EQ(errorOf("\nwriteFormat bianry;"),
              "system/controlDict:2: writeFormat: unknown 'bianry'; valid: ascii, binary (did "
              "you mean 'binary'?)");
    EXPECT_EQ(errorOf("timeFormat sci;"),
              "system/controlDict:1: timeFormat: unknown 'sci'; valid: fixed, general, "
              "scientific (did you mean 'scientific'?)");
    EXPECT_EQ(errorOf("timePrecision 0;"),
              "system/controlDict:1: timePrecision: expected 1 to 30 digits, found number 0");
}

// sphSample and sphSolve wrote different formats from one case before: both read it here.
TEST(ControlSettings, TheCaseAndTheRunLoopAgree) {
    test::TestDir dir;
    std::filesystem::create_directories(dir / "system");
    std::ofstream(dir / "system" / "controlDict")
        << "endTime 1; deltaT 1e-3; writeInterval 0.1; timePrecision 3;\n";
    const Case run(dir.path());
    const ControlSettings all = ControlSettings::read(run.dict("system/controlDict"));
    EXPECT_EQ(run.writeOptions().format, all.writeFormat);
    EXPECT_EQ(run.writeOptions().format, FieldFormat::ascii);
    EXPECT_EQ(run.timeName(1.0 / 3), all.timeName(1.0 / 3));
    EXPECT_EQ(run.timeName(1.0 / 3), "0.333");
}

}  // namespace
}  // namespace spindrift
