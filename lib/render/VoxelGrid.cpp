#include "render/VoxelGrid.h"

#include "render/VoxelGridData.h"

namespace spindrift::render {

VoxelGrid::VoxelGrid(std::unique_ptr<Data> data) : data_(std::move(data)) {}

VoxelGrid::~VoxelGrid() = default;

void VoxelGrid::writeGrid(const std::filesystem::path& file, const std::string& gridName) const {
    vdb::writeGrid(file, data_->grid, gridName);
}

geometry::BoundingBox VoxelGrid::bounds() const {
    return vdb::activeWorldBounds(*data_->grid);
}

float VoxelGrid::voxelSize() const {
    return float(data_->voxel);
}

std::size_t VoxelGrid::activeVoxelCount() const {
    return data_->grid->activeVoxelCount();
}

}  // namespace spindrift::render
