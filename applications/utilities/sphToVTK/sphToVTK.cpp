// sphToVTK: writes the particle sets and surface meshes of a case for ParaView, as OpenFOAM's
// foamToVTK.
#include "core/Args.h"
#include "core/Case.h"
#include "core/Log.h"
#include "core/VtkWriter.h"
#include "geometry/TriangleMesh.h"

#include <algorithm>
#include <map>
#include <set>

using namespace spindrift;
namespace fs = std::filesystem;

namespace {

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

// Which files each set gets (-format): XML .vtp (with the .pvd series), legacy .vtk, or both.
struct Formats {
    bool vtp = true;
    bool vtk = true;
    std::string suffix() const { return vtp && vtk ? ".{vtp,vtk}" : (vtp ? ".vtp" : ".vtk"); }
};

Formats parseFormats(const std::string& word) {
    if (word == "both") {
        return {};
    }
    if (word == "vtp" || word == "vtk") {
        return {word == "vtp", word == "vtk"};
    }
    throw Error("-format: expected vtp, vtk or both, found '" + word + "'");
}

struct Converter {
    const Case& run;
    Log& log;
    std::optional<std::set<std::string>> only;  ///< -fields
    Formats formats;
    std::set<std::string> written;  ///< field names written at least once

    void write(const fs::path& stem, const VtkPolyData& data, const std::string& title) const {
        if (formats.vtp) {
            writeVtp(fs::path(stem.string() + ".vtp"), data);
        }
        if (formats.vtk) {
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
            if (&f == &*positions || (only && only->count(f.name()) == 0)) {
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
                 names, ") -> ", stem.lexically_relative(run.root()).string(), formats.suffix());
        return positions->size();
    }

    // Reads the triangle mesh `ply` and writes `<stem>.vtp` and `<stem>.vtk` as polygons, its
    // normals and per-vertex attributes as point arrays (`U.x`, `U.y`, `U.z` joined back
    // into one vector `U`, as sphSurface split them).
    void convertMesh(const fs::path& ply, const fs::path& stem, const std::string& title) {
        const geometry::TriangleMesh mesh = geometry::TriangleMesh::load(ply);
        mesh.checkConsistent(ply.string());
        std::vector<Field> arrays;
        arrays.reserve(mesh.attributes.size() + 2);
        arrays.push_back(Field::vectors("positions", mesh.vertices));
        const auto wanted = [&](const std::string& name) {
            return !only || only->count(name) != 0;
        };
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
        for (const geometry::TriangleMesh::Triangle& tri : mesh.triangles) {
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
                 stem.lexically_relative(run.root()).string(), formats.suffix());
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

int main(int argc, char* argv[]) {
    Args args(argc, argv, "sphToVTK",
              "Write every particle set of the selected times (each folder <time>/<set>/ with "
              "a positions field) and of constant/boundary/ to VTK/ as XML .vtp and legacy "
              "binary .vtk files, all fields as point arrays, with a VTK/<set>.pvd series per "
              "set (as foamToVTK). Surface meshes <time>/surface/<name>.ply become polygon "
              "sets 'surface' (surface.ply) or 'surface_<name>', their vertex attributes "
              "point arrays.");
    args.addFlag("noZero", "leave out the 0 folder");
    args.addFlag("noBoundary", "leave out constant/boundary/");
    args.addOption("fields", "LIST", "write only these fields, e.g. '(U rho)' (positions always)");
    args.addOption("format", "WORD",
                   "vtp (XML, with the .pvd series), vtk (legacy binary) or both (default)");
    return runApplication(args, [&] {
        Log log(args);
        const Case run(args);
        Converter converter{run, log, std::nullopt, {}, {}};
        if (args.found("format")) {
            converter.formats = parseFormats(args.get("format"));
        }
        if (args.found("fields")) {
            converter.only = parseFieldList(args.get("fields"));
        }
        std::vector<Instant> times = run.selectedTimes(args, log);
        if (args.found("noZero")) {
            std::erase_if(times, [](const Instant& t) { return t.value == 0.0; });
        }
        const fs::path vtkDir = run.path("VTK");
        std::set<std::string> series;
        std::size_t sets = 0;
        for (const Instant& t : times) {
            auto timer = log.timer("time");
            log.info("Time = ", t.name);
            for (const std::string& set : run.particleSets(t)) {
                const fs::path stem = vtkDir / set / (set + "_" + t.name);
                converter.convert(run.setPath(t, set), stem, set + " time " + t.name);
                series.insert(set);
                ++sets;
            }
            // Surface meshes (<time>/surface/*.ply) hold no positions field, so they are
            // not particle sets; they become polygon data sets with their own series.
            for (const fs::path& ply : surfaceMeshes(run.timePath(t))) {
                const std::string set = meshSetName(ply);
                const fs::path stem = vtkDir / set / (set + "_" + t.name);
                converter.convertMesh(ply, stem, set + " time " + t.name);
                series.insert(set);
                ++sets;
            }
        }
        // PVD series list XML files only; legacy files open in ParaView as a file group.
        for (const std::string& set : converter.formats.vtp ? series : std::set<std::string>{}) {
            writeSeries(vtkDir, set);
            log.info("Series ", (vtkDir / (set + ".pvd")).lexically_relative(run.root()).string());
        }
        const fs::path boundary = run.path("constant/boundary");
        if (!args.found("noBoundary")) {
            auto timer = log.timer("boundary");
            const std::vector<std::string> names = run.particleSets(boundary);
            if (!names.empty()) {
                log.info("constant/boundary");
            }
            for (const std::string& name : names) {
                converter.convert(boundary / name, vtkDir / "boundary" / name, "boundary " + name);
                ++sets;
            }
        }
        if (converter.only) {
            for (const std::string& f : *converter.only) {
                if (converter.written.count(f) == 0 && f != "positions") {
                    log.warning("no particle set has a field '", f, "' (from -fields)");
                }
            }
        }
        if (sets == 0) {
            log.warning(
                "nothing to convert: no particle sets (folders with a positions field) "
                "or surface meshes in the selected times or constant/boundary");
        }
        log.end();
    });
}
