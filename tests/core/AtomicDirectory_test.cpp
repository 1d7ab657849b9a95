#include "core/AtomicDirectory.h"

#include "common/TestDir.h"
#include "core/Error.h"
#include "core/TimeFolders.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace spindrift {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// Names in `dir`, hidden ones included.
std::vector<std::string> entries(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) {
        names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
}

TEST(AtomicDirectory, NothingVisibleBeforeCommit) {
    test::TestDir dir;
    AtomicDirectory a(dir / "0.1");
    std::ofstream(a.path() / "U") << "new";
    EXPECT_FALSE(fs::exists(dir / "0.1"));
    EXPECT_TRUE(AtomicDirectory::isTemporaryName(a.path().filename().string()));
    EXPECT_EQ(a.path().parent_path(), dir.path());  // same file system: rename is atomic
    EXPECT_TRUE(listTimeFolders(dir.path()).empty());
    a.commit();
    EXPECT_EQ(slurp(dir / "0.1" / "U"), "new");
    EXPECT_EQ(entries(dir.path()), (std::vector<std::string>{"0.1"}));
}

TEST(AtomicDirectory, ReplacesAnExistingFolderWhole) {
    test::TestDir dir;
    fs::create_directory(dir / "0.1");
    std::ofstream(dir / "0.1" / "U") << "old";
    std::ofstream(dir / "0.1" / "stale") << "old";
    AtomicDirectory a(dir / "0.1");
    std::ofstream(a.path() / "U") << "new";
    a.commit();
    EXPECT_EQ(slurp(dir / "0.1" / "U"), "new");
    EXPECT_FALSE(fs::exists(dir / "0.1" / "stale"));
    EXPECT_EQ(entries(dir.path()), (std::vector<std::string>{"0.1"}));
}

TEST(AtomicDirectory, FailureBeforeCommitKeepsTheOldFolder) {
    test::TestDir dir;
    fs::create_directory(dir / "0.1");
    std::ofstream(dir / "0.1" / "U") << "old";
    try {
        AtomicDirectory a(dir / "0.1");
        std::ofstream(a.path() / "U") << "half";
        throw std::runtime_error("simulated failure while writing");
    } catch (const std::runtime_error&) {
    }
    EXPECT_EQ(slurp(dir / "0.1" / "U"), "old");
    EXPECT_EQ(entries(dir.path()), (std::vector<std::string>{"0.1"}));
}

TEST(AtomicDirectory, KilledWriterLeavesOnlyAHiddenTemporary) {
    test::TestDir dir;
    fs::create_directory(dir / "0.1");
    std::ofstream(dir / "0.1" / "U") << "old";
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        // The child dies mid-write, without unwinding, as a killed process would.
        AtomicDirectory a(dir / "0.1");
        std::ofstream(a.path() / "U") << "half";
        std::ofstream(a.path() / "rho") << "ha";
        _exit(0);
    }
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));

    const std::vector<std::string> left = entries(dir.path());
    ASSERT_EQ(left.size(), 2u);  // 0.1 and the child's temporary
    EXPECT_TRUE(AtomicDirectory::isTemporaryName(left[0]));
    EXPECT_EQ(left[1], "0.1");
    EXPECT_EQ(slurp(dir / "0.1" / "U"), "old");
    const std::vector<Instant> times = listTimeFolders(dir.path());
    ASSERT_EQ(times.size(), 1u);
    EXPECT_EQ(times[0].name, "0.1");

    // The next writer of the same folder removes the dead process's temporary.
    AtomicDirectory next(dir / "0.1");
    next.commit();
    EXPECT_EQ(entries(dir.path()), (std::vector<std::string>{"0.1"}));
}

TEST(AtomicDirectory, CommitIfAbsentKeepsAnExistingTarget) {
    test::TestDir dir;
    fs::create_directory(dir / "0.1");
    std::ofstream(dir / "0.1" / "U") << "theirs";
    AtomicDirectory a(dir / "0.1");
    std::ofstream(a.path() / "U") << "ours";
    EXPECT_FALSE(a.commitIfAbsent());
    EXPECT_EQ(slurp(dir / "0.1" / "U"), "theirs");
    EXPECT_FALSE(a.committed());
}

TEST(AtomicDirectory, CreatesMissingParents) {
    test::TestDir dir;
    AtomicDirectory a(dir / "case" / "0.1" / "fluid");
    a.commit();
    EXPECT_TRUE(fs::is_directory(dir / "case" / "0.1" / "fluid"));
}

TEST(AtomicDirectory, RemoveDirectoryAtomically) {
    test::TestDir dir;
    fs::create_directories(dir / "0.2" / "fluid");
    std::ofstream(dir / "0.2" / "fluid" / "U") << "x";
    EXPECT_TRUE(removeDirectoryAtomically(dir / "0.2"));
    EXPECT_TRUE(entries(dir.path()).empty());
    EXPECT_FALSE(removeDirectoryAtomically(dir / "0.2"));
}

TEST(AtomicDirectory, AMissingParentIsAnErrorWhenItMustExist) {
    // sphSurface adding surface/ to a time that sphSolve's purgeWrite removed: making the
    // time again would leave a folder holding surface/ alone.
    test::TestDir dir;
    EXPECT_THROW(AtomicDirectory(dir / "0.1" / "surface", AtomicDirectory::Parent::mustExist),
                 Error);
    EXPECT_TRUE(entries(dir.path()).empty());
}

TEST(AtomicDirectory, CommitIntoAParentRemovedMeanwhileFailsAndMakesNothing) {
    test::TestDir dir;
    fs::create_directories(dir / "0.1" / "fluid");
    AtomicDirectory a(dir / "0.1" / "surface", AtomicDirectory::Parent::mustExist);
    std::ofstream(a.path() / "surface.ply") << "ply";
    EXPECT_TRUE(removeDirectoryAtomically(dir / "0.1"));
    EXPECT_THROW(a.commit(), Error);
    EXPECT_FALSE(a.committed());
    EXPECT_TRUE(entries(dir.path()).empty());
}

TEST(AtomicDirectory, RemovalIsNotHeldUpByAWriterStillWritingInIt) {
    // A writer that opened a file before the removal renamed its folder keeps writing into
    // it; the hidden folder is deleted all the same, and no name comes back.
    test::TestDir dir;
    fs::create_directories(dir / "0.2" / "fluid");
    std::ofstream late(dir / "0.2" / "fluid" / "late");
    EXPECT_TRUE(removeDirectoryAtomically(dir / "0.2"));
    late << "written after the removal";
    late.close();
    EXPECT_TRUE(entries(dir.path()).empty());
}

TEST(AtomicDirectory, SpellTargetsHidesStagingNames) {
    const std::string pid = std::to_string(getpid());
    EXPECT_EQ(AtomicDirectory::spellTargets("case/.0.04.tmp-" + pid +
                                            "-0/fluid/U: writing failed (disk full?)"),
              "case/0.04/fluid/U: writing failed (disk full?)");
    EXPECT_EQ(AtomicDirectory::spellTargets(".0.04.tmp-1-2/fluid/U"), "0.04/fluid/U");
    EXPECT_EQ(AtomicDirectory::spellTargets("c/0.1/.surface.tmp-9-1/.surface.ply.tmp-9-2: x"),
              "c/0.1/surface/surface.ply: x");
    EXPECT_EQ(AtomicDirectory::spellTargets("'/c/.0.1.tmp-3-4' x"), "'/c/0.1' x");
    // Names that are no staging names stay as they are, the removal's hidden .old- too.
    EXPECT_EQ(AtomicDirectory::spellTargets("c/.0.1.old-3-4 c/a.tmp-3-4 c/.x.tmp-y"),
              "c/.0.1.old-3-4 c/a.tmp-3-4 c/.x.tmp-y");
}

TEST(AtomicDirectory, RemoveStaleTemporariesSweepsWhatGoneProcessesLeft) {
    test::TestDir dir;
    const pid_t child = fork();
    if (child == 0) {
        _exit(0);
    }
    waitpid(child, nullptr, 0);  // a pid of this host that runs no more
    const std::string gone = std::to_string(child), alive = std::to_string(getpid());
    for (const std::string& name : std::vector<std::string>{
             ".0.1.tmp-" + gone + "-0", ".0.2.old-" + gone + "-3", ".0.3.tmp-" + alive + "-1",
             ".sphSolve.lock", "0.4", ".0.5.tmp-x-1"}) {
        fs::create_directory(dir / name);
    }
    removeStaleTemporaries(dir.path());
    EXPECT_EQ(entries(dir.path()),
              (std::vector<std::string>{".0.3.tmp-" + alive + "-1", ".0.5.tmp-x-1",
                                        ".sphSolve.lock", "0.4"}));
}

}  // namespace
}  // namespace spindrift
