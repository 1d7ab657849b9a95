#include "core/PrintableText.h"

#include <gtest/gtest.h>

using spindrift::printable;

TEST(PrintableText, ControlCharactersAreSpeltAsEscapes) {
    EXPECT_EQ(printable("key\x1b[2Jname"), "key\\x1b[2Jname");
    EXPECT_EQ(printable(std::string_view("a\0b", 3)), "a\\x00b");
    EXPECT_EQ(printable("bell\a del\x7f cr\r"), "bell\\x07 del\\x7f cr\\x0d");
}

TEST(PrintableText, TabNewlineAndUtf8PassUnchanged) {
    EXPECT_EQ(printable("line one\n\tline two"), "line one\n\tline two");
    EXPECT_EQ(printable("Eis\xc3\xa4 \xe2\x82\xac \xf0\x9f\x8c\x8a"),
              "Eis\xc3\xa4 \xe2\x82\xac \xf0\x9f\x8c\x8a");
}

TEST(PrintableText, BytesThatAreNotUtf8AreEscaped) {
    EXPECT_EQ(printable("\x9b"
                        "31m"),
              "\\x9b31m");  // the 8-bit CSI, alone
    EXPECT_EQ(printable("\xc2\x9b"
                        "31m"),
              "\\xc2\\x9b31m");                               // U+009B, a C1 control
    EXPECT_EQ(printable("\xc0\xaf"), "\\xc0\\xaf");           // overlong '/'
    EXPECT_EQ(printable("\xed\xa0\x80"), "\\xed\\xa0\\x80");  // a surrogate
    EXPECT_EQ(printable("\xe2\x82"), "\\xe2\\x82");           // cut short
    EXPECT_EQ(printable("\xff"), "\\xff");
}
