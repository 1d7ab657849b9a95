#include "core/AtomicFile.h"

#include "core/AtomicDirectory.h"
#include "core/Durability.h"
#include "core/Error.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <unistd.h>

namespace spindrift {

namespace fs = std::filesystem;

namespace {

std::atomic<unsigned> counter{0};

// The missing folder of `parent` that is a staging folder of AtomicDirectory, if any. Only
// AtomicDirectory makes those; one that is missing was removed with what it stood in (a time
// that sphSolve's purgeWrite deleted under sphSurface), and making it again would bring
// that time back holding this file alone.
fs::path missingStagingFolder(const fs::path& parent) {
    std::error_code ec;
    for (fs::path p = parent; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
        if (AtomicDirectory::isTemporaryName(p.filename().string())) {
            return p;
        }
        if (p == p.parent_path()) {
            break;
        }
    }
    return {};
}

}  // namespace

AtomicFile::AtomicFile(fs::path target, Folder folder) : target_(std::move(target)) {
    const fs::path parent = target_.parent_path();
    if (folder == Folder::create && !parent.empty()) {
        if (const fs::path gone = missingStagingFolder(parent); !gone.empty()) {
            throw Error(gone.string() + ": no such folder (removed meanwhile?)");
        }
        std::error_code ec;
        fs::create_directories(parent, ec);
        if (ec) {
            throw Error(parent.string() + ": cannot create directory: " + ec.message());
        }
    }
    std::string name = ".";
    name += target_.filename().string();
    name += ".tmp-";
    name += std::to_string(getpid());
    name += '-';
    name += std::to_string(counter.fetch_add(1));
    temporary_ = parent / name;
}

AtomicFile::~AtomicFile() {
    if (!committed_) {
        std::error_code ignored;
        fs::remove(temporary_, ignored);
    }
}

void AtomicFile::commit() {
    std::error_code ec;
    if (!fs::is_regular_file(temporary_, ec)) {
        throw Error(target_.string() + ": cannot write: nothing was written to " +
                    temporary_.filename().string());
    }
    syncPath(temporary_);  // the bytes reach the disk before the name does
    fs::rename(temporary_, target_, ec);
    if (ec) {
        throw Error(target_.string() + ": cannot rename into place: " + ec.message());
    }
    committed_ = true;
    syncPath(target_.parent_path().empty() ? fs::path(".") : target_.parent_path());
}

void writeFileAtomically(const fs::path& file, std::string_view content) {
    AtomicFile atomic(file, AtomicFile::Folder::create);
    struct Closer {
        void operator()(std::FILE* f) const { std::fclose(f); }
    };
    std::unique_ptr<std::FILE, Closer> out(std::fopen(atomic.path().c_str(), "wb"));
    if (!out) {
        throw Error(file.string() + ": cannot write: " + std::strerror(errno));
    }
    const bool written =
        std::fwrite(content.data(), 1, content.size(), out.get()) == content.size();
    // fclose flushes: a full disk shows here as often as in fwrite.
    const bool closed = std::fclose(out.release()) == 0;
    if (!written || !closed) {
        throw Error(file.string() + ": cannot write: " + std::strerror(errno));
    }
    atomic.commit();
}

}  // namespace spindrift
