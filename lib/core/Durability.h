#pragma once

#include <filesystem>

namespace spindrift {

/// Durable writes: what AtomicFile and AtomicDirectory do so that a power loss (or a kernel
/// crash) after a commit never shows the new name with missing or empty contents. rename(2)
/// orders nothing on disk by itself, so before the rename the written files and folders are
/// fsync(2)ed, and after it the folder holding the new name, as `man 2 fsync` advises.
///
/// On by default. `SPINDRIFT_FSYNC=0` in the environment turns it off for runs whose output
/// is disposable (a tmpfs scratch case, a benchmark of the solver alone); a kill or a full
/// disk is still handled, only a power loss may then lose the newest writes.
///
/// Each call throws Error naming the path when the system refuses: a full disk or an I/O
/// error of data written earlier may show only here (NFS, delayed allocation).

/// Whether writes are made durable (the environment is read once).
bool durableWrites();
/// fsync(2) of the file or folder `path`, when durableWrites().
void syncPath(const std::filesystem::path& path);
/// syncPath of every file and folder under `dir`, deepest first, then of `dir` itself.
void syncTree(const std::filesystem::path& dir);

}  // namespace spindrift
