#include "core/Dictionary.h"

#include "common/TestDir.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

namespace spindrift {
namespace {

/// Runs `f`, expects an Error, and returns its message (empty and a failure if none).
template <class F>
std::string errorOf(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    ADD_FAILURE() << "no Error thrown";
    return {};
}

void writeFile(const std::filesystem::path& p, const std::string& text) {
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p) << text;
}

TEST(Dictionary, ReadsHeaderCommentsAndNestedEntries) {
    const Dictionary d = Dictionary::parse(R"X(
/*--------------------------------*- C++ -*----------------------------------*\
  a banner comment
\*---------------------------------------------------------------------------*/
FoamFile
{
    version     2.0;
    format      ascii;
    class       dictionary;
    object      controlDict;
}
// line comment
application     sphSolve;   // trailing comment
startTime       0;
endTime         1.5;
writeFormat     "binary";
pressureSolver
{
    type dfsph; /* inline */ maxIterations 100;
    inner { deep true; }
}
)X",
                                           "system/controlDict");
    ASSERT_NE(d.header(), nullptr);
    EXPECT_EQ(d.header()->get<std::string>("class"), "dictionary");
    EXPECT_EQ(d.keys(), (std::vector<std::string>{"application", "startTime", "endTime",
                                                  "writeFormat", "pressureSolver"}));
    EXPECT_EQ(d.get<std::string>("application"), "sphSolve");
    EXPECT_EQ(d.get<int>("startTime"), 0);
    EXPECT_EQ(d.get<double>("endTime"), 1.5);
    EXPECT_EQ(d.get<std::string>("writeFormat"), "binary");
    EXPECT_TRUE(d.isDict("pressureSolver"));
    const Dictionary& ps = d.subDict("pressureSolver");
    EXPECT_EQ(ps.scope(), "pressureSolver");
    EXPECT_EQ(ps.location().line, 18);
    EXPECT_EQ(ps.get<std::string>("type"), "dfsph");
    EXPECT_EQ(ps.get<int>("maxIterations"), 100);
    EXPECT_TRUE(d.get<bool>("pressureSolver/inner/deep"));
    EXPECT_EQ(d.subDict("pressureSolver/inner").scope(), "pressureSolver/inner");
    EXPECT_EQ(d.location("endTime").line, 15);
    EXPECT_EQ(d.location("endTime").file, "system/controlDict");
}

TEST(Dictionary, TypedValues) {
    const Dictionary d = Dictionary::parse(R"X(
b1 on; b2 off; b3 yes; b4 no; b5 true; b6 false; b7 none;
i -42; big 9000000000; whole 10.0;
x 1e-05; f 0.1;
s "a string with spaces"; w word;
g (0 0 -9.81);
gf (1.5 2.5 -3.5);
t (1 2 3 4 5 6 7 8 9);
l (1 2.5 -3);
counted 3(4 5 6);
uniform 4{0.5};
empty ();
emptyCounted 0();
ints (1 -2 3);
words (water air "oil phase");
points ((0 0 0) (1 0 0) (0 1 0));
countedPoints 2((1 1 1) (2 2 2));
uniformPoints 2{(1 2 3)};
)X");
    EXPECT_TRUE(d.get<bool>("b1"));
    EXPECT_FALSE(d.get<bool>("b2"));
    EXPECT_TRUE(d.get<bool>("b3"));
    EXPECT_FALSE(d.get<bool>("b4"));
    EXPECT_TRUE(d.get<bool>("b5"));
    EXPECT_FALSE(d.get<bool>("b6"));
    EXPECT_FALSE(d.get<bool>("b7"));
    EXPECT_EQ(d.get<int>("i"), -42);
    EXPECT_EQ(d.get<std::int64_t>("big"), 9000000000LL);
    EXPECT_EQ(d.get<int>("whole"), 10);
    EXPECT_EQ(d.get<double>("x"), 1e-05);
    EXPECT_EQ(d.get<float>("f"), 0.1f);
    EXPECT_EQ(d.get<std::string>("s"), "a string with spaces");
    EXPECT_EQ(d.get<std::string>("w"), "word");
    EXPECT_EQ(d.get<Vec3d>("g"), Vec3d(0, 0, -9.81));
    EXPECT_EQ(d.get<Vec3f>("gf"), Vec3f(1.5f, 2.5f, -3.5f));
    const Eigen::Matrix3d t = d.get<Eigen::Matrix3d>("t");
    EXPECT_EQ(t(0, 1), 2);  // row-major: xy is the second number
    EXPECT_EQ(t(2, 0), 7);
    EXPECT_EQ(d.get<std::vector<double>>("l"), (std::vector<double>{1, 2.5, -3}));
    EXPECT_EQ(d.get<std::vector<double>>("counted"), (std::vector<double>{4, 5, 6}));
    EXPECT_EQ(d.get<std::vector<double>>("uniform"), (std::vector<double>(4, 0.5)));
    EXPECT_TRUE(d.get<std::vector<double>>("empty").empty());
    EXPECT_TRUE(d.get<std::vector<int>>("emptyCounted").empty());
    EXPECT_EQ(d.get<std::vector<int>>("ints"), (std::vector<int>{1, -2, 3}));
    EXPECT_EQ(d.get<std::vector<std::string>>("words"),
              (std::vector<std::string>{"water", "air", "oil phase"}));
    const auto points = d.get<std::vector<Vec3d>>("points");
    ASSERT_EQ(points.size(), 3u);
    EXPECT_EQ(points[1], Vec3d(1, 0, 0));
    EXPECT_EQ(d.get<std::vector<Vec3f>>("countedPoints")[1], Vec3f(2, 2, 2));
    EXPECT_EQ(d.get<std::vector<Vec3d>>("uniformPoints"),
              (std::vector<Vec3d>{Vec3d(1, 2, 3), Vec3d(1, 2, 3)}));
}

TEST(Dictionary, DimensionSetsAsInConstantG) {
    const Dictionary g = Dictionary::parse(R"X(
dimensions      [0 1 -2 0 0 0 0];
value           (0 -9.81 0);
nu              nu [0 2 -1 0 0 0 0] 1e-06;
rho             [1 -3 0 0 0 0 0] 1000;
)X",
                                           "constant/g");
    EXPECT_EQ(g.get<Vec3d>("value"), Vec3d(0, -9.81, 0));
    EXPECT_EQ(g.get<double>("nu"), 1e-06);
    EXPECT_EQ(g.get<double>("rho"), 1000);
    const auto& dims = g.tokens("dimensions");
    ASSERT_EQ(dims.size(), 9u);
    EXPECT_TRUE(dims.front().isPunctuation('['));
    EXPECT_EQ(dims[3].number, -2);
}

TEST(Dictionary, WordsKeepBalancedParenthesesAsOpenFoamDoes) {
    const Dictionary d =
        Dictionary::parse("div(phi,U) Gauss linear;\nfile constant/geometry/tank.obj;");
    EXPECT_TRUE(d.found("div(phi,U)"));
    EXPECT_EQ(d.tokens("div(phi,U)").size(), 2u);
    EXPECT_EQ(d.get<std::string>("file"), "constant/geometry/tank.obj");
}

TEST(Dictionary, RepeatedKeysReplaceAndDictionariesMerge) {
    const Dictionary d = Dictionary::parse("a 1; s { x 1; y 2; } a 2; s { y 3; z 4; }");
    EXPECT_EQ(d.keys(), (std::vector<std::string>{"a", "s"}));
    EXPECT_EQ(d.get<int>("a"), 2);
    EXPECT_EQ(d.subDict("s").keys(), (std::vector<std::string>{"x", "y", "z"}));
    EXPECT_EQ(d.get<int>("s/y"), 3);
}

TEST(Dictionary, MacrosPlainScopedTopAndParent) {
    const Dictionary d = Dictionary::parse(R"X(
rho 1000;
solver { tolerance 1e-6; kernel { h 0.025; } }
a $rho;
b ${solver.tolerance};
c $solver.kernel.h;
d $solver/kernel/h;
list ($rho $rho 1);
inner
{
    rho 2;
    local $rho;
    top $:rho;
    parent $..rho;
    deep { up $..rho; top2 $:solver.kernel.h; }
}
)X");
    EXPECT_EQ(d.get<double>("a"), 1000);
    EXPECT_EQ(d.get<double>("b"), 1e-6);
    EXPECT_EQ(d.get<double>("c"), 0.025);
    EXPECT_EQ(d.get<double>("d"), 0.025);
    EXPECT_EQ(d.get<std::vector<double>>("list"), (std::vector<double>{1000, 1000, 1}));
    EXPECT_EQ(d.get<double>("inner/local"), 2);
    EXPECT_EQ(d.get<double>("inner/top"), 1000);
    EXPECT_EQ(d.get<double>("inner/parent"), 1000);
    EXPECT_EQ(d.get<double>("inner/deep/up"), 2);
    EXPECT_EQ(d.get<double>("inner/deep/top2"), 0.025);
}

TEST(Dictionary, SubDictionaryCopyWithOverride) {
    const Dictionary d = Dictionary::parse(R"X(
solver { type PCG; iterations 4; tolerance 1e-6; }
final { $solver; iterations 8; }
same $solver;
)X");
    const Dictionary& f = d.subDict("final");
    EXPECT_EQ(f.keys(), (std::vector<std::string>{"type", "iterations", "tolerance"}));
    EXPECT_EQ(f.get<int>("iterations"), 8);
    EXPECT_EQ(f.get<std::string>("type"), "PCG");
    EXPECT_EQ(d.subDict("same").scope(), "same");
    EXPECT_EQ(d.get<int>("same/iterations"), 4);
}

TEST(Dictionary, EvalArithmetic) {
    const Dictionary d = Dictionary::parse(R"X(
h 0.02;
n 3;
a #eval "1 + 2 * 3";
b #eval{ 2 ^ 3 ^ 2 };
c #eval{ -2^2 };
d #eval "sqrt(16) + pow(2, 10) - cos(0)";
e #eval{ sin(pi/2) * $h / (1 + 1) };
f #eval{ $n * ${h} };
g #eval "(1 + 2) * (3 - 5) / 4";
lst (#eval{2*3} 1);
)X");
    EXPECT_EQ(d.get<double>("a"), 7);
    EXPECT_EQ(d.get<double>("b"), 512);  // right-associative: 2^(3^2)
    EXPECT_EQ(d.get<double>("c"), -4);   // power binds tighter than unary minus
    EXPECT_EQ(d.get<double>("d"), 4 + 1024 - 1);
    // sin(pi/2) is 1 to the last bit in IEEE double, so this is exact.
    EXPECT_EQ(d.get<double>("e"), 0.01);
    EXPECT_DOUBLE_EQ(d.get<double>("f"), 0.06);
    EXPECT_EQ(d.get<double>("g"), -1.5);
    EXPECT_EQ(d.get<std::vector<double>>("lst"), (std::vector<double>{6, 1}));
}

TEST(Dictionary, IncludeRelativeToTheIncludingFile) {
    test::TestDir dir;
    writeFile(dir / "case/system/common/solverSettings", "tolerance 1e-7;\nmaxIter 20;\n");
    writeFile(dir / "case/system/common/more", "#include \"solverSettings\"\nextra 1;\n");
    writeFile(
        dir / "case/system/sphSolution",
        "pressureSolver { #include \"common/more\" maxIter 30; }\nafter $pressureSolver.extra;\n");
    const Dictionary d = Dictionary::read(dir / "case/system/sphSolution");
    EXPECT_EQ(d.get<double>("pressureSolver/tolerance"), 1e-7);
    EXPECT_EQ(d.get<int>("pressureSolver/maxIter"), 30);
    EXPECT_EQ(d.get<int>("after"), 1);
    EXPECT_NE(d.location("pressureSolver/tolerance").file.find("solverSettings"),
              std::string::npos);
    EXPECT_EQ(d.location("pressureSolver/tolerance").line, 1);
}

TEST(Dictionary, IncludeEtcSearchesSpindriftEtcFirst) {
    test::TestDir dir;
    writeFile(dir / "etc/caseDicts/defaults", "fromEtc yes;\n");
    ::setenv("SPINDRIFT_ETC", (dir.path() / "etc").c_str(), 1);
    const Dictionary d = Dictionary::parse("#includeEtc \"caseDicts/defaults\"\n");
    ::unsetenv("SPINDRIFT_ETC");
    EXPECT_TRUE(d.get<bool>("fromEtc"));
}

TEST(Dictionary, IncludeIfPresentAndRemove) {
    const Dictionary d = Dictionary::parse(
        "#includeIfPresent \"/nonexistent/file\"\na 1; b 2; c 3;\n#remove (a c)\n");
    EXPECT_EQ(d.keys(), (std::vector<std::string>{"b"}));
}

TEST(Dictionary, GetOrDefaultAndCheck) {
    const Dictionary d = Dictionary::parse("cfl 0.4; bad -1; s { n 3; }");
    EXPECT_EQ(d.getOrDefault<int>("maxIterations", 100), 100);
    EXPECT_EQ(d.getOrDefault<double>("cfl", 1.0), 0.4);
    EXPECT_EQ(d.getOrDefault<int>("s/n", 1), 3);
    EXPECT_EQ(d.getOrDefault<int>("s/m", 7), 7);
    EXPECT_EQ(d.defaultsUsed(), (std::vector<std::string>{"maxIterations 100", "s/m 7"}));
    const auto positive = [](double x) { return x > 0; };
    EXPECT_EQ(d.getCheck<double>("cfl", positive, "a positive number"), 0.4);
    EXPECT_EQ(errorOf([&] { d.getCheck<double>("bad", positive, "a positive number"); }),
              "<string>:1: bad: expected a positive number, found number -1");
}

TEST(Dictionary, ReportUnusedWithDidYouMean) {
    const Dictionary d = Dictionary::parse(R"X(
pressureSolver
{
    dfsph
    {
        maxIter 10;
        tolerance 0.1;
    }
}
)X",
                                           "damBreak/system/sphSolution");
    const Dictionary& s = d.subDict("pressureSolver/dfsph");
    EXPECT_EQ(s.getOrDefault<int>("maxIterations", 100), 100);
    EXPECT_EQ(s.get<double>("tolerance"), 0.1);
    EXPECT_EQ(d.unusedKeys(), (std::vector<std::string>{"pressureSolver/dfsph/maxIter"}));
    EXPECT_EQ(errorOf([&] { d.reportUnused(); }),
              "damBreak/system/sphSolution:6: 'maxIter' is not a key of pressureSolver/dfsph "
              "(did you mean 'maxIterations'?)");
    s.markUsed("maxIter");
    EXPECT_NO_THROW(d.reportUnused());
}

TEST(Dictionary, ReportUnusedSeesUnopenedDictionariesAndIgnoresFoamFile) {
    const Dictionary d = Dictionary::parse(
        "FoamFile { version 2.0; format ascii; class dictionary; object x; }\nused 1;\nkernl { h "
        "1; }\n");
    EXPECT_EQ(d.get<int>("used"), 1);
    EXPECT_FALSE(d.found("kernel"));
    EXPECT_EQ(errorOf([&] { d.reportUnused(); }),
              "<string>:3: 'kernl' is not a key of the top level (did you mean 'kernel'?)");
}

TEST(Dictionary, BuildSetRemoveAndPaths) {
    Dictionary d;
    d.set("endTime", 2.5);
    d.set("application", std::string("sphSolve"));
    d.set("title", std::string("a dam break"));
    d.set("pressureSolver/type", std::string("dfsph"));
    d.set("pressureSolver/maxIterations", 100);
    d.set("g", Vec3d(0, 0, -9.81));
    d.set("on", true);
    d.set("phases", std::vector<std::string>{"water", "air"});
    d.subDictOrAdd("a/b/c").set("x", 1.0f);
    EXPECT_EQ(d.keys(), (std::vector<std::string>{"endTime", "application", "title",
                                                  "pressureSolver", "g", "on", "phases", "a"}));
    EXPECT_EQ(d.tokens("application")[0].kind, Token::Kind::Word);
    EXPECT_EQ(d.tokens("title")[0].kind, Token::Kind::String);
    EXPECT_EQ(d.get<int>("pressureSolver/maxIterations"), 100);
    EXPECT_EQ(d.subDict("a/b/c").scope(), "a/b/c");
    d.set("endTime", 3.0);
    EXPECT_EQ(d.keys().front(), "endTime");
    EXPECT_EQ(d.get<double>("endTime"), 3.0);
    d.remove("pressureSolver/type");
    EXPECT_FALSE(d.found("pressureSolver/type"));
    EXPECT_TRUE(d.found("pressureSolver/maxIterations"));
    d.remove("a");
    EXPECT_FALSE(d.found("a"));
    d.setFromText("pressureSolver/omega", "#eval{ ${pressureSolver/maxIterations} / 200 }");
    EXPECT_EQ(d.get<double>("pressureSolver/omega"), 0.5);
    d.setFromText("box", "{ min (0 0 0); max (1 1 1); }");
    EXPECT_EQ(d.get<Vec3d>("box/max"), Vec3d(1, 1, 1));
}

TEST(Dictionary, DictListReadsListsOfDictionaries) {
    const Dictionary d =
        Dictionary::parse("regions ( { name water; rho 1000; } { name air; rho 1.2; } );\n");
    const std::vector<Dictionary> r = d.dictList("regions");
    ASSERT_EQ(r.size(), 2u);
    EXPECT_EQ(r[1].get<std::string>("name"), "air");
    EXPECT_EQ(r[1].get<double>("rho"), 1.2);
    EXPECT_EQ(r[0].scope(), "regions/0");
}

TEST(Dictionary, ParseFoamHeaderFindsTheBody) {
    const std::string text =
        "/* banner */\nFoamFile\n{\n    format binary;\n    class vectorField;\n    arch "
        "\"LSB;label=32;scalar=64\";\n}\n// * * * //\n\n3\n(\x01\x02\x03)";
    const FoamHeader h = parseFoamHeader(text, "0/fluid/U");
    EXPECT_EQ(h.dict.get<std::string>("format"), "binary");
    EXPECT_EQ(h.dict.get<std::string>("arch"), "LSB;label=32;scalar=64");
    EXPECT_EQ(text.substr(h.bodyOffset, 3), "3\n(");
    EXPECT_EQ(h.bodyLine, 10);
    EXPECT_EQ(errorOf([] { parseFoamHeader("3 (1 2 3)", "f"); }),
              "f:1: expected a FoamFile header, found number 3");
}

TEST(Dictionary, RawModeKeepsDirectivesAndMacros) {
    const std::string text = "#include \"settings\"\na $b;\nc { $d; e 1; }\nf #eval{ 1 + 2 };\n";
    const Dictionary d = Dictionary::parse(text, "<string>", ReadOptions{false});
    EXPECT_EQ(d.keys(), (std::vector<std::string>{"a", "c", "f"}));
    EXPECT_EQ(d.tokens("a")[0].text, "$b");
    const Dictionary again = Dictionary::parse(d.str(), "<string>", ReadOptions{false});
    EXPECT_EQ(again, d);
    EXPECT_NE(d.str().find("#include \"settings\""), std::string::npos);
    EXPECT_NE(d.str().find("$d;"), std::string::npos);
}

}  // namespace
}  // namespace spindrift

namespace spindrift {
namespace {

enum class Colour { red, green, blue };

TEST(Dictionary, GetChoiceMapsWordsToValuesAndNamesTheValidOnes) {
    const Dictionary d = Dictionary::parse("a green;\nb gren;\nc 3;", "choices");
    const auto choices = {std::pair{"red", Colour::red}, std::pair{"green", Colour::green},
                          std::pair{"blue", Colour::blue}};
    EXPECT_EQ(d.getChoice<Colour>("a", choices), Colour::green);
    EXPECT_EQ(d.getChoiceOrDefault<Colour>("missing", Colour::blue, choices), Colour::blue);
    EXPECT_EQ(d.defaultsUsed(), std::vector<std::string>{"missing blue"});
    try {
        d.getChoice<Colour>("b", choices);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(),
                     "choices:2: b: unknown 'gren'; valid: blue, green, red (did you mean "
                     "'green'?)");
    }
    EXPECT_THROW(d.getChoice<Colour>("c", choices), Error);
    EXPECT_THROW(d.getChoice<Colour>("missing", choices), Error);
}

}  // namespace
}  // namespace spindrift
