#include "core/Case.h"

#include "core/Args.h"
#include "core/Log.h"

#include <algorithm>
#include <set>

namespace spindrift {

namespace fs = std::filesystem;

TimeWriter::TimeWriter(fs::path timeDir,
                       std::string name,
                       FieldWriteOptions options,
                       Existing existing)
    : timeDir_(std::move(timeDir))
    , name_(std::move(name))
    , options_(std::move(options))
    , existing_(existing) {
    std::error_code ec;
    const bool exists = fs::is_directory(timeDir_, ec);
    if (existing_ == Existing::addSets && !exists) {
        throw Error(timeDir_.string() + ": no such time folder (removed since it was listed?)");
    }
    if (existing_ == Existing::replaceFolder || !exists) {
        whole_.emplace(timeDir_);
    }
}

TimeWriter::~TimeWriter() = default;

fs::path TimeWriter::setPath(const std::string& set) {
    if (committed_) {
        throw Error(timeDir_.string() + ": this time was already committed");
    }
    if (set.empty() || set.find('/') != std::string::npos || set[0] == '.') {
        throw Error(timeDir_.string() + ": invalid set name '" + set + "'");
    }
    if (std::find(staged_.begin(), staged_.end(), set) == staged_.end()) {
        staged_.push_back(set);
        if (whole_) {
            std::error_code ec;
            fs::create_directories(whole_->path() / set, ec);
            if (ec) {
                throw Error((whole_->path() / set).string() + ": cannot create: " + ec.message());
            }
        } else {
            // The time existed when this writer began: never make it again, or a time
            // removed meanwhile would come back holding this set alone.
            sets_.emplace_back(set,
                               AtomicDirectory(timeDir_ / set, AtomicDirectory::Parent::mustExist));
        }
    }
    if (whole_) {
        return whole_->path() / set;
    }
    for (auto& [name, dir] : sets_) {
        if (name == set) {
            return dir.path();
        }
    }
    return {};
}

void TimeWriter::writeFields(const std::string& set, std::span<const Field> fields) {
    const std::string where = (timeDir_ / set).string();
    std::set<std::string> names;
    for (const Field& f : fields) {
        const std::string& n = f.name();
        if (n.empty() || n[0] == '.' || n.find('/') != std::string::npos) {
            throw Error(where + ": invalid field name '" + n + "'");
        }
        if (!names.insert(n).second) {
            throw Error(where + ": field '" + n + "' is given twice");
        }
        if (f.size() != fields.front().size()) {
            throw Error(where + ": field '" + n + "' has " + std::to_string(f.size()) +
                        " values, but '" + fields.front().name() + "' has " +
                        std::to_string(fields.front().size()));
        }
    }
    const fs::path dir = setPath(set);
    FieldWriteOptions options = options_;
    options.location = name_ + "/" + set;
    for (const Field& f : fields) {
        writeField(dir / f.name(), f, options);
    }
}

void TimeWriter::commit() {
    if (committed_) {
        return;
    }
    if (whole_ && existing_ == Existing::replaceFolder) {
        whole_->commit();
    } else if (whole_ && !whole_->commitIfAbsent()) {
        // Another process made this time meanwhile: swap our sets into it one by one.
        for (const std::string& set : staged_) {
            AtomicDirectory target(timeDir_ / set, AtomicDirectory::Parent::mustExist);
            std::error_code ec;
            fs::remove(target.path(), ec);
            fs::rename(whole_->path() / set, target.path(), ec);
            if (ec) {
                throw Error(target.target().string() + ": cannot move into place: " + ec.message());
            }
            target.commit();
        }
    }
    for (auto& [name, dir] : sets_) {
        dir.commit();
    }
    committed_ = true;
}

Case::Case(const Args& args) : Case(args.casePath()) {
    if (args.found("dict")) {
        appDictFile_ = args.get("dict");
    }
}

Case::Case(fs::path root) : root_(std::move(root)) {
    std::error_code ec;
    if (!fs::is_directory(root_, ec)) {
        throw Error(root_.string() + ": not a case directory (no such directory)");
    }
}

fs::path Case::path(std::string_view relative) const {
    if (root_ == ".") {
        return fs::path(relative);
    }
    return root_ / relative;
}

bool Case::found(std::string_view relative) const {
    std::error_code ec;
    return fs::exists(path(relative), ec);
}

const Dictionary& Case::load(const fs::path& file, const std::string& key) const {
    auto it = cache_.find(key);
    if (it != cache_.end()) {
        return *it->second.dict;
    }
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
        throw Error(file.string() + ": cannot open: no such file");
    }
    Cached c;
    c.modified = fs::last_write_time(file, ec);
    c.dict = std::make_unique<Dictionary>(Dictionary::read(file));
    return *cache_.emplace(key, std::move(c)).first->second.dict;
}

const Dictionary& Case::dict(const std::string& relative) const {
    return load(path(relative), relative);
}

const Dictionary* Case::findDict(const std::string& relative) const {
    if (cache_.count(relative) == 0) {
        std::error_code ec;
        if (!fs::is_regular_file(path(relative), ec)) {
            return nullptr;
        }
    }
    return &dict(relative);
}

const Dictionary& Case::appDict(const std::string& relative) const {
    if (!appDictFile_) {
        return dict(relative);
    }
    fs::path file = *appDictFile_;
    std::error_code ec;
    if (fs::is_directory(file, ec)) {
        file /= fs::path(relative).filename();
    }
    return load(file, "-dict " + file.string());
}

bool Case::refresh(const std::string& relative) const {
    auto it = cache_.find(relative);
    if (it == cache_.end()) {
        return false;
    }
    const fs::path file = path(relative);
    std::error_code ec;
    const auto modified = fs::last_write_time(file, ec);
    if (ec || modified == it->second.modified) {
        return false;
    }
    // The time first: a bad edit is reported once, not at every look until it is mended.
    it->second.modified = modified;
    *it->second.dict = Dictionary::read(file);
    return true;
}

ControlSettings Case::control() const {
    return ControlSettings::readOutput(findDict("system/controlDict"));
}

Vec3d Case::gravity(Log* log) const {
    const Dictionary* g = findDict("constant/g");
    if (!g) {
        const Vec3d standard(0, 0, -9.81);
        if (log) {
            log->warning(path("constant/g").string(), ": not found; g = (0 0 -9.81) m/s^2 assumed");
        }
        return standard;
    }
    // 1000 g: past it, a fluid falls through its own kernel support in the first steps of
    // any time step a free surface allows; such a g is a typo (a unit or an exponent).
    const Vec3d value = g->getCheck<Vec3d>(
        "value", [](const Vec3d& v) { return v.norm() <= 9.81e3; },
        "an acceleration of at most 9810 m/s^2 (1000 g)");
    g->markUsed("dimensions");
    g->reportUnused();
    return value;
}

FluidProperties Case::fluidProperties() const {
    const Dictionary& d = dict("constant/fluidProperties");
    FluidProperties p(d);
    d.reportUnused();
    return p;
}

ParticleProperties Case::particleProperties() const {
    if (!findDict("constant/particleProperties")) {
        throw Error(path("constant/particleProperties").string() +
                    ": no such file (run sphSample, which writes it)");
    }
    return ParticleProperties(dict("constant/particleProperties"));
}

std::optional<ParticleProperties> Case::findParticleProperties() const {
    if (const Dictionary* d = findDict("constant/particleProperties")) {
        return ParticleProperties(*d);
    }
    return std::nullopt;
}

std::vector<Instant> Case::times() const {
    return listTimeFolders(root_);
}

std::vector<Instant> Case::selectedTimes(const TimeSelector& select) const {
    return select(times());
}

std::vector<Instant> Case::selectedTimes(const Args& args) const {
    return selectedTimes(TimeSelector::fromArgs(args));
}

std::vector<Instant> Case::selectedTimes(const Args& args, Log& log, const std::string& set) const {
    const TimeSelector select = TimeSelector::fromArgs(args);
    const std::vector<Instant> all = times();
    for (double missing : select.unmatched(all)) {
        log.warning("no time folder matches -time value ", missing);
    }
    std::vector<Instant> picked = select(all);
    if (!set.empty()) {
        std::erase_if(picked, [&](const Instant& t) {
            std::error_code ec;
            return !fs::is_regular_file(setPath(t, set) / "positions", ec);
        });
    }
    return picked;
}

std::vector<std::string> Case::particleSets(const fs::path& folder) const {
    std::vector<std::string> sets;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(folder, ec)) {
        const std::string name = entry.path().filename().string();
        std::error_code e2;
        if (name.empty() || name[0] == '.' || !entry.is_directory(e2)) {
            continue;
        }
        if (fs::is_regular_file(entry.path() / "positions", e2)) {
            sets.push_back(name);
        }
    }
    std::sort(sets.begin(), sets.end());
    return sets;
}

std::vector<Field> Case::readFields(const fs::path& dir, std::vector<Skipped>* skipped) const {
    std::vector<fs::path> files;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        std::error_code e2;
        if (!name.empty() && name[0] != '.' && entry.is_regular_file(e2)) {
            files.push_back(entry.path());
        }
    }
    if (ec) {
        throw Error(dir.string() + ": cannot list: " + ec.message());
    }
    std::sort(files.begin(), files.end());
    std::vector<Field> fields;
    for (const fs::path& file : files) {
        const std::string bytes = readFileBytes(file);
        FieldHeader header;
        try {
            header = parseFieldHeader(bytes, file.string());
        } catch (const Error& e) {
            if (skipped) {
                skipped->push_back({file.string(), e.what()});
            }
            continue;
        }
        if (!header.isField) {
            if (skipped) {
                skipped->push_back(
                    {file.string(), "class " + header.className + " is not a field"});
            }
            continue;
        }
        fields.push_back(parseField(bytes, file.string()));
    }
    return fields;
}

TimeWriter Case::writeTime(double t, TimeWriter::Existing existing) const {
    return writeTime(control().timeName(t), existing);
}

TimeWriter Case::writeTime(const std::string& name, TimeWriter::Existing existing) const {
    return TimeWriter(path(name), name, control().fieldWriteOptions(), existing);
}

bool Case::unlessVanished(const Instant& t, Log& log, const std::function<void()>& work) const {
    try {
        work();
        return true;
    } catch (const std::exception& e) {
        std::error_code ec;
        if (fs::exists(timePath(t), ec)) {
            throw;
        }
        log.warning(timePath(t).string(),
                    ": the time folder was removed while in use (purgeWrite of a running "
                    "sphSolve?); skipped: ",
                    AtomicDirectory::spellTargets(e.what()));
        return false;
    }
}

void Case::writeFields(double t, const std::string& set, std::span<const Field> fields) const {
    TimeWriter w = writeTime(t);
    w.writeFields(set, fields);
    w.commit();
}

}  // namespace spindrift
