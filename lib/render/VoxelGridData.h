#pragma once

// The OpenVDB side of a VoxelGrid: included by the translation units that build or march
// grids (an OpenVDB compile each), never by a header.

#include "core/Types.h"
#include "geometry/OpenVdb.h"
#include "render/VoxelGrid.h"

#include <openvdb/tools/RayIntersector.h>

#include <array>
#include <cstddef>
#include <memory>
#include <span>

namespace spindrift::render {

using VdbIntersector = openvdb::tools::VolumeRayIntersector<openvdb::FloatGrid>;
using VdbRay = openvdb::math::Ray<double>;

/// A VoxelGrid's grid, with its voxel size and OpenVDB's ray intersector over the active
/// voxels, dilated by one voxel: trilinear samples reach a voxel beyond the active ones.
struct VoxelGrid::Data {
    explicit Data(openvdb::FloatGrid::Ptr g)
        : grid(std::move(g))
        , voxel(grid->voxelSize()[0])
        , intersector(std::make_unique<VdbIntersector>(*grid, 1)) {}
    virtual ~Data() = default;  // DensityVolume's state extends it

    openvdb::FloatGrid::Ptr grid;
    double voxel = 1.0;
    std::unique_ptr<VdbIntersector> intersector;
};

/// A grid of class `gridClass` and background `background` from dense samples `values`
/// (dims[0] * dims[1] * dims[2], x fastest) of voxels centred at origin + voxelSize (i, j, k)
/// (m); `store(accessor, ijk, value)` puts each value into the grid, or leaves it out.
template <class Store>
openvdb::FloatGrid::Ptr denseFloatGrid(const Vec3f& origin,
                                       float voxelSize,
                                       const std::array<int, 3>& dims,
                                       std::span<const float> values,
                                       float background,
                                       openvdb::GridClass gridClass,
                                       Store store) {
    auto grid = openvdb::FloatGrid::create(background);
    auto xform = openvdb::math::Transform::createLinearTransform(voxelSize);
    xform->postTranslate(openvdb::Vec3d(origin.x(), origin.y(), origin.z()));
    grid->setTransform(xform);
    grid->setGridClass(gridClass);
    auto acc = grid->getAccessor();
    for (int k = 0; k < dims[2]; ++k) {
        for (int j = 0; j < dims[1]; ++j) {
            for (int i = 0; i < dims[0]; ++i) {
                store(
                    acc, openvdb::Coord(i, j, k),
                    values[std::size_t(i) + std::size_t(dims[0]) * (j + std::size_t(dims[1]) * k)]);
            }
        }
    }
    return grid;
}

}  // namespace spindrift::render
