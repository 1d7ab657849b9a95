#include "core/Base64.h"

#include "core/Error.h"

#include <gtest/gtest.h>

#include <random>

namespace spindrift {
namespace {

std::string encode(std::string_view s) {
    std::string out;
    appendBase64(out, s.data(), s.size());
    return out;
}

// RFC 4648 section 10's test vectors: every padding case.
TEST(Base64, EncodesTheRfcVectors) {
    EXPECT_EQ(encode(""), "");
    EXPECT_EQ(encode("f"), "Zg==");
    EXPECT_EQ(encode("fo"), "Zm8=");
    EXPECT_EQ(encode("foo"), "Zm9v");
    EXPECT_EQ(encode("foob"), "Zm9vYg==");
    EXPECT_EQ(encode("fooba"), "Zm9vYmE=");
    EXPECT_EQ(encode("foobar"), "Zm9vYmFy");
}

TEST(Base64, AppendsAfterWhatIsThere) {
    std::string out = "_";
    appendBase64(out, "foo", 3);
    appendBase64(out, "f", 1);
    EXPECT_EQ(out, "_Zm9vZg==");
}

TEST(Base64, RoundTripsEveryByteValueAndLength) {
    std::mt19937 rng(14);
    for (std::size_t n = 0; n < 70; ++n) {
        std::string bytes(n, '\0');
        for (char& c : bytes) {
            c = static_cast<char>(rng() & 255);
        }
        const std::string text = encode(bytes);
        EXPECT_EQ(text.size(), (n + 2) / 3 * 4);
        EXPECT_EQ(decodeBase64(text), bytes) << n;
    }
}

TEST(Base64, RefusesWhatIsNotBase64) {
    EXPECT_THROW(decodeBase64("Zm9"), Error);
    EXPECT_THROW(decodeBase64("Zm9*"), Error);
    EXPECT_THROW(decodeBase64("Z=9v"), Error);
    EXPECT_THROW(decodeBase64("Zg==Zm9v"), Error);
}

}  // namespace
}  // namespace spindrift
