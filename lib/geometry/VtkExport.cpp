#include "geometry/VtkExport.h"

#include "core/VtkWriter.h"
#include "geometry/TriangleMesh.h"

#include <algorithm>
#include <map>

namespace spindrift::geometry {

namespace fs = std::filesystem;

namespace {

std::string suffix(const VtkExport::Options& o) {
    return o.vtp && o.vtk ? ".{vtp,vtk}" : (o.vtp ? ".vtp" : ".vtk");
}

struct Converter {
    const Case& run;
    Log& log;
    const VtkExport::Options& options;
    std::set<std::string> written;  ///< field names written at least once

    bool wanted(const std::string& name) const {
        return !options.fields || options.fields->count(name) != 0;
    }

    void write(const fs::path& stem, const VtkPolyData& data, const std::string& title) const {
        if (options.vtp) {
            writeVtp(fs::path(stem.string() + ".vtp"), data);
        }
        if (options.vtk) {
            writeLegacyVtk(fs::path(stem.string() + ".vtk"), data, title);
        }
    }

    // Reads the set folder `dir` and writes `<stem>.vtp` and `<stem>.vtk`. Returns the
    // particle count.
    std::size_t convert(const fs::path& dir, const fs::path& stem, const std::string& title) {
        std::vector<Case::Skipped> skipped;
        const std::vector<Field> fields = run.readFields(dir, &skipped);
        for (const Case::Skipped& s : skipped) {
            // Other classes (a motion dictionary beside boundary particles) belong there.
            if (s.reason.find("is not a field") == std::string::npos) {
                log.warning("skipped ", s.file, ": ", s.reason);
            }
        }
        const auto positions = std::find_if(fields.begin(), fields.end(),
                                            [](const Field& f) { return f.name() == "positions"; });
        if (positions == fields.end() || positions->type() != FieldType::vector) {
            throw Error((dir / "positions").string() + ": expected a vectorField of positions");
        }
        VtkPolyData data{&*positions, {}, {}, {}};
        for (const Field& f : fields) {
            if (&f == &*positions || !wanted(f.name())) {
                continue;
            }
            if (f.size() != positions->size()) {
                throw Error((dir / f.name()).string() + ": " + std::to_string(f.size()) +
                            " values for " + std::to_string(positions->size()) + " positions");
            }
            data.pointData.push_back(&f);
            written.insert(f.name());
        }
        write(stem, data, title);
        std::string names;
        for (const Field* f : data.pointData) {
            names += (names.empty() ? "" : " ") + f->name();
        }
        log.info("    ", dir.filename().string(), ": ", positions->size(), " particles, fields (",
                 names, ") -> ", stem.lexically_relative(run.root()).string(), suffix(options));
        return positions->size();
    }

    // Reads the triangle mesh `ply` and writes `<stem>.vtp` and `<stem>.vtk` as polygons, its
    // normals and per-vertex attributes as point arrays (`U.x`, `U.y`, `U.z` joined back
    // into one vector `U`, as sphSurface split them).
    void convertMesh(const fs::path& ply, const fs::path& stem, const std::string& title) {
        const TriangleMesh mesh = TriangleMesh::load(ply);
        mesh.checkConsistent(ply.string());
        std::vector<Field> arrays;
        arrays.reserve(mesh.attributes.size() + 2);
        arrays.push_back(Field::vectors("positions", mesh.vertices));
        if (!mesh.normals.empty() && wanted("Normals")) {
            arrays.push_back(Field::vectors("Normals", mesh.normals));
        }
        std::set<std::string> joined;
        for (const auto& [name, values] : mesh.attributes) {
            if (name.size() < 3 || name.compare(name.size() - 2, 2, ".x") != 0) {
                continue;
            }
            const std::string base = name.substr(0, name.size() - 2);
            const auto y = mesh.attributes.find(base + ".y");
            const auto z = mesh.attributes.find(base + ".z");
            if (y == mesh.attributes.end() || z == mesh.attributes.end()) {
                continue;
            }
            joined.insert({name, y->first, z->first});
            if (!wanted(base)) {
                continue;
            }
            std::vector<float> xyz(3 * values.size());
            for (std::size_t i = 0; i < values.size(); ++i) {
                xyz[3 * i] = values[i];
                xyz[3 * i + 1] = y->second[i];
                xyz[3 * i + 2] = z->second[i];
            }
            arrays.push_back(Field::vectors(base, std::move(xyz)));
        }
        for (const auto& [name, values] : mesh.attributes) {
            if (joined.count(name) == 0 && wanted(name)) {
                arrays.push_back(Field::scalars(name, values));
            }
        }
        VtkPolyData data{&arrays.front(), {}, {}, {}};
        for (std::size_t i = 1; i < arrays.size(); ++i) {
            data.pointData.push_back(&arrays[i]);
            written.insert(arrays[i].name());
        }
        data.polygonConnectivity.reserve(3 * mesh.triangleCount());
        data.polygonOffsets.reserve(mesh.triangleCount());
        for (const TriangleMesh::Triangle& tri : mesh.triangles) {
            data.polygonConnectivity.insert(data.polygonConnectivity.end(), tri.begin(), tri.end());
            data.polygonOffsets.push_back(
                static_cast<std::int32_t>(data.polygonConnectivity.size()));
        }
        write(stem, data, title);
        std::string names;
        for (const Field* f : data.pointData) {
            names += (names.empty() ? "" : " ") + f->name();
        }
        log.info("    surface/", ply.filename().string(), ": ", mesh.vertexCount(), " vertices, ",
                 mesh.triangleCount(), " triangles, arrays (", names, ") -> ",
                 stem.lexically_relative(run.root()).string(), suffix(options));
    }
};

// The set name of mesh `<time>/surface/<name>.ply`: `surface` for sphSurface's surface.ply,
// `surface_<name>` for any other, so that every mesh gets its own series.
std::string meshSetName(const fs::path& ply) {
    const std::string name = ply.stem().string();
    return name == "surface" ? name : "surface_" + name;
}

// The .ply files of `<time>/surface/`, sorted by name.
std::vector<fs::path> surfaceMeshes(const fs::path& timeDir) {
    std::vector<fs::path> found;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(timeDir / "surface", ec)) {
        if (entry.is_regular_file() && entry.path().extension() == ".ply") {
            found.push_back(entry.path());
        }
    }
    std::sort(found.begin(), found.end());
    return found;
}

// The .pvd of a set lists every `<set>_<time>.vtp` in VTK/<set>/, so that converting some
// times later keeps the others in the series.
void writeSeries(const fs::path& vtkDir, const std::string& set) {
    std::vector<std::pair<double, std::string>> found;
    const std::string prefix = set + "_";
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(vtkDir / set, ec)) {
        const fs::path p = entry.path();
        const std::string stem = p.stem().string();
        if (p.extension() != ".vtp" || stem.compare(0, prefix.size(), prefix) != 0) {
            continue;
        }
        if (auto t = TimeName::parse(stem.substr(prefix.size()))) {
            found.emplace_back(*t, set + "/" + p.filename().string());
        }
    }
    std::sort(found.begin(), found.end());
    std::vector<PvdEntry> entries;
    for (auto& [t, file] : found) {
        entries.push_back({t, file});
    }
    writePvd(vtkDir / (set + ".pvd"), entries);
}

}  // namespace

std::set<std::string> parseFieldList(const std::string& text) {
    std::set<std::string> names;
    std::string word;
    for (char c : text + " ") {
        if (c == ' ' || c == ',' || c == '(' || c == ')' || c == '\t') {
            if (!word.empty()) {
                names.insert(word);
            }
            word.clear();
        } else {
            word += c;
        }
    }
    return names;
}

VtkExport::VtkExport(const Case& run, Log& log, Options options)
    : case_(run), log_(log), options_(std::move(options)) {}

void VtkExport::run(const std::vector<Instant>& times) {
    Converter converter{case_, log_, options_, {}};
    const fs::path vtkDir = case_.path("VTK");
    std::set<std::string> series;
    std::size_t sets = 0;
    for (const Instant& t : times) {
        auto timer = log_.timer("time");
        log_.info("Time = ", t.name);
        // A time that a running sphSolve's purgeWrite removes meanwhile is skipped (with a
        // warning); what was converted of it before stays in VTK/.
        case_.unlessVanished(t, log_, [&] {
            if (!fs::is_directory(case_.timePath(t))) {  // gone since it was listed
                throw Error(case_.timePath(t).string() + ": no such time folder");
            }
            for (const std::string& set : case_.particleSets(t)) {
                const fs::path stem = vtkDir / set / (set + "_" + t.name);
                converter.convert(case_.setPath(t, set), stem, set + " time " + t.name);
                series.insert(set);
                ++sets;
            }
            // Surface meshes (<time>/surface/*.ply) hold no positions field, so they are
            // not particle sets; they become polygon data sets with their own series.
            for (const fs::path& ply : surfaceMeshes(case_.timePath(t))) {
                const std::string set = meshSetName(ply);
                const fs::path stem = vtkDir / set / (set + "_" + t.name);
                converter.convertMesh(ply, stem, set + " time " + t.name);
                series.insert(set);
                ++sets;
            }
        });
    }
    // PVD series list XML files only; legacy files open in ParaView as a file group.
    for (const std::string& set : options_.vtp ? series : std::set<std::string>{}) {
        writeSeries(vtkDir, set);
        log_.info("Series ", (vtkDir / (set + ".pvd")).lexically_relative(case_.root()).string());
    }
    const fs::path boundary = case_.path("constant/boundary");
    if (options_.boundary) {
        auto timer = log_.timer("boundary");
        const std::vector<std::string> names = case_.particleSets(boundary);
        if (!names.empty()) {
            log_.info("constant/boundary");
        }
        for (const std::string& name : names) {
            converter.convert(boundary / name, vtkDir / "boundary" / name, "boundary " + name);
            ++sets;
        }
    }
    for (const std::string& f : options_.fields.value_or(std::set<std::string>{})) {
        if (converter.written.count(f) == 0 && f != "positions") {
            log_.warning("no particle set has a field '", f, "' (from -fields)");
        }
    }
    if (sets == 0) {
        log_.warning(
            "nothing to convert: no particle sets (folders with a positions field) "
            "or surface meshes in the selected times or constant/boundary");
    }
}

}  // namespace spindrift::geometry
