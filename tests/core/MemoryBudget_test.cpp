// core/MemoryBudget: the free memory read from the machine, and the refusal of an estimate
// that cannot fit in it (issue 16: applications grew until the kernel killed them).
#include "core/MemoryBudget.h"

#include "core/Args.h"
#include "core/Parallel.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>
#include <new>
#include <string>

namespace {

using spindrift::availableMemory;
using spindrift::Error;
using spindrift::formatBytes;
using spindrift::MemoryEstimate;
using spindrift::requireMemory;

std::string refusal(const MemoryEstimate& e) {
    try {
        requireMemory(e, {"system/sampleDict", 12}, "particleSpacing", "use a larger spacing");
    } catch (const Error& x) {
        return x.what();
    }
    return "accepted";
}

TEST(MemoryBudget, TheMachineHasSomeMemoryFree) {
    // Between a megabyte and a petabyte: read from /proc/meminfo, not a default.
    EXPECT_GT(availableMemory(), 1e6);
    EXPECT_LT(availableMemory(), 1e15);
}

TEST(MemoryBudget, BytesAreSpeltInDecimalUnits) {
    EXPECT_EQ(formatBytes(512), "512 bytes");
    EXPECT_EQ(formatBytes(1.5e9), "1.5 GB");
    EXPECT_EQ(formatBytes(870e6), "870 MB");
    EXPECT_EQ(formatBytes(3.1e21), "3.1e+21 bytes");
}

TEST(MemoryBudget, AnEstimateThatFitsIsAccepted) {
    EXPECT_EQ(refusal({"fluid particles", 1000, 128e3}), "accepted");
}

TEST(MemoryBudget, AnEstimatePastTheFreeMemoryNamesFileKeyEstimateAndFreeMemory) {
    EXPECT_EQ(refusal({"fluid particles", 6.4e19, 8.2e21}),
              "system/sampleDict:12: particleSpacing: this needs about 6.4e+19 fluid particles "
              "(8.2e+21 bytes), more than the " +
                  formatBytes(availableMemory()) +
                  " of memory free on this machine: use a larger spacing");
}

TEST(MemoryBudget, CountsNoIndexHoldsAndNonFiniteEstimatesAreRefused) {
    EXPECT_NE(refusal({"cells", 1e19, 1.0}), "accepted");
    EXPECT_NE(refusal({"cells", 10, std::numeric_limits<double>::infinity()}), "accepted");
    EXPECT_NE(refusal({"cells", std::numeric_limits<double>::quiet_NaN(), 1.0}), "accepted");
}

TEST(MemoryBudget, TheEnvironmentCapsTheFreeMemory) {
    ::setenv("SPINDRIFT_MEMORY_LIMIT", "2M", 1);
    EXPECT_DOUBLE_EQ(availableMemory(), 2e6);
    EXPECT_NE(refusal({"fluid particles", 1e5, 12.8e6}).find("more than the 2 MB of memory free"),
              std::string::npos);
    ::unsetenv("SPINDRIFT_MEMORY_LIMIT");
}

TEST(EscapedExceptionDeathTest, ABadAllocInAParallelLoopIsOneErrorLine) {
    // OpenMP cannot carry an exception out of its loop: it used to end in "terminate called
    // after throwing an instance of 'std::bad_alloc'" and a core dump.
    EXPECT_EXIT(
        {
            spindrift::reportEscapedExceptions("sphTest");
            spindrift::parallelFor(0, 64, [](std::int64_t) { throw std::bad_alloc(); });
        },
        testing::ExitedWithCode(1), "^sphTest: error: out of memory \\(.* free now\\): ");
}

TEST(EscapedExceptionDeathTest, AnyExceptionLeavingAParallelLoopGivesItsMessage) {
    EXPECT_EXIT(
        {
            spindrift::reportEscapedExceptions("sphTest");
            spindrift::parallelFor(0, 64, [](std::int64_t) { throw Error("a.vdb: broken"); });
        },
        testing::ExitedWithCode(1), "^sphTest: error: a.vdb: broken\n$");
}

}  // namespace
