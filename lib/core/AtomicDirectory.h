#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace spindrift {

/// A directory that appears complete or not at all: it is written under a hidden temporary
/// name in the same parent (`.<name>.tmp-<pid>-<n>`, so on the same file system and never
/// mistaken for a time folder), and commit() renames it into place with one rename(2).
/// An existing target is swapped out atomically (renameat2 RENAME_EXCHANGE, where the file
/// system has it) and then removed, so readers see the old or the new folder, never a mix.
///
/// If the process dies before commit(), only the hidden temporary remains; the next
/// AtomicDirectory for the same target removes temporaries left by processes of this host
/// that no longer run. Destroying an uncommitted AtomicDirectory removes its temporary.
///
/// commit() is durable (core/Durability.h): every file and folder of the temporary is
/// fsynced before the rename and the parent folder after it, so that after a power loss the
/// target holds what was written, or the old contents, or is absent; never an empty folder.
///
/// ```cpp
/// AtomicDirectory dir(caseDir / "0.04");
/// writeField(dir.path() / "fluid" / "U", u);   // write anything under dir.path()
/// dir.commit();                                 // caseDir/0.04 now exists, complete
/// ```
class AtomicDirectory {
public:
    /// What to do when `target`'s parent folder is missing: make it (a new time folder
    /// of a case), or fail (a set added to a time that another process may remove).
    enum class Parent { create, mustExist };

    /// Creates the temporary next to `target` (and `target`'s parent when missing and
    /// `parent` is create). Throws Error when it cannot.
    explicit AtomicDirectory(std::filesystem::path target, Parent parent = Parent::create);
    /// Removes the temporary unless committed.
    ~AtomicDirectory();
    AtomicDirectory(AtomicDirectory&& other) noexcept;
    AtomicDirectory& operator=(AtomicDirectory&&) = delete;
    AtomicDirectory(const AtomicDirectory&) = delete;
    AtomicDirectory& operator=(const AtomicDirectory&) = delete;

    /// Where to write until commit(): the temporary directory.
    const std::filesystem::path& path() const { return temporary_; }
    const std::filesystem::path& target() const { return target_; }

    /// Renames the temporary to the target, replacing an existing target. Throws Error on
    /// failure (the temporary is then left for the destructor to remove); with
    /// Parent::mustExist, that includes a parent folder removed since the constructor.
    void commit();
    /// As commit(), but fails (returning false, keeping the temporary) when the target
    /// already exists, rather than replacing it.
    bool commitIfAbsent();
    bool committed() const { return committed_; }

    /// Whether `name` is a temporary of this class (a hidden `.x.tmp-...` name).
    static bool isTemporaryName(const std::string& name);

    /// `text` (an error message, a path) with every staging name spelt as what it stands
    /// for: `case/.0.04.tmp-812-0/fluid/U` reads `case/0.04/fluid/U`, and AtomicFile's
    /// `.surface.ply.tmp-812-3` reads `surface.ply`. Users never see staging names.
    static std::string spellTargets(std::string_view text);

private:
    // fsyncs the temporary's tree, once, before the first rename is tried.
    void flushToDisk();

    std::filesystem::path target_;
    std::filesystem::path temporary_;
    bool committed_ = false;
    bool flushed_ = false;
};

/// Removes the staging folders and files directly in `dir` (`.NAME.tmp-PID-N`,
/// `.NAME.old-PID-N`) whose process ran on this host and runs no more: what a kill or a
/// power loss left of a write or a removal. sphSolve sweeps its case with it at start.
void removeStaleTemporaries(const std::filesystem::path& dir);

/// Removes `dir` so that no half-removed folder is ever visible under its name: renamed
/// to a hidden temporary first, then deleted. Returns false when `dir` did not exist.
/// A file that a reader adds to the hidden folder while it is deleted (a process that
/// resolved its path just before the rename) is deleted in a second pass.
bool removeDirectoryAtomically(const std::filesystem::path& dir);

}  // namespace spindrift
