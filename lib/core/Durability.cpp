#include "core/Durability.h"

#include "core/Error.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <string>
#include <unistd.h>

namespace spindrift {

namespace fs = std::filesystem;

bool durableWrites() {
    static const bool on = [] {
        const char* v = std::getenv("SPINDRIFT_FSYNC");
        return v == nullptr || std::string(v) != "0";
    }();
    return on;
}

void syncPath(const fs::path& path) {
    if (!durableWrites()) {
        return;
    }
    // O_RDONLY serves files and folders alike; fsync needs no write access.
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        throw Error(path.string() + ": cannot open to flush it to disk: " + std::strerror(errno));
    }
    const int synced = ::fsync(fd);
    const int error = errno;
    ::close(fd);
    if (synced != 0) {
        throw Error(path.string() + ": cannot flush to disk: " + std::strerror(error));
    }
}

void syncTree(const fs::path& dir) {
    if (!durableWrites()) {
        return;
    }
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        std::error_code typeError;
        if (entry.is_symlink(typeError)) {
            continue;  // what a link points to was not written here
        }
        if (entry.is_directory(typeError)) {
            syncTree(entry.path());
        } else if (entry.is_regular_file(typeError)) {
            syncPath(entry.path());
        }
    }
    if (ec) {
        throw Error(dir.string() + ": cannot list to flush it to disk: " + ec.message());
    }
    syncPath(dir);
}

}  // namespace spindrift
