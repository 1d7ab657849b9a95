#include "core/CaseLock.h"

#include "common/TestDir.h"
#include "core/Error.h"
#include "core/Log.h"

#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace spindrift {
namespace {

namespace fs = std::filesystem;

std::string hostName() {
    char name[256] = {};
    gethostname(name, sizeof name - 1);
    return name;
}

// The message of the Error that taking `application`'s lock on `dir` throws ("" if none).
std::string refusal(const fs::path& dir, const std::string& application = "sphSolve") {
    try {
        CaseLock lock(dir, application);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

void writeRecord(const fs::path& file, const std::string& pid, const std::string& host) {
    std::ofstream(file) << "application sphSolve;\npid         " << pid << ";\nhost        " << host
                        << ";\nsince       2025-03-01T12:00:05+0000;\n";
}

// A pid that ran on this host and runs no more.
pid_t goneProcess() {
    const pid_t child = fork();
    if (child == 0) {
        _exit(0);
    }
    waitpid(child, nullptr, 0);
    return child;
}

TEST(CaseLock, ASecondWriterIsRefusedNamingTheHolder) {
    test::TestDir dir;
    CaseLock first(dir.path(), "sphSolve");
    EXPECT_EQ(first.file(), dir / ".sphSolve.lock");
    const std::string message = refusal(dir.path());
    EXPECT_EQ(message.find(dir.path().string() + ": locked by sphSolve pid " +
                           std::to_string(getpid()) + " on host " + hostName() + " since "),
              0u)
        << message;
    EXPECT_NE(
        message.find("(remove " + (dir / ".sphSolve.lock").string() + " if that process is gone)"),
        std::string::npos)
        << message;
    EXPECT_EQ(refusal(dir.path(), "sphFoam"), "");  // another application's lock
}

TEST(CaseLock, TheLockGoesWithItsHolder) {
    test::TestDir dir;
    { CaseLock first(dir.path(), "sphSolve"); }
    EXPECT_FALSE(fs::exists(dir / ".sphSolve.lock"));
    EXPECT_EQ(refusal(dir.path()), "");
}

TEST(CaseLock, AnotherProcessHoldsItUntilKilledThenItIsStale) {
    test::TestDir dir;
    int ready[2];
    ASSERT_EQ(pipe(ready), 0);
    const pid_t holder = fork();
    if (holder == 0) {
        CaseLock lock(dir.path(), "sphSolve");
        (void)!write(ready[1], "x", 1);
        pause();
        _exit(0);
    }
    char c;
    ASSERT_EQ(read(ready[0], &c, 1), 1);
    EXPECT_NE(refusal(dir.path()).find("locked by sphSolve pid " + std::to_string(holder)),
              std::string::npos);
    kill(holder, SIGKILL);  // no destructor runs: the file stays, its flock goes
    waitpid(holder, nullptr, 0);
    ASSERT_TRUE(fs::exists(dir / ".sphSolve.lock"));

    std::ostringstream out, err;
    Log log("sphSolve", out, err);
    CaseLock lock(dir.path(), "sphSolve", &log);
    EXPECT_EQ(log.warnings(), 1);
    EXPECT_NE(err.str().find("taking over the stale lock of sphSolve pid " +
                             std::to_string(holder) + " on host " + hostName()),
              std::string::npos)
        << err.str();
    std::ifstream in(lock.file());
    std::stringstream record;
    record << in.rdbuf();
    EXPECT_NE(record.str().find("pid         " + std::to_string(getpid()) + ";"), std::string::npos)
        << record.str();
    close(ready[0]);
    close(ready[1]);
}

TEST(CaseLock, ARecordOfAGoneProcessOfThisHostIsTakenOver) {
    test::TestDir dir;
    writeRecord(dir / ".sphSolve.lock", std::to_string(goneProcess()), hostName());
    std::ostringstream out, err;
    Log log("sphSolve", out, err);
    EXPECT_NO_THROW(CaseLock(dir.path(), "sphSolve", &log));
    EXPECT_EQ(log.warnings(), 1);
}

TEST(CaseLock, ARecordOfAnotherHostIsNeverTakenOver) {
    // Its processes cannot be seen from here, and the file system may not share flocks.
    test::TestDir dir;
    writeRecord(dir / ".sphSolve.lock", "812", "elsewhere");
    const std::string message = refusal(dir.path());
    EXPECT_NE(message.find("locked by sphSolve pid 812 on host elsewhere since "
                           "2025-03-01T12:00:05+0000 (remove "),
              std::string::npos)
        << message;
    EXPECT_TRUE(fs::exists(dir / ".sphSolve.lock"));
}

TEST(CaseLock, AnUnwritableCaseIsAnErrorNamingTheFile) {
    test::TestDir dir;
    const std::string message = refusal(dir / "missing");
    EXPECT_EQ(message.find((dir / "missing" / ".sphSolve.lock").string() +
                           ": cannot create the case lock: "),
              0u)
        << message;
}

}  // namespace
}  // namespace spindrift
