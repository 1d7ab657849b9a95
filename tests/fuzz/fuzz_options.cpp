// libFuzzer target for the command-line parser every application starts with: Args with
// the declarations real applications make (flags, valued options, positional arguments,
// typed getters, -threads, -time ranges through TimeSelector). The first byte picks one of
// those applications; the rest are its words, split at NUL bytes when there are any (argv
// as it is) and at blanks otherwise (the seeds are command lines as typed). Any input must
// give a parsed command line or a spindrift::Error, never a crash, a sanitizer report or a
// hang.
#include "core/Args.h"
#include "core/Error.h"
#include "core/TimeFolders.h"
#include "core/TimeSelector.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace {

using spindrift::Args;

std::vector<std::string> splitWords(std::string_view text) {
    const bool argv = text.find('\0') != std::string_view::npos;
    const std::string_view separators = argv ? std::string_view("\0", 1) : " \t\n";
    std::vector<std::string> words;
    std::size_t pos = 0;
    while (pos <= text.size()) {
        const std::size_t end = text.find_first_of(separators, pos);
        const std::string_view word =
            text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
        // argv may hold empty words; blanks only separate.
        if (argv || !word.empty()) {
            words.emplace_back(word);
        }
        if (end == std::string_view::npos) {
            break;
        }
        pos = end + 1;
    }
    return words;
}

[[noreturn]] void broken(const char* what) {
    std::fprintf(stderr, "fuzz_options: invariant broken: %s\n", what);
    std::abort();
}

// The declarations of the applications (applications/*/ and utilities/): one per profile.
void declare(Args& args, unsigned profile) {
    switch (profile % 4) {
        case 0:  // sphListTimes: flags and the time options
            args.disableBanner();
            args.addFlag("rm", "remove the selected time folders");
            args.addFlag("withZero", "include the 0 folder");
            args.addFlag("reverse", "list the latest time first");
            break;
        case 1:  // sphDictionary: a required file, no time options
            args.disableBanner();
            args.noTimeOptions();
            args.addArgument("file", "the dictionary file");
            args.addOption("entry", "KEY", "select this entry");
            args.addFlag("value", "with -entry: print only the value");
            args.addFlag("keywords", "print the keywords");
            args.addOption("set", "KEY=VALUE", "set an entry");
            args.addOption("remove", "KEY", "remove an entry");
            break;
        case 2:  // the surge-front utility: typed values
            args.addOption("direction", "VECTOR", "along which the front runs");
            args.addOption("origin", "POINT", "where the distance is 0");
            args.addOption("minNeighbours", "N", "neighbours of a front particle");
            args.addOption("radius", "SPACINGS", "search radius");
            args.addOption("set", "NAME", "the particle set");
            break;
        default:  // a tool with an optional argument and the rest of the typed getters
            args.addArgument("input", "the input");
            args.addArgument("offset", "a number", true);
            args.addOption("view", "NAMES", "render only these views");
            args.addOption("scale", "FACTOR", "scale factor");
            args.addOption("count", "N", "how many");
            args.addFlag("noZero", "leave out the 0 folder");
            break;
    }
}

// What the applications ask after parse(); each getter gives its value or an Error.
template <class F>
void ask(F&& f) {
    try {
        f();
    } catch (const spindrift::Error&) {
    }
}

void query(const Args& args) {
    (void)args.commandLineString();
    (void)args.banner();
    (void)args.casePath();
    (void)args.dictPath("system/controlDict");
    ask([&] { (void)args.getOrDefault<int>("minNeighbours", 4); });
    ask([&] { (void)args.getOrDefault<double>("radius", 2.0); });
    ask([&] { (void)args.getOrDefault<float>("scale", 1.0f); });
    ask([&] { (void)args.getOrDefault<long>("count", 1L); });
    ask([&] { (void)args.getOrDefault<std::string>("set", "fluid"); });
    ask([&] { (void)args.getOrDefault<std::filesystem::path>("entry", "a/b"); });
    ask([&] { (void)args.get<int>("threads"); });
    ask([&] { (void)args.get("view"); });
    // Each given argument reads back; the one past the end is an Error.
    for (std::size_t i = 0; i <= args.argumentCount(); ++i) {
        try {
            (void)args.argument(i);
            if (i == args.argumentCount()) {
                broken("argument() past the end returned a value");
            }
        } catch (const spindrift::Error&) {
            if (i < args.argumentCount()) {
                broken("argument() threw for a given argument");
            }
        }
    }
    ask([&] {
        const spindrift::TimeSelector select = spindrift::TimeSelector::fromArgs(args);
        const std::vector<spindrift::Instant> times = {
            {0, "0"}, {0.1, "0.1"}, {0.5, "0.5"}, {1, "1"}, {1e-7, "1e-07"}};
        const std::vector<spindrift::Instant> chosen = select(times);
        if (chosen.size() > times.size()) {
            broken("TimeSelector selected more times than there are");
        }
        (void)select.unmatched(times);
    });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) {
        return 0;
    }
    const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
    Args args(splitWords(text), "sphFuzz", "fuzz target");
    declare(args, data[0]);
    try {
        std::ostringstream help;
        if (!args.parse(help)) {
            if (help.str().empty()) {
                broken("-help printed nothing");
            }
            return 0;
        }
    } catch (const spindrift::Error&) {
        return 0;
    }
    query(args);
    return 0;
}
