#pragma once

// The one header that hands OpenVDB's types to the rest of the suite: its start-up, its
// .vdb files (read, find, write), and the bridge to SignedDistanceGrid. Including it costs
// an OpenVDB compile, so only the translation units that work on grids do (the level-set
// and density-volume marches of sphRender, sphSurface's VDB output).

#include "geometry/BoundingBox.h"
#include "geometry/SignedDistanceGrid.h"

#include <openvdb/openvdb.h>

#include <filesystem>
#include <string>

namespace spindrift::vdb {

/// openvdb::initialize(), once per process, whoever asks first.
void initialize();

/// Reads FloatGrid `name` from `file`, which must hold it with uniform cubic voxels and
/// some active ones. `hint` says what writes the file ("run sphSurface"), for the error
/// when it is missing. Throws spindrift::Error naming the file and the grid.
openvdb::FloatGrid::Ptr readFloatGrid(const std::filesystem::path& file,
                                      const std::string& name,
                                      const std::string& hint);

/// The file that holds grid `name`: `path` itself when it is a file; for a folder,
/// `<folder>/<name>.vdb` when it exists, else the first `*.vdb` in it (by name) that has the
/// grid. Throws spindrift::Error naming the folder, the grid and `hint` when none has it.
std::filesystem::path findGridFile(const std::filesystem::path& path,
                                   const std::string& name,
                                   const std::string& hint);

/// Writes `grids` (with `fileMetadata`) to `file` atomically (an AtomicFile, its folder
/// created): Blender, Houdini and the next application see the old file or the whole new
/// one. Throws spindrift::Error naming the file.
void writeGrids(const std::filesystem::path& file,
                const openvdb::GridPtrVec& grids,
                const openvdb::MetaMap& fileMetadata = openvdb::MetaMap());

/// Writes `grid` alone, named `name`, as writeGrids does; `grid` itself keeps its name (a
/// shallow copy is renamed).
void writeGrid(const std::filesystem::path& file,
               const openvdb::GridBase::Ptr& grid,
               const std::string& name);

/// The world box covered by the active voxels of `grid`, each voxel a cube around its
/// centre (hence the half voxel on both sides).
geometry::BoundingBox activeWorldBounds(const openvdb::FloatGrid& grid);

}  // namespace spindrift::vdb

namespace spindrift::geometry {

/// The OpenVDB level set inside a SignedDistanceGrid, for code that works on the grid itself
/// (ray marching it in sphRender).
openvdb::FloatGrid::ConstPtr openvdbGrid(const SignedDistanceGrid& grid);

/// Wraps an existing OpenVDB level set (class GRID_LEVEL_SET, background = band width).
SignedDistanceGrid fromOpenvdb(openvdb::FloatGrid::Ptr grid);

}  // namespace spindrift::geometry
