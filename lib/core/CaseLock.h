#pragma once

#include <filesystem>
#include <string>

namespace spindrift {

class Log;

/// One running writer per case and application, so that a second sphSolve started on a case
/// refuses at once instead of interleaving its time folders with the first one's. The lock
/// is the file `<case>/.<application>.lock` (hidden: never a time folder, a set or a
/// dictionary), held with flock(2) for the life of the object and removed by the
/// destructor. It holds the holder's record in dictionary syntax:
/// ```
/// application sphSolve;
/// pid         812;
/// host        node3;
/// since       2025-03-01T12:00:05+0100;
/// ```
/// A second CaseLock (another process, or another object in this one) throws Error:
/// `damBreak: locked by sphSolve pid 812 on host node3 since 2025-03-01T12:00:05+0100
/// (remove damBreak/.sphSolve.lock if that process is gone)`.
///
/// A lock left by a killed process (SIGKILL, power loss) is stale: its flock went with the
/// process, and its record names this host and a pid that runs no more (or now belongs to
/// another process, which holds no flock on it). It is taken over with a warning through
/// `log`. A record of another host is never taken over, since that host's processes cannot
/// be seen from here: the error says which file to remove. On a file system without
/// flock(2) the record alone decides (a pid that runs on this host holds the case).
class CaseLock {
public:
    /// Takes the lock of `application` on the case at `caseRoot`. Throws Error when another
    /// process holds it or the file cannot be made. `holder` names the application in the
    /// record when it is not `application` itself: sphSample takes sphSolve's lock, since it
    /// rewrites the solver's inputs (0/, constant/), so that neither runs under the other.
    CaseLock(const std::filesystem::path& caseRoot,
             const std::string& application,
             Log* log = nullptr,
             const std::string& holder = "");
    /// Removes the lock file and releases the lock.
    ~CaseLock();
    CaseLock(const CaseLock&) = delete;
    CaseLock& operator=(const CaseLock&) = delete;

    /// `<case>/.<application>.lock`.
    const std::filesystem::path& file() const { return file_; }

private:
    std::filesystem::path file_;
    int fd_ = -1;
};

}  // namespace spindrift
