#include "core/TimeName.h"

#include <gtest/gtest.h>

#include <cmath>

namespace spindrift {
namespace {

// Spellings as OpenFOAM writes its time folders (Time::timeName with the stream's
// floatfield and precision), e.g. the 1e-05 and 0.333333 of its own tutorials.
TEST(TimeName, GeneralFollowsOpenFoamSpelling) {
    const TimeName general;
    EXPECT_EQ(general(0.0), "0");
    EXPECT_EQ(general(0.04), "0.04");
    EXPECT_EQ(general(0.5), "0.5");
    EXPECT_EQ(general(12.5), "12.5");
    EXPECT_EQ(general(100.0), "100");
    EXPECT_EQ(general(1.0 / 3.0), "0.333333");
    EXPECT_EQ(general(1e-5), "1e-05");
    EXPECT_EQ(general(1234567.0), "1.23457e+06");
    // Accumulated round-off below the 6th digit disappears from the name.
    EXPECT_EQ(general(0.1 + 0.2), "0.3");
    EXPECT_EQ(TimeName(TimeFormat::general, 10)(0.1 + 0.2), "0.3");
    EXPECT_EQ(TimeName(TimeFormat::general, 17)(0.1 + 0.2), "0.30000000000000004");
}

TEST(TimeName, FixedAndScientific) {
    EXPECT_EQ(TimeName(TimeFormat::fixed, 3)(0.04), "0.040");
    EXPECT_EQ(TimeName(TimeFormat::fixed, 6)(2.0), "2.000000");
    EXPECT_EQ(TimeName(TimeFormat::scientific, 2)(0.04), "4.00e-02");
    EXPECT_EQ(TimeName(TimeFormat::scientific, 3)(1500.0), "1.500e+03");
}

TEST(TimeName, NegativeZeroIsZero) {
    EXPECT_EQ(TimeName()(-0.0), "0");
}

TEST(TimeName, RejectsBadPrecision) {
    EXPECT_THROW(TimeName(TimeFormat::general, 0), Error);
    EXPECT_THROW(TimeName(TimeFormat::general, TimeName::maxPrecision + 1), Error);
}

TEST(TimeName, ParseAcceptsOnlyWholeFiniteNumbers) {
    EXPECT_EQ(TimeName::parse("0"), 0.0);
    EXPECT_EQ(TimeName::parse("0.04"), 0.04);
    EXPECT_EQ(TimeName::parse("1e-05"), 1e-5);
    EXPECT_EQ(TimeName::parse("+1"), 1.0);
    EXPECT_EQ(TimeName::parse("-1"), -1.0);
    for (const char* name : {"", "constant", "system", "VTK", "0.orig", ".0.1.tmp-12-0", "1e999",
                             "nan", "inf", "0x10", " 1", "1 ", "1.5.2"}) {
        EXPECT_FALSE(TimeName::parse(name).has_value()) << name;
    }
}

TEST(TimeName, NamesReadBackWithinHalfTheLastDigit) {
    // %g with p digits rounds to half a unit of the p-th significant digit: a relative
    // error of at most 0.5 * 10^(1-p).
    for (int p : {3, 6, 9}) {
        const TimeName names(TimeFormat::general, p);
        for (double t = 1e-4; t < 1e4; t *= 1.37) {
            const double back = *TimeName::parse(names(t));
            EXPECT_LE(std::abs(back - t), 0.5 * std::pow(10.0, 1 - p) * t) << names(t);
        }
    }
}

}  // namespace
}  // namespace spindrift
