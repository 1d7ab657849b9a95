#include "core/Args.h"

#include "core/Parallel.h"

#include <gtest/gtest.h>

#include <sstream>

namespace spindrift {
namespace {

std::string parseError(Args& args) {
    try {
        std::ostringstream out;
        args.parse(out);
    } catch (const Error& e) {
        return e.what();
    }
    return "no error";
}

TEST(Args, DeclaredOptionsFlagsAndArguments) {
    Args args({"-rm", "-view", "front", "file.txt", "-latestTime", "-5"}, "app", "A test app");
    args.addFlag("rm", "remove");
    args.addOption("view", "NAME", "the view");
    args.addArgument("file", "the input");
    args.addArgument("offset", "a number", true);
    ASSERT_TRUE(args.parse());
    EXPECT_TRUE(args.found("rm"));
    EXPECT_TRUE(args.found("latestTime"));
    EXPECT_FALSE(args.found("time"));
    EXPECT_EQ(args.get("view"), "front");
    EXPECT_EQ(args.argumentCount(), 2u);
    EXPECT_EQ(args.argument(0), "file.txt");
    EXPECT_EQ(args.argument(1), "-5");  // a negative number is not an option
    EXPECT_EQ(args.getOrDefault<std::string>("missing", "x"), "x");
    EXPECT_EQ(args.casePath(), ".");
}

TEST(Args, TypedValues) {
    Args args({"-n", "12", "-h2", "0.25", "-bad", "1.5x"}, "app", "test");
    args.addOption("n", "N", "count");
    args.addOption("h2", "H", "spacing");
    args.addOption("bad", "X", "not a number");
    ASSERT_TRUE(args.parse());
    EXPECT_EQ(args.get<int>("n"), 12);
    EXPECT_DOUBLE_EQ(args.get<double>("h2"), 0.25);
    EXPECT_EQ(args.getOrDefault<int>("threads", 3), 3);
    try {
        args.get<double>("bad");
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "-bad: expected a number, found '1.5x'");
    }
    EXPECT_THROW(args.get<int>("h2"), Error);
}

TEST(Args, UnknownOptionSuggestsTheClosest) {
    Args args({"-tme", "0.1"}, "sphListTimes", "test");
    EXPECT_EQ(parseError(args),
              "unknown option '-tme' (did you mean '-time'?); see 'sphListTimes -help'");
    Args far({"-zzzzzz"}, "app", "test");
    EXPECT_EQ(parseError(far), "unknown option '-zzzzzz'; see 'app -help'");
}

TEST(Args, BadCommandLines) {
    Args noValue({"-case"}, "app", "test");
    EXPECT_EQ(parseError(noValue), "option '-case' expects a value (DIR); see 'app -help'");
    Args missing({}, "app", "test");
    missing.addArgument("file", "the dictionary");
    EXPECT_EQ(parseError(missing), "missing argument <file> (the dictionary); see 'app -help'");
    Args extra({"a", "b"}, "app", "test");
    extra.addArgument("file", "the dictionary");
    EXPECT_EQ(parseError(extra), "unexpected argument 'b'; see 'app -help'");
    Args threads({"-threads", "0"}, "app", "test");
    EXPECT_EQ(parseError(threads), "-threads: expected a positive integer, found '0'");
    // Tens of thousands of threads crashed the applications (issue 16).
    Args many({"-threads", "100000"}, "app", "test");
    EXPECT_EQ(parseError(many), "-threads: expected at most " + std::to_string(maxThreadCount()) +
                                    " (four per hardware thread of this machine), found 100000");
    EXPECT_GE(maxThreadCount(), 4);
    Args caseDir({"-case", "/nonexistent/case"}, "app", "test");
    EXPECT_EQ(parseError(caseDir), "-case: '/nonexistent/case' is not a directory");
}

TEST(Args, NoTimeOptionsRemovesThem) {
    Args args({"-time", "0"}, "sphDictionary", "test");
    args.noTimeOptions();
    EXPECT_EQ(parseError(args), "unknown option '-time'; see 'sphDictionary -help'");
}

TEST(Args, HelpListsEveryDeclaredOption) {
    Args args({"-help"}, "sphToVTK", "Write VTK files of the particle sets");
    args.addFlag("noZero", "exclude the 0 folder");
    args.addOption("fields", "LIST", "only these fields");
    args.addArgument("file", "an input");
    std::ostringstream out;
    EXPECT_FALSE(args.parse(out));
    const std::string help = out.str();
    EXPECT_NE(help.find("Usage: sphToVTK [OPTIONS] <file>"), std::string::npos) << help;
    EXPECT_NE(help.find("Write VTK files of the particle sets"), std::string::npos);
    for (const char* line :
         {"-noZero", "exclude the 0 folder", "-fields <LIST>", "only these fields", "-case <DIR>",
          "-time <RANGES>", "-latestTime", "-dict <FILE>", "-threads <N>", "-help", "<file>"}) {
        EXPECT_NE(help.find(line), std::string::npos) << line << "\n" << help;
    }
    // The app's own options come before the common ones.
    EXPECT_LT(help.find("-noZero"), help.find("Common options:"));
}

TEST(Args, ThreadsSetsTheThreadCount) {
    const int before = threadCount();
    Args args({"-threads", "1"}, "app", "test");
    ASSERT_TRUE(args.parse());
    EXPECT_EQ(threadCount(), 1);
    setThreadCount(before);
}

TEST(Args, DictPath) {
    Args plain({"-case", "/tmp"}, "app", "test");
    ASSERT_TRUE(plain.parse());
    EXPECT_EQ(plain.dictPath("system/sampleDict"), "/tmp/system/sampleDict");
    Args file({"-dict", "other/mySampleDict"}, "app", "test");
    ASSERT_TRUE(file.parse());
    EXPECT_EQ(file.dictPath("system/sampleDict"), "other/mySampleDict");
    Args dir({"-dict", "/tmp"}, "app", "test");
    ASSERT_TRUE(dir.parse());
    EXPECT_EQ(dir.dictPath("system/sampleDict"), "/tmp/sampleDict");
}

TEST(Args, DoubleDashEndsOptions) {
    Args args({"--", "-notAnOption"}, "app", "test");
    args.addArgument("word", "anything");
    ASSERT_TRUE(args.parse());
    EXPECT_EQ(args.argument(0), "-notAnOption");
}

TEST(Args, CommandLineStringQuotes) {
    Args args({"-case", "my case", "-time", "0:1"}, "app", "test");
    EXPECT_EQ(args.commandLineString(), "app -case 'my case' -time 0:1");
}

TEST(Args, RunApplicationReportsErrors) {
    Args args({}, "sphTest", "test");
    testing::internal::CaptureStderr();
    const int status = runApplication(args, [] { throw Error("case/system/x:3: key: broken"); });
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(status, 1);
    EXPECT_EQ(err, "sphTest: error: case/system/x:3: key: broken\n");

    Args bad({"-nope"}, "sphTest", "test");
    testing::internal::CaptureStderr();
    EXPECT_EQ(runApplication(bad, [] { return 0; }), 1);
    EXPECT_EQ(testing::internal::GetCapturedStderr(),
              "sphTest: error: unknown option '-nope'; see 'sphTest -help'\n");

    Args ok({}, "sphTest", "test");
    EXPECT_EQ(runApplication(ok, [] { return 3; }), 3);
    Args help({"-help"}, "sphTest", "test");
    bool ran = false;
    testing::internal::CaptureStdout();
    EXPECT_EQ(runApplication(help, [&] { ran = true; }), 0);
    testing::internal::GetCapturedStdout();
    EXPECT_FALSE(ran);
}

}  // namespace
}  // namespace spindrift
