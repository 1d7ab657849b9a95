#include "core/FieldIO.h"

#include "common/TestDir.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>

namespace spindrift {
namespace {

namespace fs = std::filesystem;

template <class T>
std::vector<T> randomValues(std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1e3, 1e3);
    std::vector<T> v(n);
    for (T& x : v) {
        x = static_cast<T>(u(rng));
    }
    return v;
}

std::string fileText(const fs::path& p) {
    return readFileBytes(p);
}

TEST(FieldIO, BinaryRoundTripIsExact) {
    test::TestDir dir;
    const auto xyzf = randomValues<float>(3 * 1000, 1);
    const auto xyzd = randomValues<double>(3 * 1000, 2);
    const auto sf = randomValues<float>(1000, 3);
    const auto sd = randomValues<double>(1000, 4);
    std::vector<std::int32_t> ids(1000);
    for (std::size_t i = 0; i < ids.size(); ++i) {
        ids[i] = static_cast<std::int32_t>(i * 7919 % 100003) - 5000;
    }
    const FieldWriteOptions binary{FieldFormat::binary, 6, "0.1/fluid"};
    writeField(dir / "Uf", Field::vectors("Uf", xyzf), binary);
    writeField(dir / "Ud", Field::vectors("Ud", xyzd), binary);
    writeField(dir / "rhof", Field::scalars("rhof", sf), binary);
    writeField(dir / "rhod", Field::scalars("rhod", sd), binary);
    writeField(dir / "id", Field::labels("id", ids), binary);

    EXPECT_EQ(readField(dir / "Uf").values<float>(), xyzf);
    EXPECT_EQ(readField(dir / "Ud").values<double>(), xyzd);
    EXPECT_EQ(readField(dir / "rhof").values<float>(), sf);
    EXPECT_EQ(readField(dir / "rhod").values<double>(), sd);
    EXPECT_EQ(readLabelField(dir / "id"), ids);
    EXPECT_FALSE(readField(dir / "Uf").isDouble());
    EXPECT_TRUE(readField(dir / "Ud").isDouble());
    EXPECT_EQ(readField(dir / "Ud").name(), "Ud");
    EXPECT_EQ(readField(dir / "Ud").size(), 1000u);

    // The binary body is exactly N, '(', the raw values, ')' after the header.
    const std::string text = fileText(dir / "Uf");
    EXPECT_NE(text.find("    format      binary;\n"), std::string::npos);
    EXPECT_NE(text.find("    arch        \"LSB;label=32;scalar=32\";\n"), std::string::npos);
    EXPECT_NE(text.find("    class       vectorField;\n"), std::string::npos);
    EXPECT_NE(text.find("    location    \"0.1/fluid\";\n"), std::string::npos);
    EXPECT_NE(text.find("    object      Uf;\n"), std::string::npos);
    const std::size_t open = text.find("}\n\n1000\n(");
    ASSERT_NE(open, std::string::npos);
    EXPECT_EQ(text.size(), open + std::strlen("}\n\n1000\n(") + 12000 + 2);
    EXPECT_NE(fileText(dir / "Ud").find("scalar=64"), std::string::npos);
}

TEST(FieldIO, AsciiRoundTrip) {
    test::TestDir dir;
    const auto xyzf = randomValues<float>(3 * 200, 5);
    const auto sd = randomValues<double>(200, 6);
    // 9 significant digits reproduce every float and 17 every double exactly.
    writeField(dir / "U", Field::vectors("U", xyzf), {FieldFormat::ascii, 9, ""});
    writeField(dir / "p", Field::scalars("p", sd), {FieldFormat::ascii, 17, ""});
    EXPECT_EQ(readField(dir / "U").values<float>(), xyzf);
    EXPECT_EQ(readField(dir / "p").values<double>(), sd);

    // writePrecision 6 rounds to half a unit in the 6th digit: relative error <= 5e-6.
    writeField(dir / "p6", Field::scalars("p6", sd), {FieldFormat::ascii, 6, ""});
    const auto back = readField(dir / "p6").values<double>();
    ASSERT_EQ(back.size(), sd.size());
    for (std::size_t i = 0; i < sd.size(); ++i) {
        EXPECT_LE(std::abs(back[i] - sd[i]), 5e-6 * std::abs(sd[i])) << i;
    }

    // Vectors are `(x y z)`, one per line.
    writeField(dir / "V", Field::vectors("V", std::vector<float>{1, 2.5f, -3, 0, 0, 1e-7f}),
               {FieldFormat::ascii, 6, ""});
    const std::string text = fileText(dir / "V");
    EXPECT_NE(text.find("}\n\n2\n(\n(1 2.5 -3)\n(0 0 1e-07)\n)\n"), std::string::npos) << text;
    writeField(dir / "id", Field::labels("id", {4, -2, 2147483647}), {FieldFormat::ascii, 6, ""});
    EXPECT_NE(fileText(dir / "id").find("3\n(\n4\n-2\n2147483647\n)\n"), std::string::npos);
    EXPECT_EQ(readLabelField(dir / "id"), (std::vector<Index>{4, -2, 2147483647}));
}

TEST(FieldIO, AsciiKeepsSpecialValues) {
    // A blown-up run may write these; the reader must take back what the writer wrote.
    test::TestDir dir;
    const float inf = std::numeric_limits<float>::infinity();
    const std::vector<float> f{std::numeric_limits<float>::denorm_min(),
                               std::numeric_limits<float>::max(),
                               -std::numeric_limits<float>::min(),
                               inf,
                               -inf,
                               std::numeric_limits<float>::quiet_NaN()};
    writeField(dir / "f", Field::scalars("f", f), {FieldFormat::ascii, 9, ""});
    const std::vector<float> back = readField(dir / "f").values<float>();
    ASSERT_EQ(back.size(), f.size());
    for (std::size_t i = 0; i + 1 < f.size(); ++i) {
        EXPECT_EQ(back[i], f[i]) << i;
    }
    EXPECT_TRUE(std::isnan(back.back()));
    const std::vector<double> d{std::numeric_limits<double>::denorm_min(), -0.0, 1e308};
    writeField(dir / "d", Field::scalars("d", d), {FieldFormat::ascii, 17, ""});
    EXPECT_EQ(readField(dir / "d").values<double>(), d);
}

TEST(FieldIO, ReadsEitherPrecisionIntoTheRequestedOne) {
    test::TestDir dir;
    const auto d = randomValues<double>(300, 7);
    writeField(dir / "Ud", Field::vectors("Ud", d));
    const std::vector<Eigen::Vector3f> asFloat = readVectorField<float>(dir / "Ud");
    ASSERT_EQ(asFloat.size(), 100u);
    for (std::size_t i = 0; i < 100; ++i) {
        for (int c = 0; c < 3; ++c) {
            EXPECT_EQ(asFloat[i][c], static_cast<float>(d[3 * i + c]));
        }
    }
    const auto f = randomValues<float>(50, 8);
    writeField(dir / "rho", Field::scalars("rho", f));
    const std::vector<double> asDouble = readScalarField<double>(dir / "rho");
    EXPECT_EQ(asDouble, std::vector<double>(f.begin(), f.end()));
    const std::vector<Vec3> asReal = readVectorField<Real>(dir / "Ud");
    EXPECT_EQ(asReal.size(), 100u);
}

TEST(FieldIO, TypedReadersCheckTheClass) {
    test::TestDir dir;
    writeField(dir / "U", Field::vectors("U", std::vector<float>{1, 2, 3}));
    try {
        readScalarField<float>(dir / "U");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), (dir / "U").string() +
                                             ":6: FoamFile/class: expected scalarField, found "
                                             "'vectorField'");
    }
    EXPECT_THROW(readLabelField(dir / "U"), Error);
}

TEST(FieldIO, ReadsOpenFoamWrittenAsciiWithBannerAndComments) {
    // As OpenFOAM writes a field: a banner comment, the header, a separator comment, and
    // here also a uniform list and comments inside the body.
    const std::string text =
        "/*--------------------------------*- C++ -*----------------------------------*\\\n"
        "  =========                 |\n"
        "\\*---------------------------------------------------------------------------*/\n"
        "FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       vectorField;\n"
        "    location    \"0/fluid\";\n    object      U;\n}\n"
        "// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //\n\n"
        "3\n(\n(0 0 -9.81) // first\n( +1.5 2e-3\t3 )\n/* a\ncomment */ (4 5 6)\n)\n\n"
        "// ************************************************************************* //\n";
    const Field u = parseField(text, "U");
    EXPECT_EQ(u.values<double>(), (std::vector<double>{0, 0, -9.81, 1.5, 2e-3, 3, 4, 5, 6}));
    // No arch in an ascii file: read as double, so nothing is lost.
    EXPECT_TRUE(u.isDouble());

    const std::string uniform =
        "FoamFile { format ascii; class scalarField; object phase; }\n4{0.5}\n";
    EXPECT_EQ(parseField(uniform, "phase").values<float>(), (std::vector<float>(4, 0.5f)));
    const std::string uncounted =
        "FoamFile { format ascii; class labelField; object id; }\n(7 8 9)\n";
    EXPECT_EQ(parseField(uncounted, "id").values<Index>(), (std::vector<Index>{7, 8, 9}));
    const std::string empty = "FoamFile { format ascii; class vectorField; object U; }\n0()\n";
    EXPECT_EQ(parseField(empty, "U").size(), 0u);
}

TEST(FieldIO, ReadsHandMadeBinaryInBothByteOrdersAndLabelSizes) {
    // Built byte by byte here, independently of writeField.
    auto head = [](const char* cls, const char* arch) {
        return std::string("FoamFile\n{\n    format binary;\n    class ") + cls + ";\n    arch \"" +
               arch + "\";\n    object x;\n}\n";
    };
    std::string lsb = head("scalarField", "LSB;label=32;scalar=64") + "2\n(";
    for (double v : {1.25, -2.5}) {
        lsb.append(reinterpret_cast<const char*>(&v), 8);
    }
    lsb += ")\n";
    EXPECT_EQ(parseField(lsb, "x").values<double>(), (std::vector<double>{1.25, -2.5}));

    std::string msb = head("vectorField", "MSB;label=32;scalar=32") + "1\n(";
    for (float v : {1.0f, 2.0f, -3.0f}) {
        unsigned char b[4];
        std::memcpy(b, &v, 4);
        msb += static_cast<char>(b[3]);
        msb += static_cast<char>(b[2]);
        msb += static_cast<char>(b[1]);
        msb += static_cast<char>(b[0]);
    }
    msb += ")";
    EXPECT_EQ(parseField(msb, "x").values<float>(), (std::vector<float>{1, 2, -3}));

    std::string wide = head("labelField", "LSB;label=64;scalar=64") + "2\n(";
    for (std::int64_t v : {std::int64_t{5}, std::int64_t{-6}}) {
        wide.append(reinterpret_cast<const char*>(&v), 8);
    }
    wide += ")";
    EXPECT_EQ(parseField(wide, "x").values<Index>(), (std::vector<Index>{5, -6}));

    std::string tooWide = head("labelField", "LSB;label=64;scalar=64") + "1\n(";
    const std::int64_t big = std::int64_t{1} << 40;
    tooWide.append(reinterpret_cast<const char*>(&big), 8);
    tooWide += ")";
    try {
        parseField(tooWide, "x");
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "x:9: x: label 1099511627776 (value 1) does not fit in 32 bits");
    }
}

// The malformed-file corpus in tests/data/fields/: each file and the message it must give.
struct Malformed {
    const char* file;
    const char* message;  ///< after "<path>:"
};

class FieldCorpus : public testing::TestWithParam<Malformed> {};

TEST_P(FieldCorpus, GivesItsMessage) {
    const std::string path = std::string(SPINDRIFT_TEST_DATA) + "/fields/" + GetParam().file;
    try {
        readField(path);
        FAIL() << "no error for " << path;
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), path + ":" + GetParam().message);
    }
}

INSTANTIATE_TEST_SUITE_P(
    Messages,
    FieldCorpus,
    testing::Values(
        Malformed{"badClass",
                  "5: FoamFile/class: expected scalarField, vectorField or labelField, found "
                  "'volScalarField'"},
        Malformed{"missingClass",
                  "2: FoamFile/class: missing; expected scalarField, vectorField or labelField"},
        Malformed{"badFormat", "4: FoamFile/format: expected ascii or binary, found 'bin'"},
        Malformed{"missingFormat", "2: FoamFile/format: missing; expected ascii or binary"},
        Malformed{"binaryNoArch",
                  "2: FoamFile/arch: missing; a binary field needs its byte order and sizes, "
                  "e.g. arch \"LSB;label=32;scalar=32\";"},
        Malformed{"badArch",
                  "5: FoamFile/arch: expected LSB or MSB, label=32|64 and scalar=32|64 "
                  "separated by ';', found 'scalar=16' in \"LSB;label=32;scalar=16\""},
        Malformed{"countTooLarge",
                  "10: rho: count 1000000 needs at least 2000000 bytes of ascii data, but only "
                  "9 are left in the file (truncated, or a wrong count)"},
        Malformed{"hostileBinaryCount",
                  "11: U: count 2000000000 needs 24000000000 bytes of binary data and a ')', "
                  "but only 26 bytes are left in the file (truncated, or a wrong count or "
                  "arch)"},
        Malformed{"countOverflow",
                  "9: rho: count 99999999999999999999 is out of range (at most 2147483647 "
                  "particles)"},
        Malformed{"shortList", "14: rho: the list ends after 3 of its 5 values"},
        Malformed{"longList",
                  "13: rho: expected ')' closing the list of 2 values (more values than the "
                  "count?), found '3'"},
        Malformed{"badNumber", "12: rho: expected a number for value 2 of 3, found '1.5x'"},
        Malformed{"badVector",
                  "12: U: expected a number for a component of vector 2 of 2, found ')'"},
        Malformed{"vectorMissingParen", "11: U: expected '(' starting vector 1 of 2, found '1'"},
        Malformed{"truncatedBinary",
                  "11: U: count 10 needs 120 bytes of binary data and a ')', but only 60 bytes "
                  "are left in the file (truncated, or a wrong count or arch)"},
        Malformed{"wrongArch",
                  "11: U: expected ')' after the 24 bytes of binary data of the list that "
                  "starts here, found byte 0x00 (a wrong count or arch?)"},
        Malformed{"trailingGarbage", "14: rho: unexpected 'junk' after the end of the list"},
        // Positions reach Embree, OpenVDB and the grids: non-finite or absurd ones are
        // refused where every application reads them (issue 16: an inf aborted sphRender).
        Malformed{"positionsInf",
                  " particle 1: position component y = inf: expected a finite coordinate of "
                  "at most 1e+09 m in magnitude"},
        Malformed{"positionsHuge",
                  " particle 2: position component x = 1e+30: expected a finite coordinate of "
                  "at most 1e+09 m in magnitude"},
        Malformed{"positionsNaN",
                  " particle 1: position component z = nan: expected a finite coordinate of "
                  "at most 1e+09 m in magnitude"},
        Malformed{"unterminatedComment", "12: rho: unterminated /* comment"},
        Malformed{"labelTooBig", "11: id: value 1 of 2 is out of range for a 32-bit label"},
        Malformed{"labelFloat", "11: id: expected an integer for value 1 of 2, found '1.5'"},
        Malformed{"uncountedNoClose", "9: rho: the list '(' has no closing ')'"},
        Malformed{"uniformBinary",
                  "10: rho: uniform lists 'N{...}' are not read in binary fields; write the N "
                  "values"},
        Malformed{"emptyBody",
                  "9: rho: expected the element count N or '(' starting the list, found the "
                  "end of the file"},
        Malformed{"badCountWord",
                  "9: rho: expected the element count N or '(' starting the list, found "
                  "'three'"},
        Malformed{"uniformTooLarge",
                  "9: rho: uniform list count 1000000000 exceeds the limit of 33554432 "
                  "particles"}),
    [](const testing::TestParamInfo<Malformed>& p) { return std::string(p.param.file); });

TEST(FieldIO, NoHeaderIsAnError) {
    const std::string path = std::string(SPINDRIFT_TEST_DATA) + "/fields/noHeader";
    try {
        readField(path);
        FAIL();
    } catch (const Error& e) {
        // The header parser's own wording; the message must still start at the file.
        EXPECT_EQ(std::string(e.what()).rfind(path + ":", 0), 0u) << e.what();
    }
}

TEST(FieldIO, MissingFileNamesIt) {
    try {
        readField("/nonexistent/U");
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "/nonexistent/U: cannot open: No such file or directory");
    }
}

TEST(FieldIO, FieldChecksItsShape) {
    EXPECT_THROW(Field::vectors("U", std::vector<float>{1, 2}), Error);
    EXPECT_THROW(Field("id", FieldType::label, std::vector<float>{1}), Error);
    EXPECT_THROW(Field("rho", FieldType::scalar, std::vector<std::int32_t>{1}), Error);
    const Field id = Field::labels("id", {1, 2});
    EXPECT_THROW(id.values<float>(), Error);
    EXPECT_THROW(id.asVectors<float>(), Error);
}

}  // namespace
}  // namespace spindrift
