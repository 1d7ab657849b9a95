#pragma once

#include "core/Error.h"

#include <charconv>
#include <filesystem>
#include <iostream>
#include <new>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace spindrift {

/// The command line of a Spindrift application, as OpenFOAM's `argList`: the options every
/// application shares, the flags, valued options and positional arguments it declares, and a
/// `-help` generated from those declarations.
///
/// Common options: `-case DIR` (default: the current directory), `-time RANGES` and
/// `-latestTime` (see TimeSelector; dropped by noTimeOptions()), `-dict FILE` (a dictionary
/// to use instead of the case's own), `-threads N` (calls setThreadCount), `-noBanner`,
/// `-help`. An unknown option is an error with a did-you-mean suggestion; so is a missing
/// value, a missing or extra positional argument, or a value of the wrong type.
///
/// ```cpp
/// int main(int argc, char* argv[]) {
///     Args args(argc, argv, "sphListTimes", "List the time folders of a case");
///     args.addFlag("rm", "remove the selected time folders");
///     args.addOption("view", "NAME", "render only this view");
///     args.addArgument("file", "the dictionary to print");
///     return runApplication(args, [&] {
///         Case run(args);
///         if (args.found("rm")) { ... }
///         std::string view = args.getOrDefault<std::string>("view", "main");
///         const std::string& file = args.argument(0);
///     });
/// }
/// ```
/// Option names are given without the dash. Declare everything, then parse() (which
/// runApplication calls); queries before parse() see nothing.
class Args {
public:
    Args(int argc, const char* const argv[], std::string application, std::string description);
    /// For tests: `argv[0]` is not included, the words are the arguments.
    Args(std::vector<std::string> arguments, std::string application, std::string description);

    /// A boolean option `-name`.
    void addFlag(std::string name, std::string description);
    /// An option `-name VALUE`; `valueName` is what -help shows (`DIR`, `N`, `RANGES`).
    void addOption(std::string name, std::string valueName, std::string description);
    /// The next positional argument, required unless `optional` (optional ones go last).
    void addArgument(std::string name, std::string description, bool optional = false);
    /// Removes `-time` and `-latestTime`, for applications that select no times.
    void noTimeOptions();
    /// Prints no banner: for tools whose output scripts parse (sphListTimes, as foamListTimes).
    void disableBanner() { bannerAllowed_ = false; }

    /// Parses the command line. Returns false when `-help` was given (the help is written
    /// to `out`); throws Error for a bad command line. `-threads` takes effect here.
    bool parse(std::ostream& out = std::cout);
    /// The generated help text.
    std::string help() const;

    const std::string& application() const { return application_; }
    const std::string& description() const { return description_; }
    /// The words of the command line as given, the executable first.
    const std::vector<std::string>& commandLine() const { return words_; }
    /// The command line quoted for a shell (the banner's `Exec` line).
    std::string commandLineString() const;

    /// Whether option `name` (declared, without the dash) was given.
    bool found(std::string_view name) const;
    /// The value of option `name`; throws Error when it was not given.
    const std::string& get(std::string_view name) const;
    /// The value of option `name` as T (int, long, double, float, std::string,
    /// std::filesystem::path); throws Error when absent or not a T.
    template <class T>
    T get(std::string_view name) const {
        std::string what = "-";
        what += name;
        return convert<T>(get(name), what);
    }
    /// get<T>(name) when given, else `fallback`.
    template <class T>
    T getOrDefault(std::string_view name, const T& fallback) const {
        return found(name) ? get<T>(name) : fallback;
    }

    /// Positional argument `i` (0-based); throws Error when there is none.
    const std::string& argument(std::size_t i) const;
    std::size_t argumentCount() const { return positional_.size(); }

    /// `-case`, or "." when not given.
    std::filesystem::path casePath() const;
    /// `-dict FILE` when given (relative to the current directory, as OpenFOAM's; a
    /// directory gets `relative`'s file name appended), else casePath() / `relative`.
    std::filesystem::path dictPath(std::string_view relative) const;
    /// Whether the banner should be printed (not with -noBanner or disableBanner()).
    bool banner() const { return bannerAllowed_ && !found("noBanner"); }

private:
    struct Option {
        std::string name;
        std::string valueName;  ///< empty for a flag
        std::string description;
        bool common = false;
    };
    struct Positional {
        std::string name;
        std::string description;
        bool optional = false;
    };
    struct Given {
        std::string name;
        std::string value;
    };

    void addCommon();
    const Option* findOption(std::string_view name) const;
    [[noreturn]] void fail(const std::string& message) const;

    template <class T>
    static T convert(const std::string& text, const std::string& what) {
        if constexpr (std::is_same_v<T, std::string>) {
            return text;
        } else if constexpr (std::is_same_v<T, std::filesystem::path>) {
            return std::filesystem::path(text);
        } else {
            static_assert(std::is_arithmetic_v<T>, "Args::get<T>: unsupported type");
            T value{};
            const char* first = text.data();
            const char* last = first + text.size();
            const auto [end, ec] = std::from_chars(first, last, value);
            if (text.empty() || ec != std::errc{} || end != last) {
                throw Error(what + ": expected " +
                            (std::is_integral_v<T> ? "an integer" : "a number") + ", found '" +
                            text + "'");
            }
            return value;
        }
    }

    std::string application_;
    std::string description_;
    std::vector<std::string> words_;
    std::vector<Option> options_;
    std::vector<Positional> positionalSpec_;
    std::vector<Given> given_;
    std::vector<std::string> positional_;
    bool bannerAllowed_ = true;
};

/// Writes `<application>: error: <message>` to stderr (after flushing stdout, so that the
/// error lands after the log lines before it), staging names spelt as their targets
/// (AtomicDirectory::spellTargets).
void reportError(std::string_view application, std::string_view message);

/// "out of memory (N GB free now): ...", the message of a std::bad_alloc.
std::string outOfMemoryMessage();

/// Makes std::terminate print `<application>: error: <what>` for the exception behind it
/// (one thrown inside a parallel loop, where it cannot be caught) and exit with status 1.
void reportEscapedExceptions(std::string_view application);

/// Runs an application: parses `args` (printing the help and returning 0 for `-help`),
/// calls `body()` (returning void or an exit status), and turns an Error or any other
/// exception into `<application>: error: <message>` on stderr and exit status 1.
template <class Body>
int runApplication(Args& args, Body&& body) {
    reportEscapedExceptions(args.application());
    try {
        if (!args.parse()) {
            return 0;
        }
        if constexpr (std::is_void_v<std::invoke_result_t<Body&>>) {
            body();
            return 0;
        } else {
            return static_cast<int>(body());
        }
    } catch (const Error& e) {
        reportError(args.application(), e.what());
    } catch (const std::bad_alloc&) {
        reportError(args.application(), outOfMemoryMessage());
    } catch (const std::exception& e) {
        reportError(args.application(), e.what());
    }
    return 1;
}

}  // namespace spindrift
