#include "geometry/OpenVdb.h"

#include "core/AtomicFile.h"
#include "core/Error.h"

#include <algorithm>
#include <mutex>
#include <vector>

namespace spindrift::vdb {

namespace fs = std::filesystem;

void initialize() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

openvdb::FloatGrid::Ptr readFloatGrid(const fs::path& file,
                                      const std::string& name,
                                      const std::string& hint) {
    initialize();
    if (!fs::exists(file)) {
        throw Error(file.string() + ": no such file" + (hint.empty() ? "" : " (" + hint + ")"));
    }
    openvdb::GridBase::Ptr base;
    std::string names;
    try {
        openvdb::io::File f(file.string());
        f.open(false);
        for (auto it = f.beginName(); it != f.endName(); ++it) {
            names += (names.empty() ? "" : ", ") + it.gridName();
        }
        if (f.hasGrid(name)) {
            base = f.readGrid(name);
        }
        f.close();
    } catch (const openvdb::Exception& e) {
        throw Error(file.string() + ": cannot read OpenVDB file: " + e.what());
    }
    if (!base) {
        throw Error(file.string() + ": no grid '" + name +
                    "'; found: " + (names.empty() ? "none" : names));
    }
    auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
    if (!grid) {
        throw Error(file.string() + ": grid '" + name + "': expected a float grid, found " +
                    base->valueType());
    }
    if (!grid->hasUniformVoxels() || !grid->transform().isLinear()) {
        throw Error(file.string() + ": grid '" + name + "': expected uniform cubic voxels");
    }
    if (grid->activeVoxelCount() == 0) {
        throw Error(file.string() + ": grid '" + name + "': has no active voxels");
    }
    return grid;
}

fs::path findGridFile(const fs::path& path, const std::string& name, const std::string& hint) {
    if (!fs::is_directory(path)) {
        return path;
    }
    const fs::path direct = path / (name + ".vdb");
    if (fs::exists(direct)) {
        return direct;
    }
    initialize();
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(path)) {
        if (e.is_regular_file() && e.path().extension() == ".vdb") {
            files.push_back(e.path());
        }
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
        try {
            openvdb::io::File file(f.string());
            file.open(false);
            const bool has = file.hasGrid(name);
            file.close();
            if (has) {
                return f;
            }
        } catch (const openvdb::Exception&) {
            // Not a readable .vdb: the next one may hold the grid.
        }
    }
    throw Error(path.string() + ": no .vdb file holds a grid '" + name + "'" +
                (hint.empty() ? "" : " (" + hint + ")"));
}

void writeGrids(const fs::path& file,
                const openvdb::GridPtrVec& grids,
                const openvdb::MetaMap& fileMetadata) {
    initialize();
    AtomicFile atomic(file, AtomicFile::Folder::create);
    try {
        openvdb::io::File out(atomic.path().string());
        out.write(grids, fileMetadata);
        out.close();
    } catch (const std::exception& e) {
        throw Error(file.string() + ": cannot write OpenVDB file: " + e.what());
    }
    atomic.commit();
}

void writeGrid(const fs::path& file, const openvdb::GridBase::Ptr& grid, const std::string& name) {
    openvdb::GridBase::Ptr named = grid->copyGrid();  // shares the tree
    named->setName(name);
    writeGrids(file, {named});
}

geometry::BoundingBox activeWorldBounds(const openvdb::FloatGrid& grid) {
    const openvdb::CoordBBox b = grid.evalActiveVoxelBoundingBox();
    const auto lo = grid.indexToWorld(b.min().asVec3d() - openvdb::Vec3d(0.5));
    const auto hi = grid.indexToWorld(b.max().asVec3d() + openvdb::Vec3d(0.5));
    return {Vec3d(lo.x(), lo.y(), lo.z()), Vec3d(hi.x(), hi.y(), hi.z())};
}

}  // namespace spindrift::vdb
