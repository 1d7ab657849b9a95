#pragma once

// Part of DensityVolume, for its translation unit (and this cache's): it speaks OpenVDB.

#include "core/Types.h"
#include "render/VoxelGridData.h"

#include <array>
#include <cstddef>
#include <memory>

namespace spindrift::render {

/// DensityVolume's per-frame cache of the sun's light through the medium. On nodes
/// lo + cell (i, j, k) in index space, over the grid's active box padded by a voxel, it holds
/// the density and the optical depth tau (m) toward the sun, or for grey media the sun's
/// transmittance exp(-sigma_t tau) itself, interleaved so that one trilinear stencil reads
/// both. The sun's part is a slice sweep along the sun's dominant axis: tau(x) = tau(x') +
/// dt (rho(x) + rho(x')) / 2 with x' one slice upstream, bilinear within the slice (the sweep of
/// Kniss et al. 2003 and of slice-based volume shadows).
///
/// With one node per voxel the density nodes are the grid itself, dense: DensityVolume's
/// march reads them instead of the tree, with or without the sun in them.
class ShadowCache {
public:
    struct Node {
        float rho;
        float sun;
    };

    /// The density of `grid` on nodes every `cellVoxels` voxels over index box `box`: its
    /// voxels themselves for one node per voxel, else trilinear samples. The sun is not in
    /// them until sweepSun. The nodes' memory is kept from frame to frame.
    void fill(const openvdb::FloatGrid& grid, const openvdb::CoordBBox& box, int cellVoxels);
    /// Sweeps the optical depth toward the sun (world direction `sunDirection`) through the
    /// nodes filled from `grid`. With `greySigma` > 0, the extinction per unit density of a
    /// grey medium, the nodes keep the transmittance instead.
    void sweepSun(const openvdb::FloatGrid& grid, const Vec3f& sunDirection, float greySigma);
    /// Forgets the sun (until the next sweepSun).
    void clear();

    /// Whether the nodes hold the sun's path, and whether as transmittance (else as tau).
    bool holdsSun() const { return holdsSun_; }
    bool sunIsTransmittance() const { return sunIsT_; }
    /// The cached sun value (Node::sun, trilinear) at index-space `x`; false where the path
    /// toward the sun never meets the cache (nothing in the way).
    bool sunAt(openvdb::Vec3d x, float& value) const;

    /// Nodes per axis, the index-space position of node (0, 0, 0), the nodes (x fastest).
    const std::array<int, 3>& size() const { return n_; }
    const openvdb::Vec3d& lo() const { return lo_; }
    const Node* nodes() const { return nodes_.get(); }
    std::size_t node(int i, int j, int k) const {
        return std::size_t(i) +
               std::size_t(n_[0]) * (std::size_t(j) + std::size_t(n_[1]) * std::size_t(k));
    }

private:
    void copyVoxels(const openvdb::FloatGrid& grid, const openvdb::CoordBBox& box);
    void sampleGrid(const openvdb::FloatGrid& grid);
    /// Node::sun = exp(-sigma tau) for a grey medium of extinction `sigma` per unit density.
    void storeTransmittance(float sigma);

    std::array<int, 3> n_ = {0, 0, 0};
    openvdb::Vec3d lo_{0.0};
    double cell_ = 1.0;
    std::unique_ptr<Node[]> nodes_;
    std::size_t capacity_ = 0;                   // nodes allocated
    bool holdsSun_ = false;                      // nodes hold the sun's path (shadows on)
    bool sunIsT_ = false;                        // Node::sun is the transmittance, not tau
    openvdb::Vec3d sunIndexDir_{0.0, 0.0, 1.0};  // unit, index space
};

}  // namespace spindrift::render
