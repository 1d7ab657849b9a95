#pragma once

#include "core/AtomicDirectory.h"
#include "core/ControlSettings.h"
#include "core/Dictionary.h"
#include "core/FieldIO.h"
#include "core/FluidProperties.h"
#include "core/ParticleProperties.h"
#include "core/TimeFolders.h"
#include "core/TimeName.h"
#include "core/TimeSelector.h"

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace spindrift {

class Args;
class Case;
class Log;

/// Writes the particle sets of one time folder so that each appears complete or not at
/// all. A new time folder is staged whole under a hidden name and renamed at commit(); in an
/// existing one (sphSurface adding `surface/` to a time sphSolve wrote) each set is staged
/// and swapped in on its own, leaving the other sets alone.
///
/// ```cpp
/// TimeWriter w = run.writeTime(0.04);
/// w.writeFields("fluid", {positions, u, rho});
/// writeMyMesh(w.setPath("surface") / "fluid.ply");   // anything else, staged the same way
/// w.commit();                                          // nothing is visible before this
/// ```
class TimeWriter {
public:
    /// What writing a time that already exists does: swap in only the sets written
    /// (sphSample writing 0/ again), or replace the whole folder (sphSolve writing a time
    /// again: what was derived from the old fluid goes with it). addSets is keepOtherSets
    /// for a time that must exist: sphSurface and sphFoam adding `surface/` or
    /// `whitewater/` to a time sphSolve wrote, which a running sphSolve's purgeWrite may
    /// remove meanwhile. A missing time is then an Error, and a time removed before
    /// commit() makes commit() an Error, rather than a new folder holding only that set.
    enum class Existing { keepOtherSets, replaceFolder, addSets };

    TimeWriter(TimeWriter&&) = default;
    ~TimeWriter();

    /// The folder name of this time ("0.04").
    const std::string& timeName() const { return name_; }
    /// The staged directory of set `set` (created on first use); write into it, then
    /// commit().
    std::filesystem::path setPath(const std::string& set);
    /// Writes `fields` (one file per field, named after it) into set `set`, in the case's
    /// writeFormat and writePrecision. Throws Error, before writing anything, for fields of
    /// different sizes, repeated or invalid names.
    void writeFields(const std::string& set, std::span<const Field> fields);
    void writeFields(const std::string& set, std::initializer_list<Field> fields) {
        writeFields(set, std::span<const Field>(fields.begin(), fields.size()));
    }
    /// Makes everything written visible. Without it, the destructor throws the staging away.
    void commit();

private:
    friend class Case;
    TimeWriter(std::filesystem::path timeDir,
               std::string name,
               FieldWriteOptions options,
               Existing existing);

    std::filesystem::path timeDir_;
    std::string name_;
    FieldWriteOptions options_;
    Existing existing_;
    std::optional<AtomicDirectory> whole_;                       ///< the time did not exist
    std::vector<std::pair<std::string, AtomicDirectory>> sets_;  ///< the time existed
    std::vector<std::string> staged_;                            ///< set names, in order
    bool committed_ = false;
};

/// A case directory, as OpenFOAM's `Time`/`objectRegistry` see it: the root, its
/// dictionaries (read once and cached, with paths relative to the case), its time folders,
/// and the particle fields in them, written per controlDict's `writeFormat`
/// (ascii | binary, default ascii as in OpenFOAM), `writePrecision` (6), `timeFormat`
/// (general | fixed | scientific, default general) and `timePrecision` (6), as
/// ControlSettings reads them. A case without system/controlDict uses those defaults.
///
/// ```cpp
/// Case run(args);                                        // -case, else "."
/// const Dictionary& control = run.dict("system/controlDict");
/// for (const Instant& t : run.selectedTimes(args)) {     // -time, -latestTime
///     for (const std::string& set : run.particleSets(t)) {
///         std::vector<Field> fields = run.readFields(run.setPath(t, set));
///     }
/// }
/// run.writeFields(0.04, "fluid", {Field::vectors("positions", x), Field::vectors("U", u)});
/// ```
class Case {
public:
    /// The case of `-case` (else the current directory); `-dict` feeds appDict().
    explicit Case(const Args& args);
    /// Throws Error when `root` is not a directory.
    explicit Case(std::filesystem::path root);

    const std::filesystem::path& root() const { return root_; }
    /// `relative` under the root, spelt without a leading "./" for the current directory.
    std::filesystem::path path(std::string_view relative) const;
    /// Whether the file or folder `relative` exists.
    bool found(std::string_view relative) const;

    /// The dictionary file `relative` ("system/controlDict"), read on first use and cached.
    /// Throws Error when it is missing or malformed.
    const Dictionary& dict(const std::string& relative) const;
    /// As dict(), but nullptr when the file does not exist.
    const Dictionary* findDict(const std::string& relative) const;
    /// The application's own dictionary: `-dict FILE` when given, else dict(relative).
    const Dictionary& appDict(const std::string& relative) const;
    /// Reads `relative` again if it changed on disk since it was read (runTimeModifiable);
    /// references from dict() stay valid and see the new contents. Returns whether it did.
    bool refresh(const std::string& relative) const;

    /// What controlDict says of naming and writing time folders (ControlSettings::
    /// readOutput: writeFormat, writePrecision, timeFormat, timePrecision; the defaults
    /// without a controlDict). sphSolve reads the rest of the file through
    /// ControlSettings::read(dict("system/controlDict")).
    ControlSettings control() const;
    /// Time folder names from controlDict's timeFormat and timePrecision.
    TimeName timeNames() const { return control().timeName; }
    /// The folder name of time `t`.
    std::string timeName(double t) const { return timeNames()(t); }
    /// Field file settings from controlDict's writeFormat and writePrecision.
    FieldWriteOptions writeOptions() const { return control().fieldWriteOptions(); }

    /// `constant/g`'s `value`, m/s^2, as OpenFOAM writes the file (`dimensions` optional).
    /// The one policy of every application: a case without the file has standard gravity,
    /// (0 0 -9.81), and `log`, when given, says so in one warning. A file that is there
    /// must be right (an Error names file, line and key).
    Vec3d gravity(Log* log = nullptr) const;
    /// `constant/fluidProperties`, read and checked whole (unknown keys are an Error);
    /// required: an Error naming the file when it is missing.
    FluidProperties fluidProperties() const;
    /// `constant/particleProperties` (sphSample's record): required, an Error naming the
    /// file when it is missing ("run sphSample").
    ParticleProperties particleProperties() const;
    /// The same, or nothing for a case without the file.
    std::optional<ParticleProperties> findParticleProperties() const;

    /// Every time folder, sorted by value, 0 included.
    std::vector<Instant> times() const;
    /// The times picked by `select`.
    std::vector<Instant> selectedTimes(const TimeSelector& select) const;
    /// The times picked by the application's `-time` and `-latestTime`.
    std::vector<Instant> selectedTimes(const Args& args) const;
    /// As selectedTimes(args), with one warning through `log` for each `-time` value that
    /// no folder matches; with `set`, only the times that hold `<set>/positions`.
    std::vector<Instant> selectedTimes(const Args& args,
                                       Log& log,
                                       const std::string& set = {}) const;

    std::filesystem::path timePath(const Instant& t) const { return path(t.name); }
    std::filesystem::path setPath(const Instant& t, const std::string& set) const {
        return timePath(t) / set;
    }
    /// The particle sets of a time folder (or of any folder, e.g. constant/boundary): its
    /// sub-directories that hold a `positions` file, sorted by name.
    std::vector<std::string> particleSets(const std::filesystem::path& folder) const;
    std::vector<std::string> particleSets(const Instant& t) const {
        return particleSets(timePath(t));
    }

    /// A file of a set folder that readFields() passed over, and why.
    struct Skipped {
        std::string file;
        std::string reason;
    };
    /// Every field file of the set folder `dir`, sorted by name. Files that are not fields
    /// (no FoamFile header, or another class) are passed over and listed in `skipped`;
    /// a field file that does not parse is an error.
    std::vector<Field> readFields(const std::filesystem::path& dir,
                                  std::vector<Skipped>* skipped = nullptr) const;

    /// Starts writing time `t` (see TimeWriter).
    TimeWriter writeTime(double t,
                         TimeWriter::Existing existing = TimeWriter::Existing::keepOtherSets) const;
    /// Starts writing the time folder `name`, spelt by the caller (sphSolve, whose
    /// timePrecision may have been raised to keep two times apart).
    TimeWriter writeTime(const std::string& name, TimeWriter::Existing existing) const;

    /// For the readers of a case that a running sphSolve may purge (purgeWrite) under
    /// them: runs `work` for time `t`, and when it throws while `t`'s folder is gone, logs
    /// one warning (the time, and what failed) and returns false instead of failing. Any
    /// other failure is rethrown. Returns true when `work` finished.
    /// ```cpp
    /// for (const Instant& t : run.selectedTimes(args, log)) {
    ///     run.unlessVanished(t, log, [&] { convert(t); });
    /// }
    /// ```
    bool unlessVanished(const Instant& t, Log& log, const std::function<void()>& work) const;
    /// Writes one set of time `t` atomically: `writeTime(t)`, writeFields, commit.
    void writeFields(double t, const std::string& set, std::span<const Field> fields) const;
    void writeFields(double t, const std::string& set, std::initializer_list<Field> fields) const {
        writeFields(t, set, std::span<const Field>(fields.begin(), fields.size()));
    }

private:
    struct Cached {
        std::unique_ptr<Dictionary> dict;
        std::filesystem::file_time_type modified;
    };
    const Dictionary& load(const std::filesystem::path& file, const std::string& key) const;

    std::filesystem::path root_;
    std::optional<std::filesystem::path> appDictFile_;
    mutable std::map<std::string, Cached> cache_;
};

}  // namespace spindrift
