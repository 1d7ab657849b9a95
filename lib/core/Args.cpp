#include "core/Args.h"

#include "core/AtomicDirectory.h"
#include "core/EditDistance.h"
#include "core/MemoryBudget.h"
#include "core/Parallel.h"
#include "core/PrintableText.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <sstream>
#include <unistd.h>

namespace spindrift {

namespace {

// A word that starts with '-' and then a digit or '.' is a negative number, not an option.
bool isOptionWord(std::string_view w) {
    return w.size() > 1 && w[0] == '-' &&
           !(std::isdigit(static_cast<unsigned char>(w[1])) || w[1] == '.');
}

std::string shellQuote(const std::string& word) {
    const bool plain = !word.empty() && word.find_first_not_of(
                                            "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUV"
                                            "WXYZ0123456789-_./:=,+@%") == std::string::npos;
    if (plain) {
        return word;
    }
    std::string quoted = "'";
    for (char c : word) {
        quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    }
    return quoted + "'";
}

}  // namespace

Args::Args(int argc, const char* const argv[], std::string application, std::string description)
    : application_(std::move(application)), description_(std::move(description)) {
    for (int i = 0; i < argc; ++i) {
        words_.emplace_back(argv[i] ? argv[i] : "");
    }
    if (words_.empty()) {
        words_.push_back(application_);
    }
    addCommon();
}

Args::Args(std::vector<std::string> arguments, std::string application, std::string description)
    : application_(std::move(application)), description_(std::move(description)) {
    words_.push_back(application_);
    words_.insert(words_.end(), arguments.begin(), arguments.end());
    addCommon();
}

void Args::addCommon() {
    options_.push_back({"case", "DIR", "case directory (default: the current directory)", true});
    options_.push_back({"time", "RANGES",
                        "select times: 0.1, 0:1 (inclusive), 0.5: (from), :0.5 (up to), "
                        "comma-separated lists",
                        true});
    options_.push_back({"latestTime", "", "select the latest time", true});
    options_.push_back({"dict", "FILE", "read this dictionary instead of the case's own", true});
    options_.push_back({"threads", "N",
                        "worker threads, at most four per core (default: SPINDRIFT_THREADS, "
                        "OMP_NUM_THREADS or every core)",
                        true});
    options_.push_back({"noBanner", "", "do not print the banner", true});
    options_.push_back({"help", "", "print this help and exit", true});
}

void Args::addFlag(std::string name, std::string description) {
    options_.push_back({std::move(name), "", std::move(description), false});
}

void Args::addOption(std::string name, std::string valueName, std::string description) {
    options_.push_back({std::move(name), std::move(valueName), std::move(description), false});
}

void Args::addArgument(std::string name, std::string description, bool optional) {
    positionalSpec_.push_back({std::move(name), std::move(description), optional});
}

void Args::noTimeOptions() {
    std::erase_if(options_, [](const Option& o) {
        return o.common && (o.name == "time" || o.name == "latestTime");
    });
}

const Args::Option* Args::findOption(std::string_view name) const {
    for (const Option& o : options_) {
        if (o.name == name) {
            return &o;
        }
    }
    return nullptr;
}

void Args::fail(const std::string& message) const {
    throw Error(message + "; see '" + application_ + " -help'");
}

bool Args::parse(std::ostream& out) {
    given_.clear();
    positional_.clear();
    bool optionsEnded = false;
    for (std::size_t i = 1; i < words_.size(); ++i) {
        const std::string& w = words_[i];
        if (!optionsEnded && w == "--") {
            optionsEnded = true;
            continue;
        }
        if (optionsEnded || !isOptionWord(w)) {
            positional_.push_back(w);
            continue;
        }
        // `--name` is accepted as `-name`, the habit of most other tools.
        std::string name = w.substr(w.compare(0, 2, "--") == 0 ? 2 : 1);
        if (name == "h") {
            name = "help";
        }
        const Option* option = findOption(name);
        if (!option) {
            std::vector<std::string> names;
            for (const Option& o : options_) {
                names.push_back(o.name);
            }
            const std::string match = closestMatch(name, names);
            std::string message = "unknown option '" + w + "'";
            if (!match.empty()) {
                message += " (did you mean '-";
                message += match;
                message += "'?)";
            }
            fail(message);
        }
        Given g{option->name, {}};
        if (!option->valueName.empty()) {
            if (i + 1 >= words_.size()) {
                fail("option '-" + option->name + "' expects a value (" + option->valueName + ")");
            }
            g.value = words_[++i];
        }
        std::erase_if(given_, [&](const Given& x) { return x.name == g.name; });
        given_.push_back(std::move(g));
    }
    if (found("help")) {
        out << help();
        return false;
    }

    std::size_t required = 0;
    for (const Positional& p : positionalSpec_) {
        required += p.optional ? 0 : 1;
    }
    if (positional_.size() < required) {
        const Positional& missing = positionalSpec_[positional_.size()];
        fail("missing argument <" + missing.name + "> (" + missing.description + ")");
    }
    if (positional_.size() > positionalSpec_.size()) {
        fail("unexpected argument '" + positional_[positionalSpec_.size()] + "'");
    }

    if (found("threads")) {
        const int n = get<int>("threads");
        if (n < 1) {
            throw Error("-threads: expected a positive integer, found '" + get("threads") + "'");
        }
        if (n > maxThreadCount()) {
            throw Error("-threads: expected at most " + std::to_string(maxThreadCount()) +
                        " (four per hardware thread of this machine), found " + get("threads"));
        }
        setThreadCount(n);
    }
    if (found("case")) {
        std::error_code ec;
        if (!std::filesystem::is_directory(get("case"), ec)) {
            throw Error("-case: '" + get("case") + "' is not a directory");
        }
    }
    return true;
}

std::string Args::help() const {
    std::ostringstream s;
    s << "Usage: " << application_ << " [OPTIONS]";
    for (const Positional& p : positionalSpec_) {
        s << (p.optional ? " [<" : " <") << p.name << (p.optional ? ">]" : ">");
    }
    s << "\n\n" << description_ << "\n";

    auto column = [&](const std::string& left, const std::string& text) {
        std::string l = "  " + left;
        if (l.size() < 24) {
            l.resize(24, ' ');
        } else {
            l += "\n" + std::string(24, ' ');
        }
        s << l << text << "\n";
    };
    if (!positionalSpec_.empty()) {
        s << "\nArguments:\n";
        for (const Positional& p : positionalSpec_) {
            column("<" + p.name + ">", p.description + (p.optional ? " (optional)" : ""));
        }
    }
    for (bool common : {false, true}) {
        std::vector<const Option*> list;
        for (const Option& o : options_) {
            if (o.common == common) {
                list.push_back(&o);
            }
        }
        if (list.empty()) {
            continue;
        }
        s << (common ? "\nCommon options:\n" : "\nOptions:\n");
        for (const Option* o : list) {
            column("-" + o->name + (o->valueName.empty() ? "" : " <" + o->valueName + ">"),
                   o->description);
        }
    }
    return s.str();
}

std::string Args::commandLineString() const {
    std::string line;
    for (const std::string& w : words_) {
        if (!line.empty()) {
            line += ' ';
        }
        line += shellQuote(w);
    }
    return line;
}

bool Args::found(std::string_view name) const {
    return std::any_of(given_.begin(), given_.end(),
                       [&](const Given& g) { return g.name == name; });
}

const std::string& Args::get(std::string_view name) const {
    for (const Given& g : given_) {
        if (g.name == name) {
            return g.value;
        }
    }
    throw Error("option '-" + std::string(name) + "' was not given");
}

const std::string& Args::argument(std::size_t i) const {
    if (i >= positional_.size()) {
        const std::string name =
            i < positionalSpec_.size() ? "<" + positionalSpec_[i].name + ">" : std::to_string(i);
        throw Error("argument " + name + " was not given");
    }
    return positional_[i];
}

std::filesystem::path Args::casePath() const {
    return found("case") ? std::filesystem::path(get("case")) : std::filesystem::path(".");
}

std::filesystem::path Args::dictPath(std::string_view relative) const {
    if (!found("dict")) {
        return casePath() / relative;
    }
    std::filesystem::path p = get("dict");
    std::error_code ec;
    if (std::filesystem::is_directory(p, ec)) {
        p /= std::filesystem::path(relative).filename();
    }
    return p;
}

void reportError(std::string_view application, std::string_view message) {
    std::cout.flush();
    // A write that failed names the file it was writing, not the staging folder of it.
    std::cerr << printable(std::string(application) +
                           ": error: " + AtomicDirectory::spellTargets(message))
              << std::endl;
}

namespace {

std::string& failingApplication() {
    static std::string name = "spindrift";
    return name;
}

/// std::terminate's handler: an exception that left a parallel loop (OpenMP cannot carry it
/// to the thread that started the loop) or a noexcept function. One error line, as for
/// any other failure, instead of "terminate called" and an abort's core dump.
[[noreturn]] void reportEscapedException() {
    static std::atomic_flag reporting = ATOMIC_FLAG_INIT;
    if (reporting.test_and_set()) {
        for (;;) {
            pause();  // another thread is reporting, then ends the process
        }
    }
    std::string message = "an unexpected failure (std::terminate)";
    if (const std::exception_ptr e = std::current_exception()) {
        try {
            std::rethrow_exception(e);
        } catch (const std::bad_alloc&) {
            message = outOfMemoryMessage();
        } catch (const std::exception& x) {
            message = x.what();
        } catch (...) {
        }
    }
    reportError(failingApplication(), message);
    std::_Exit(1);
}

}  // namespace

std::string outOfMemoryMessage() {
    return "out of memory (" + formatBytes(availableMemory()) +
           " free now): the case needs more than this machine has";
}

void reportEscapedExceptions(std::string_view application) {
    failingApplication() = std::string(application);
    std::set_terminate(reportEscapedException);
}

}  // namespace spindrift
