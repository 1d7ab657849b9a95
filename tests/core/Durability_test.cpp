#include "core/Durability.h"

#include "common/TestDir.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <fstream>

namespace spindrift {
namespace {

namespace fs = std::filesystem;

TEST(Durability, OnUnlessTheEnvironmentTurnsItOff) {
    const char* v = std::getenv("SPINDRIFT_FSYNC");
    EXPECT_EQ(durableWrites(), v == nullptr || std::string(v) != "0");
}

TEST(Durability, SyncsFilesAndFoldersOfATree) {
    test::TestDir dir;
    fs::create_directories(dir / "t" / "fluid");
    std::ofstream(dir / "t" / "fluid" / "U") << "x";
    std::ofstream(dir / "t" / "time") << "y";
    fs::create_symlink("/nonexistent", dir / "t" / "link");  // not followed
    EXPECT_NO_THROW(syncTree(dir / "t"));
    EXPECT_NO_THROW(syncPath(dir / "t" / "time"));
}

TEST(Durability, AMissingPathIsAnErrorNamingIt) {
    if (!durableWrites()) {
        GTEST_SKIP() << "SPINDRIFT_FSYNC=0";
    }
    test::TestDir dir;
    try {
        syncPath(dir / "gone");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).find((dir / "gone").string() + ": cannot open"), 0u)
            << e.what();
    }
}

}  // namespace
}  // namespace spindrift
