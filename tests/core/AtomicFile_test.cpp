#include "core/AtomicFile.h"

#include "common/TestDir.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace spindrift {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::size_t entryCount(const fs::path& dir) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) {
        ++n;
    }
    return n;
}

TEST(AtomicFile, NothingVisibleBeforeCommitThenTheWholeFile) {
    test::TestDir dir;
    std::ofstream(dir / "U") << "old";
    {
        AtomicFile f(dir / "U");
        EXPECT_EQ(f.path().parent_path(), dir.path());
        EXPECT_EQ(f.path().filename().string().front(), '.');
        std::ofstream(f.path()) << "new";
        EXPECT_EQ(slurp(dir / "U"), "old");
        f.commit();
    }
    EXPECT_EQ(slurp(dir / "U"), "new");
    EXPECT_EQ(entryCount(dir.path()), 1u);
}

TEST(AtomicFile, AnUncommittedFileLeavesTheOldOneAndNoTemporary) {
    test::TestDir dir;
    std::ofstream(dir / "p") << "old";
    {
        AtomicFile f(dir / "p");
        std::ofstream(f.path()) << "half";
    }
    EXPECT_EQ(slurp(dir / "p"), "old");
    EXPECT_EQ(entryCount(dir.path()), 1u);
}

TEST(AtomicFile, CommitWithNothingWrittenIsAnErrorNamingTheTarget) {
    test::TestDir dir;
    AtomicFile f(dir / "a.vdb");
    try {
        f.commit();
        FAIL() << "expected an Error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("a.vdb"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir / "a.vdb"));
}

TEST(AtomicFile, WriteFileAtomicallyCreatesTheFolderAndWritesEveryByte) {
    test::TestDir dir;
    const std::string bytes("a\0b\nc", 5);
    writeFileAtomically(dir / "VTK" / "fluid" / "f.vtp", bytes);
    EXPECT_EQ(slurp(dir / "VTK" / "fluid" / "f.vtp"), bytes);
    EXPECT_EQ(entryCount(dir / "VTK" / "fluid"), 1u);
}

// A folder in the file's place cannot be replaced by a rename: one error, no temporary.
TEST(AtomicFile, ARenameThatFailsIsAnErrorAndLeavesNoTemporary) {
    test::TestDir dir;
    fs::create_directories(dir / "f" / "inside");
    EXPECT_THROW(writeFileAtomically(dir / "f", "new"), Error);
    EXPECT_TRUE(fs::is_directory(dir / "f" / "inside"));
    EXPECT_EQ(entryCount(dir.path()), 1u);
}

TEST(AtomicFile, AStagingFolderRemovedMeanwhileIsNotMadeAgain) {
    // OpenVDB's surface.vdb written into sphSurface's staged surface/ of a time that
    // sphSolve's purgeWrite removed: the time must not come back holding surface/ alone.
    test::TestDir dir;
    const fs::path staged = dir / "0.1" / ".surface.tmp-1-0";
    EXPECT_THROW(AtomicFile(staged / "surface.vdb", AtomicFile::Folder::create), Error);
    EXPECT_FALSE(fs::exists(dir / "0.1"));
    AtomicFile fine(dir / "VTK" / "fluid" / "fluid_0.1.vtp", AtomicFile::Folder::create);
    EXPECT_TRUE(fs::is_directory(dir / "VTK" / "fluid"));
}

}  // namespace
}  // namespace spindrift
