#pragma once

// Internal to lib/render: included only by DensityVolume.cpp and LevelSetSurface.cpp, the two
// translation units that pay OpenVDB's compile time.

#include "core/AtomicFile.h"
#include "core/Error.h"
#include "geometry/BoundingBox.h"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

namespace spindrift::render::vdb {

/// openvdb::initialize(), once per process.
inline void initialize() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

/// Reads FloatGrid `name` from `file`. `hint` says what writes the file ("run sphSurface"),
/// for the error when it is missing. Throws spindrift::Error naming the file and the grid.
inline openvdb::FloatGrid::Ptr readFloatGrid(const std::filesystem::path& file,
                                             const std::string& name,
                                             const std::string& hint) {
    initialize();
    if (!std::filesystem::exists(file)) {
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

/// The file that holds grid `name`: `path` itself when it is a file; for a folder,
/// `<folder>/<name>.vdb` when it exists, else the first `*.vdb` in it (by name) that has the
/// grid. Throws spindrift::Error naming the folder, the grid and `hint` when none has it.
inline std::filesystem::path findGridFile(const std::filesystem::path& path,
                                          const std::string& name,
                                          const std::string& hint) {
    namespace fs = std::filesystem;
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

/// Writes `grid` as `name` to `file` through a temporary file and a rename.
inline void writeGrid(const openvdb::GridBase::Ptr& grid,
                      const std::filesystem::path& file,
                      const std::string& name) {
    initialize();
    AtomicFile atomic(file, AtomicFile::Folder::create);
    grid->setName(name);
    try {
        openvdb::io::File f(atomic.path().string());
        f.write({grid});
        f.close();
    } catch (const openvdb::Exception& e) {
        throw Error(file.string() + ": cannot write OpenVDB file: " + e.what());
    }
    atomic.commit();
}

/// The world box covered by the active voxels of `grid`, each voxel a cube around its
/// centre (hence the half voxel on both sides).
inline geometry::BoundingBox activeWorldBounds(const openvdb::FloatGrid& grid) {
    const openvdb::CoordBBox b = grid.evalActiveVoxelBoundingBox();
    const auto lo = grid.indexToWorld(b.min().asVec3d() - openvdb::Vec3d(0.5));
    const auto hi = grid.indexToWorld(b.max().asVec3d() + openvdb::Vec3d(0.5));
    return {Vec3d(lo.x(), lo.y(), lo.z()), Vec3d(hi.x(), hi.y(), hi.z())};
}

}  // namespace spindrift::render::vdb
