#pragma once

// The mesh and grid readers take paths, not bytes: a fuzz input is written to a file under
// /tmp (named by the process, so that parallel or forked fuzzers do not share one) and
// removed again when the input has been read.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace spindrift::fuzz {

class FuzzFile {
public:
    FuzzFile(const std::string& target,
             const std::string& extension,
             const std::uint8_t* data,
             std::size_t size)
        : path_(std::filesystem::temp_directory_path() /
                ("spindrift-" + target + "-" + std::to_string(::getpid()) + extension)) {
        std::FILE* f = std::fopen(path_.c_str(), "wb");
        // A fuzzer that cannot write its input tests nothing: stop loudly.
        if (f == nullptr || (size > 0 && std::fwrite(data, 1, size, f) != size) ||
            std::fclose(f) != 0) {
            std::perror(path_.c_str());
            std::abort();
        }
    }
    ~FuzzFile() {
        std::error_code ec;
        std::filesystem::remove(path_, ec);
    }
    FuzzFile(const FuzzFile&) = delete;
    FuzzFile& operator=(const FuzzFile&) = delete;

    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

/// Called with each expected rejection: prints it when SPINDRIFT_FUZZ_VERBOSE is set, to see
/// why a seed or crasher is refused (`SPINDRIFT_FUZZ_VERBOSE=1 fuzz_ply file`).
inline void rejected(const std::exception& e) {
    static const bool verbose = std::getenv("SPINDRIFT_FUZZ_VERBOSE") != nullptr;
    if (verbose) {
        std::fprintf(stderr, "rejected: %s\n", e.what());
    }
}

}  // namespace spindrift::fuzz
