#pragma once

// The OpenVDB side of a VoxelGrid: included by the translation units that build or march
// grids (an OpenVDB compile each), never by a header.

#include "core/Types.h"
#include "geometry/OpenVdb.h"
#include "render/VoxelGrid.h"

#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/RayIntersector.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <span>

namespace spindrift::render {

using VdbIntersector = openvdb::tools::VolumeRayIntersector<openvdb::FloatGrid>;
using VdbRay = openvdb::math::Ray<double>;
using VdbAccessor = openvdb::FloatGrid::ConstUnsafeAccessor;
using VdbLeaf = openvdb::FloatTree::LeafNodeType;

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

/// Trilinear interpolation at index position x, the value of OpenVDB's BoxSampler, read
/// straight from the leaf's voxel buffer when the 2x2x2 stencil lies inside one leaf (for
/// (7/8)^3 of the positions), else through BoxSampler. Without a leaf there, the stencil
/// lies in one tile (or the background) and has its constant value.
inline float trilinear(VdbAccessor& acc, const openvdb::Vec3d& x) {
    const openvdb::Coord ijk(int(std::floor(x.x())), int(std::floor(x.y())),
                             int(std::floor(x.z())));
    const int lx = ijk.x() & int(VdbLeaf::DIM - 1);
    const int ly = ijk.y() & int(VdbLeaf::DIM - 1);
    const int lz = ijk.z() & int(VdbLeaf::DIM - 1);
    if (lx == int(VdbLeaf::DIM - 1) || ly == int(VdbLeaf::DIM - 1) || lz == int(VdbLeaf::DIM - 1)) {
        return openvdb::tools::BoxSampler::sample(acc, x);
    }
    const VdbLeaf* leaf = acc.probeConstLeaf(ijk);
    if (!leaf) {
        return acc.getValue(ijk);
    }
    const float* v = leaf->buffer().data() + ((lx << 6) | (ly << 3) | lz);
    const float fx = float(x.x() - ijk.x());
    const float fy = float(x.y() - ijk.y());
    const float fz = float(x.z() - ijk.z());
    // Offsets: +1 in z, +8 in y, +64 in x (LeafNode::coordToOffset).
    const float c00 = v[0] + fz * (v[1] - v[0]);
    const float c01 = v[8] + fz * (v[9] - v[8]);
    const float c10 = v[64] + fz * (v[65] - v[64]);
    const float c11 = v[72] + fz * (v[73] - v[72]);
    const float c0 = c00 + fy * (c01 - c00);
    const float c1 = c10 + fy * (c11 - c10);
    return c0 + fx * (c1 - c0);
}

}  // namespace spindrift::render
