#include "core/CaseLock.h"

#include "core/Error.h"
#include "core/Log.h"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <sstream>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace spindrift {

namespace fs = std::filesystem;

namespace {

// What a lock file says of its holder; empty fields when it says nothing (a holder between
// creating the file and writing its record, or a file of another program).
struct Holder {
    std::string application, pid, host, since;
};

Holder readHolder(int fd) {
    std::string text;
    char buffer[512];
    for (off_t at = 0;;) {
        const ssize_t n = ::pread(fd, buffer, sizeof buffer, at);
        if (n <= 0 || text.size() > 4096) {
            break;
        }
        text.append(buffer, static_cast<std::size_t>(n));
        at += n;
    }
    Holder h;
    std::istringstream lines(text);
    for (std::string key, value; lines >> key >> value;) {
        if (!value.empty() && value.back() == ';') {
            value.pop_back();
        }
        if (key == "application") {
            h.application = value;
        } else if (key == "pid") {
            h.pid = value;
        } else if (key == "host") {
            h.host = value;
        } else if (key == "since") {
            h.since = value;
        }
    }
    return h;
}

std::string thisHost() {
    char name[256] = {};
    if (::gethostname(name, sizeof name - 1) != 0) {
        return "localhost";
    }
    return name;
}

std::string now() {
    const std::time_t t = std::time(nullptr);
    std::tm local{};
    ::localtime_r(&t, &local);
    char text[64];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S%z", &local);
    return text;
}

bool processRuns(const std::string& pid) {
    const long value = std::strtol(pid.c_str(), nullptr, 10);
    return value > 0 && (::kill(static_cast<pid_t>(value), 0) == 0 || errno == EPERM);
}

// Whether `fd` is still the file at `path`: a holder that leaves removes the file before it
// lets the lock go, so a newcomer that locked the removed file must open the path again.
bool isFileAt(int fd, const fs::path& path) {
    struct stat opened {};
    struct stat named {};
    return ::fstat(fd, &opened) == 0 && ::stat(path.c_str(), &named) == 0 &&
           opened.st_dev == named.st_dev && opened.st_ino == named.st_ino;
}

std::string describe(const Holder& h, const std::string& application) {
    if (h.pid.empty()) {
        return "another " + application + " that is starting";
    }
    return (h.application.empty() ? application : h.application) + " pid " + h.pid + " on host " +
           h.host + " since " + h.since;
}

}  // namespace

CaseLock::CaseLock(const fs::path& caseRoot,
                   const std::string& application,
                   Log* log,
                   const std::string& holder)
    : file_(caseRoot / ("." + application + ".lock")) {
    const std::string host = thisHost();
    for (int attempt = 0; fd_ < 0; ++attempt) {
        const int fd = ::open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        if (fd < 0) {
            throw Error(file_.string() + ": cannot create the case lock: " + std::strerror(errno));
        }
        const bool locked = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
        const bool held = !locked && errno == EWOULDBLOCK;
        if (locked && !isFileAt(fd, file_) && attempt < 100) {
            ::close(fd);
            continue;
        }
        const Holder h = readHolder(fd);
        const bool otherHost = !h.pid.empty() && h.host != host;
        if (held || otherHost || (!locked && processRuns(h.pid))) {
            ::close(fd);
            std::error_code ec;
            const fs::path named = caseRoot == "." ? fs::current_path(ec) : caseRoot;
            throw Error(named.string() + ": locked by " + describe(h, application) + " (remove " +
                        file_.string() + " if that process is gone)");
        }
        if (!h.pid.empty() && log) {
            log->warning(file_.string(), ": taking over the stale lock of ",
                         describe(h, application), " (that process is gone)");
        }
        std::ostringstream record;
        record << "application " << (holder.empty() ? application : holder) << ";\npid         "
               << ::getpid() << ";\nhost        " << host << ";\nsince       " << now() << ";\n";
        const std::string text = record.str();
        if (::ftruncate(fd, 0) != 0 ||
            ::pwrite(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) {
            const int error = errno;
            ::close(fd);
            throw Error(file_.string() + ": cannot write the case lock: " + std::strerror(error));
        }
        fd_ = fd;
    }
}

CaseLock::~CaseLock() {
    // Removed while still held, so that no newcomer takes the removed file for the lock.
    ::unlink(file_.c_str());
    ::close(fd_);
}

}  // namespace spindrift
