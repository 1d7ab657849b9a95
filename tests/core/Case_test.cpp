#include "core/Case.h"

#include "common/TestDir.h"
#include "core/Log.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <thread>

namespace spindrift {
namespace {

namespace fs = std::filesystem;

void writeText(const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
}

const char* header =
    "FoamFile\n{\n    version 2.0;\n    format ascii;\n    class dictionary;\n"
    "    object controlDict;\n}\n";

std::vector<std::string> entries(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) {
        names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
}

TEST(Case, DictionariesAreReadOnceRelativeToTheCase) {
    test::TestDir dir;
    writeText(dir / "system" / "controlDict", std::string(header) + "endTime 2;\n");
    const Case run(dir.path());
    const Dictionary& a = run.dict("system/controlDict");
    EXPECT_EQ(a.get<double>("endTime"), 2.0);
    EXPECT_EQ(&a, &run.dict("system/controlDict"));
    EXPECT_EQ(run.findDict("system/sampleDict"), nullptr);
    try {
        run.dict("system/sampleDict");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  (dir / "system" / "sampleDict").string() + ": cannot open: no such file");
    }

    // runTimeModifiable: an edited file is read again into the same object.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    writeText(dir / "system" / "controlDict", std::string(header) + "endTime 3;\n");
    fs::last_write_time(
        dir / "system" / "controlDict",
        fs::last_write_time(dir / "system" / "controlDict") + std::chrono::seconds(1));
    EXPECT_TRUE(run.refresh("system/controlDict"));
    EXPECT_EQ(a.get<double>("endTime"), 3.0);
    EXPECT_FALSE(run.refresh("system/controlDict"));
}

// constant/particleProperties has one reader: spacing required and checked, the volume
// defaulting to its cube, the boundaries' motions by name, sphSample's other keys ignored.
TEST(Case, ParticlePropertiesAreReadOnce) {
    test::TestDir dir;
    const Case run(dir.path());
    EXPECT_FALSE(run.findParticleProperties());
    try {
        run.particleProperties();
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), (dir / "constant" / "particleProperties").string() +
                                             ": no such file (run sphSample, which writes it)");
    }
    writeText(dir / "constant" / "particleProperties",
              "particleSpacing 0.1;\nlattice cubic;\nfluid { count 3; }\n"
              "boundaries { tank { motion { type none; } } paddle { count 4; motion { type "
              "constantVelocity; velocity (1 0 0); } } }\n");
    const ParticleProperties p = run.particleProperties();
    EXPECT_DOUBLE_EQ(p.spacing(), 0.1);
    EXPECT_NEAR(p.volume(), 1e-3, 1e-15);
    EXPECT_TRUE(p.motion("paddle").moving());
    EXPECT_FALSE(p.motion("tank").moving());
    EXPECT_FALSE(p.motion("beach").moving());

    test::TestDir bad;
    writeText(bad / "constant" / "particleProperties", "particleSpacing -1;\n");
    try {
        Case(bad.path()).particleProperties();
        FAIL();
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("particleProperties:1"), std::string::npos) << m;
        EXPECT_NE(m.find("particleSpacing: expected a spacing > 0 (m), found number -1"),
                  std::string::npos)
            << m;
    }
}

TEST(Case, NotADirectory) {
    EXPECT_THROW(Case("/nonexistent/case"), Error);
}

TEST(Case, WriteSettingsFromControlDict) {
    test::TestDir dir;
    const Case bare(dir.path());
    EXPECT_EQ(bare.timeName(0.04), "0.04");
    EXPECT_EQ(bare.writeOptions().format, FieldFormat::ascii);  // OpenFOAM's default

    writeText(dir / "system" / "controlDict",
              std::string(header) +
                  "writeFormat binary;\nwritePrecision 8;\ntimeFormat fixed;\ntimePrecision 3;\n");
    const Case run(dir.path());
    EXPECT_EQ(run.timeName(0.04), "0.040");
    EXPECT_EQ(run.writeOptions().format, FieldFormat::binary);
    EXPECT_EQ(run.writeOptions().precision, 8);
}

TEST(Case, BadWriteFormatNamesTheEntry) {
    test::TestDir dir;
    writeText(dir / "system" / "controlDict", std::string(header) + "\nwriteFormat bin;\n");
    const Case run(dir.path());
    try {
        run.writeOptions();
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), (dir / "system" / "controlDict").string() +
                                             ":9: writeFormat: unknown 'bin'; valid: ascii, binary "
                                             "(did you mean 'binary'?)");
    }
}

TEST(Case, WritesAndReadsParticleSets) {
    test::TestDir dir;
    writeText(dir / "system" / "controlDict", std::string(header) + "writeFormat binary;\n");
    const Case run(dir.path());
    const std::vector<Vec3> x{{0, 0, 0}, {1, 2, 3}};
    run.writeFields(0.1, "fluid",
                    {Field::vectors("positions", x), Field::scalars("rho", std::vector<Real>{1, 2}),
                     Field::labels("id", {5, 6})});
    EXPECT_EQ(entries(dir.path()), (std::vector<std::string>{"0.1", "system"}));
    EXPECT_EQ(run.particleSets(run.times()[0]), (std::vector<std::string>{"fluid"}));
    // The header says where the field lives, as OpenFOAM's `location`.
    EXPECT_NE(readFileBytes(dir / "0.1" / "fluid" / "rho").find("location    \"0.1/fluid\";"),
              std::string::npos);

    // A file in the set that is not a field is passed over, not an error.
    writeText(dir / "0.1" / "fluid" / "notes", "written by hand\n");
    std::vector<Case::Skipped> skipped;
    const std::vector<Field> fields = run.readFields(dir / "0.1" / "fluid", &skipped);
    ASSERT_EQ(fields.size(), 3u);
    EXPECT_EQ(fields[0].name(), "id");
    EXPECT_EQ(fields[1].name(), "positions");
    EXPECT_EQ(fields[2].name(), "rho");
    EXPECT_EQ(fields[1].asVectors<Real>(), x);
    ASSERT_EQ(skipped.size(), 1u);
    EXPECT_EQ(skipped[0].file, (dir / "0.1" / "fluid" / "notes").string());

    // Adding a set to an existing time leaves the other set alone.
    run.writeFields(0.1, "whitewater", {Field::vectors("positions", x)});
    EXPECT_EQ(run.particleSets(run.times()[0]), (std::vector<std::string>{"fluid", "whitewater"}));
    EXPECT_EQ(entries(dir / "0.1"), (std::vector<std::string>{"fluid", "whitewater"}));
    // Rewriting a set replaces it whole.
    run.writeFields(0.1, "fluid", {Field::vectors("positions", x)});
    EXPECT_EQ(entries(dir / "0.1" / "fluid"), (std::vector<std::string>{"positions"}));
}

TEST(Case, BadFieldsWriteNothing) {
    test::TestDir dir;
    const Case run(dir.path());
    try {
        run.writeFields(0.2, "fluid",
                        {Field::vectors("positions", std::vector<float>{0, 0, 0, 1, 1, 1}),
                         Field::scalars("rho", std::vector<float>{1})});
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), (dir / "0.2" / "fluid").string() +
                                             ": field 'rho' has 1 values, but 'positions' has 2");
    }
    EXPECT_THROW(run.writeFields(0.2, "fluid",
                                 {Field::scalars("a", std::vector<float>{1}),
                                  Field::scalars("a", std::vector<float>{1})}),
                 Error);
    EXPECT_TRUE(entries(dir.path()).empty());
}

TEST(Case, TimeWriterCommitsSeveralSetsAtOnce) {
    test::TestDir dir;
    const Case run(dir.path());
    {
        TimeWriter w = run.writeTime(0.5);
        w.writeFields("fluid", {Field::scalars("p", std::vector<float>{1})});
        std::ofstream(w.setPath("surface") / "fluid.ply") << "ply\n";
        EXPECT_TRUE(run.times().empty());  // nothing visible before commit
        w.commit();
    }
    EXPECT_EQ(entries(dir / "0.5"), (std::vector<std::string>{"fluid", "surface"}));
    {
        TimeWriter abandoned = run.writeTime(0.6);
        abandoned.writeFields("fluid", {Field::scalars("p", std::vector<float>{1})});
    }
    EXPECT_EQ(entries(dir.path()), (std::vector<std::string>{"0.5"}));
}

TEST(Case, AddingASetToAMissingTimeIsAnErrorAndMakesNothing) {
    test::TestDir dir;
    const Case run(dir.path());
    EXPECT_THROW(run.writeTime(0.5, TimeWriter::Existing::addSets), Error);
    EXPECT_TRUE(entries(dir.path()).empty());
}

TEST(Case, ATimeRemovedBeforeItsAddedSetIsCommittedStaysRemoved) {
    // sphSurface against a running sphSolve's purgeWrite: no folder holding surface/ alone.
    for (auto existing : {TimeWriter::Existing::addSets, TimeWriter::Existing::keepOtherSets}) {
        test::TestDir dir;
        const Case run(dir.path());
        run.writeFields(0.5, "fluid", {Field::scalars("p", std::vector<float>{1})});
        TimeWriter w = run.writeTime(0.5, existing);
        std::ofstream(w.setPath("surface") / "surface.ply") << "ply\n";
        EXPECT_TRUE(removeDirectoryAtomically(run.timePath(run.times().at(0))));
        EXPECT_THROW(w.commit(), Error);
        EXPECT_TRUE(entries(dir.path()).empty());
    }
}

TEST(Case, UnlessVanishedSkipsATimeRemovedMeanwhileAndRethrowsOtherFailures) {
    test::TestDir dir;
    const Case run(dir.path());
    run.writeFields(0.5, "fluid", {Field::scalars("p", std::vector<float>{1})});
    const Instant t = run.times().at(0);
    std::ostringstream out, err;
    Log log("sphSurface", out, err);
    EXPECT_TRUE(run.unlessVanished(t, log, [] {}));
    EXPECT_THROW(run.unlessVanished(t, log, [] { throw Error("a bad field"); }), Error);
    EXPECT_EQ(log.warnings(), 0);

    EXPECT_FALSE(run.unlessVanished(t, log, [&] {
        removeDirectoryAtomically(run.timePath(t));
        TimeWriter w = run.writeTime(t.value, TimeWriter::Existing::addSets);
    }));
    EXPECT_EQ(log.warnings(), 1);
    EXPECT_NE(err.str().find(run.timePath(t).string() + ": the time folder was removed while in "
                                                        "use"),
              std::string::npos)
        << err.str();
    EXPECT_NE(err.str().find("no such time folder"), std::string::npos) << err.str();
    EXPECT_TRUE(entries(dir.path()).empty());
}

}  // namespace
}  // namespace spindrift
