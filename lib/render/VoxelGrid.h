#pragma once

#include "geometry/BoundingBox.h"

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>

namespace spindrift::render {

/// An OpenVDB float grid with uniform voxels, as a DensityVolume or a LevelSetSurface wraps
/// one: what either tells about its grid, and writing it. OpenVDB stays out of the headers
/// that include this one: the grid lives in VoxelGrid::Data (render/VoxelGridData.h), which
/// only the translation units that build or march grids include.
class VoxelGrid {
public:
    /// World bounds of the active voxels (m), voxel size (m), active voxel count.
    geometry::BoundingBox bounds() const;
    float voxelSize() const;
    std::size_t activeVoxelCount() const;

protected:
    struct Data;
    explicit VoxelGrid(std::unique_ptr<Data> data);
    ~VoxelGrid();
    VoxelGrid(const VoxelGrid&) = delete;
    VoxelGrid& operator=(const VoxelGrid&) = delete;

    /// Writes the grid as `gridName` to a .vdb file, atomically (temporary + rename).
    void writeGrid(const std::filesystem::path& file, const std::string& gridName) const;

    Data& data() { return *data_; }
    const Data& data() const { return *data_; }

private:
    std::unique_ptr<Data> data_;
};

}  // namespace spindrift::render
