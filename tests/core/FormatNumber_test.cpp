#include "core/FormatNumber.h"

#include <gtest/gtest.h>

namespace spindrift {
namespace {

TEST(FormatNumber, SpellsANumberAndAVectorAsMessagesShowThem) {
    EXPECT_EQ(formatNumber("%.3g", 0.0004), "0.0004");
    // %g as iostreams print a double by default (the sampler's messages were written so).
    EXPECT_EQ(formatVector("%g", Vec3d(0, 1.5, -2)), "(0 1.5 -2)");
    EXPECT_EQ(formatVector("%.2f", Vec3d(0.125, 1e-7, 3)), "(0.12 0.00 3.00)");
}

}  // namespace
}  // namespace spindrift
