#include "core/AtomicDirectory.h"

#include "core/Durability.h"
#include "core/Error.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <regex>
#include <signal.h>
#include <string>
#include <unistd.h>

namespace spindrift {

namespace fs = std::filesystem;

namespace {

std::atomic<unsigned> counter{0};

fs::path parentOf(const fs::path& p) {
    return p.parent_path().empty() ? fs::path(".") : p.parent_path();
}

std::string temporaryName(const fs::path& target, const char* tag) {
    std::string name = ".";
    name += target.filename().string();
    name += '.';
    name += tag;
    name += '-';
    name += std::to_string(getpid());
    name += '-';
    name += std::to_string(counter.fetch_add(1));
    return name;
}

// The pid in a staging name `.NAME.tmp-PID-N` or `.NAME.old-PID-N`; 0 for any other name.
long stagingOwner(const std::string& name) {
    if (name.empty() || name[0] != '.') {
        return 0;
    }
    for (const char* tag : {".tmp-", ".old-"}) {
        const std::size_t at = name.rfind(tag);
        if (at == std::string::npos || at == 0) {
            continue;
        }
        const std::string_view owner = std::string_view(name).substr(at + 5);  // PID-N
        const std::size_t dash = owner.find('-');
        const auto digits = [](std::string_view text) {
            return !text.empty() && std::all_of(text.begin(), text.end(), [](unsigned char c) {
                return std::isdigit(c) != 0;
            });
        };
        if (dash != std::string::npos && digits(owner.substr(0, dash)) &&
            digits(owner.substr(dash + 1))) {
            return std::strtol(name.c_str() + at + 5, nullptr, 10);
        }
    }
    return 0;
}

// Removes the staging names in `dir` that begin with `prefix` and were left by processes of
// this host that are gone. The pid test cannot see other hosts' processes, so on a shared
// file system it may only remove temporaries of pids that are not running here; that is
// why the name says whose it is.
void removeStale(const fs::path& dir, const std::string& prefix) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        const long pid = stagingOwner(name);
        if (pid <= 0 || pid == getpid() || name.compare(0, prefix.size(), prefix) != 0) {
            continue;
        }
        if (kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
            std::error_code ignored;
            fs::remove_all(entry.path(), ignored);
        }
    }
}

std::string errnoText() {
    return std::strerror(errno);
}

}  // namespace

AtomicDirectory::AtomicDirectory(fs::path target, Parent mode) : target_(std::move(target)) {
    if (target_.filename().empty()) {
        target_ = target_.parent_path();
    }
    std::error_code ec;
    const fs::path parent = target_.parent_path();
    if (!parent.empty() && mode == Parent::create) {
        fs::create_directories(parent, ec);
        if (ec) {
            throw Error(parent.string() + ": cannot create directory: " + ec.message());
        }
    } else if (!parent.empty() && !fs::is_directory(parent, ec)) {
        throw Error(parent.string() + ": no such folder (removed meanwhile?)");
    }
    std::string prefix = ".";  // built by appending: GCC 12 warns falsely of "." + s + "."
    prefix += target_.filename().string();
    prefix += '.';
    removeStale(parentOf(target_), prefix);
    temporary_ = parentOf(target_) / temporaryName(target_, "tmp");
    if (!fs::create_directory(temporary_, ec) || ec) {
        throw Error(temporary_.string() +
                    ": cannot create directory: " + (ec ? ec.message() : "it already exists"));
    }
}

AtomicDirectory::AtomicDirectory(AtomicDirectory&& other) noexcept
    : target_(std::move(other.target_))
    , temporary_(std::move(other.temporary_))
    , committed_(other.committed_)
    , flushed_(other.flushed_) {
    other.committed_ = true;  // the moved-from object must not remove anything
}

AtomicDirectory::~AtomicDirectory() {
    if (!committed_) {
        std::error_code ignored;
        fs::remove_all(temporary_, ignored);
    }
}

void AtomicDirectory::flushToDisk() {
    if (!flushed_) {
        syncTree(temporary_);
        flushed_ = true;
    }
}

bool AtomicDirectory::commitIfAbsent() {
    if (committed_) {
        return true;
    }
    flushToDisk();
    // RENAME_NOREPLACE fails with EEXIST instead of clobbering a target made meanwhile.
    if (renameat2(AT_FDCWD, temporary_.c_str(), AT_FDCWD, target_.c_str(), RENAME_NOREPLACE) == 0) {
        committed_ = true;
        syncPath(parentOf(target_));
        return true;
    }
    if (errno == EEXIST) {
        return false;
    }
    if (errno != EINVAL && errno != ENOSYS) {
        throw Error(target_.string() +
                    ": cannot rename the written folder into place: " + errnoText());
    }
    // A file system without RENAME_NOREPLACE: plain rename(2) of a directory still refuses
    // a non-empty target, and an empty one holds nothing to lose.
    std::error_code ec;
    if (fs::exists(target_, ec)) {
        return false;
    }
    if (std::rename(temporary_.c_str(), target_.c_str()) != 0) {
        throw Error(target_.string() +
                    ": cannot rename the written folder into place: " + errnoText());
    }
    committed_ = true;
    syncPath(parentOf(target_));
    return true;
}

void AtomicDirectory::commit() {
    if (committed_ || commitIfAbsent()) {
        return;
    }
    // The target exists: swap the two in one step, then delete the old one, which now has
    // the temporary's name.
    if (renameat2(AT_FDCWD, temporary_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) == 0) {
        committed_ = true;
        syncPath(parentOf(target_));
        std::error_code ignored;
        fs::remove_all(temporary_, ignored);
        return;
    }
    if (errno != EINVAL && errno != ENOSYS) {
        throw Error(target_.string() + ": cannot replace the folder: " + errnoText());
    }
    // No RENAME_EXCHANGE here: move the old folder aside, then the new one in. A crash in
    // between leaves the complete old folder under a hidden name, never a partial one.
    const fs::path old = target_.parent_path() / temporaryName(target_, "old");
    if (std::rename(target_.c_str(), old.c_str()) != 0 ||
        std::rename(temporary_.c_str(), target_.c_str()) != 0) {
        throw Error(target_.string() + ": cannot replace the folder: " + errnoText());
    }
    committed_ = true;
    syncPath(parentOf(target_));
    std::error_code ignored;
    fs::remove_all(old, ignored);
}

std::string AtomicDirectory::spellTargets(std::string_view text) {
    // A path component `.NAME.tmp-PID-N` (after the start, a '/', a space or a quote).
    static const std::regex staged(R"((^|[/\s'"(])\.([^/\s'"]+?)\.tmp-[0-9]+-[0-9]+)");
    return std::regex_replace(std::string(text), staged, "$1$2");
}

bool AtomicDirectory::isTemporaryName(const std::string& name) {
    return !name.empty() && name[0] == '.' &&
           (name.find(".tmp-") != std::string::npos || name.find(".old-") != std::string::npos);
}

void removeStaleTemporaries(const fs::path& dir) {
    removeStale(dir, ".");
}

bool removeDirectoryAtomically(const fs::path& given) {
    const fs::path dir = given.filename().empty() ? given.parent_path() : given;
    std::error_code ec;
    if (!fs::exists(dir, ec)) {
        return false;
    }
    const fs::path hidden = dir.parent_path() / temporaryName(dir, "old");
    if (std::rename(dir.c_str(), hidden.c_str()) != 0) {
        throw Error(dir.string() + ": cannot remove: " + errnoText());
    }
    // A reader that resolved a path under `dir` just before the rename may still add an
    // entry while remove_all walks the folder (ENOTEMPTY); a later pass finds it.
    for (int pass = 0; pass < 5; ++pass) {
        ec.clear();
        fs::remove_all(hidden, ec);
        if (!ec) {
            break;
        }
    }
    if (ec) {
        throw Error(dir.string() + ": removed from view, but deleting " + hidden.string() +
                    " failed: " + ec.message());
    }
    return true;
}

}  // namespace spindrift
