#pragma once

#include <filesystem>
#include <string_view>

namespace spindrift {

/// A file that appears complete or not at all, the file counterpart of AtomicDirectory:
/// written under a hidden temporary name in the same folder (`.<name>.tmp-<pid>-<n>`, the
/// same file system, never mistaken for a field or a frame), then renamed over the target
/// by commit(), so a reader (ParaView, Blender, a second application) never opens a
/// half-written file. Destroying an uncommitted AtomicFile removes its temporary.
///
/// For writers that take a path (OpenVDB's io::File, OpenEXR, fopen):
/// ```cpp
/// AtomicFile file(caseDir / "0.04" / "surface" / "levelSet.vdb", AtomicFile::Folder::create);
/// openvdb::io::File(file.path().string()).write(grids);
/// file.commit();
/// ```
/// For bytes already in memory, writeFileAtomically(file, content).
class AtomicFile {
public:
    /// What to do when `target`'s folder does not exist: exports (VTK/, frames) make it;
    /// a dictionary or a field written into a missing folder is a mistake to report.
    /// create never makes a staging folder of AtomicDirectory again: one that is missing
    /// was removed with its time (purgeWrite), and the write is an Error.
    enum class Folder { create, mustExist };

    /// Names the temporary next to `target`, creating `target`'s folder when asked to.
    /// Throws Error when it cannot.
    explicit AtomicFile(std::filesystem::path target, Folder folder = Folder::mustExist);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    /// Where to write until commit().
    const std::filesystem::path& path() const { return temporary_; }
    const std::filesystem::path& target() const { return target_; }

    /// Renames the temporary over the target, durably (core/Durability.h: the file is
    /// fsynced before the rename, its folder after). Throws Error naming the target when
    /// the temporary was not written or cannot be flushed or renamed.
    void commit();

private:
    std::filesystem::path target_;
    std::filesystem::path temporary_;
    bool committed_ = false;
};

/// Writes `content` to `file` through an AtomicFile, creating its folder. Throws Error naming
/// `file` and the system's reason (a full disk, a missing permission) when it cannot.
void writeFileAtomically(const std::filesystem::path& file, std::string_view content);

}  // namespace spindrift
