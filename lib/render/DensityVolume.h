#pragma once

#include "core/Types.h"
#include "render/VoxelGrid.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>

namespace spindrift::render {

class Environment;

/// How a density grid turns into light: coefficients per unit density, so that the medium at
/// density rho has absorption `absorption * rho`, scattering `scattering * rho` (1/m) and
/// emits `emission * rho`.
struct VolumeSettings {
    Vec3f absorption = Vec3f(2.0f, 2.0f, 2.0f);  ///< 1/m per unit density
    Vec3f scattering = Vec3f(8.0f, 8.0f, 8.0f);  ///< 1/m per unit density (isotropic phase)
    Vec3f emission = Vec3f::Zero();              ///< radiance per m per unit density
    float stepSize = 0.0f;                       ///< march step, m; 0: one voxel
    float cutoff = 0.005f;  ///< stop once the transmittance of every channel is below this
    bool jitter = true;     ///< offset each ray's first step by a random fraction of a step
    bool shadows = true;    ///< attenuate the sun inside the medium (cached per frame)
    /// Where the medium is thin, the march lengthens its step up to this many times stepSize
    /// (powers of two), as long as a step's optical depth stays below `thinStepDepth`
    /// (bounded with the densest voxel of the 24^3 voxels around); 1: every step stepSize.
    int maxStepFactor = 4;
    float thinStepDepth = 0.2f;  ///< largest optical depth of a lengthened step
    /// Transmittance-cache cell size in voxels; 0 picks 1, or more so that the cache stays
    /// under 2^24 cells.
    int shadowCellVoxels = 0;
};

/// A density grid (OpenVDB FloatGrid `density` written by sphSurface) rendered as an emission-
/// absorption medium with single scattering of the sun (Ihmsen et al. 2014, section 7.4; the
/// volume rendering equation as in Max 1995, "Optical models for direct volume rendering").
///
/// Along a ray, the radiance is integrated front to back in jittered steps of `stepSize`, with
/// the density trilinear (OpenVDB's BoxSampler):
///   L += T * S / sigma_t * (1 - exp(-sigma_t dt)),   T *= exp(-sigma_t dt),
/// exact for a piecewise-constant medium, with the source
///   S = rho (emission + scattering (E_sun T_sun(x) / (4 pi) + mean sky radiance)),
/// and the march stops when T drops below `cutoff`. T_sun, the transmittance toward the sun, is
/// not marched per sample (as OpenVDB's vdb_render does) but read from a cache built once per
/// frame (`prepare`) by a slice sweep along the sun's dominant axis: optical depth tau(x) =
/// tau(x') + dt (rho(x) + rho(x')) / 2 with x' one slice upstream, bilinear within the slice (the
/// sweep of Kniss et al. 2003 and of slice-based volume shadows).
///
/// Grids up to 2^24 voxels in their box (the cache then has a node per voxel) are marched through
/// a dense per-frame copy: density and T_sun (for grey media; else tau) interleaved per voxel, so
/// a step is one trilinear stencil, with empty space left by bricks of 8^3 voxels, a whole cube of
/// empty bricks at a time (a distance map over the bricks: Cohen and Sheffer 1994, "proximity
/// clouds"). Where the medium is thin the step lengthens to up to `maxStepFactor` steps, while
/// its optical depth (bounded by the densest voxel of the brick and its neighbours) stays below
/// `thinStepDepth`; each lengthened step is sampled at the same jitter fraction of its length,
/// so the optical depth stays an unbiased estimate. Larger grids use the tree and OpenVDB's
/// VolumeRayIntersector (leaf-node spans of active voxels, dilated by one voxel for the
/// trilinear footprint) with steps of `stepSize`.
///
/// OpenVDB stays in the translation units: DensityVolume.cpp, ShadowCache.cpp (the cache of
/// T_sun) and VoxelGrid.cpp.
class DensityVolume : public VoxelGrid {
public:
    /// Reads grid `gridName` (a FloatGrid) from a .vdb file, or from a folder's
    /// `<gridName>.vdb` or else the first of its `*.vdb` files that holds the grid. Throws
    /// spindrift::Error naming the file and the grid when it is missing, not a float grid, empty,
    /// or has non-uniform voxels.
    static std::unique_ptr<DensityVolume> read(const std::filesystem::path& file,
                                               const std::string& gridName = "density");

    /// A grid from dense samples: `values` (dims[0] * dims[1] * dims[2], x fastest), voxel
    /// (i, j, k) centred at origin + voxelSize * (i, j, k) (m). Values <= 0 stay inactive.
    static std::unique_ptr<DensityVolume> fromDense(const Vec3f& origin,
                                                    float voxelSize,
                                                    const std::array<int, 3>& dims,
                                                    std::span<const float> values);

    ~DensityVolume();

    /// Writes the grid as `gridName` to a .vdb file (atomically: temporary + rename).
    void write(const std::filesystem::path& file, const std::string& gridName = "density") const;

    /// Sets the optical settings and, when shadows are on, builds the sun transmittance cache
    /// for `environment`'s sun. Call once per frame before `integrate`.
    void prepare(const VolumeSettings& settings, const Environment& environment);

    /// Integrates along the ray origin + t dir (dir unit, m) for t in [0, tMax]. `u` in [0, 1)
    /// is the jitter of the first step. Returns the in-scattered and emitted radiance `L` and
    /// the transmittance `T` (per channel); `samples` is incremented by the density samples
    /// taken. Thread safe after `prepare`.
    void integrate(const Vec3f& origin,
                   const Vec3f& dir,
                   float tMax,
                   float u,
                   Vec3f& L,
                   Vec3f& T,
                   std::int64_t& samples) const;

    /// Density at world point p, trilinear (OpenVDB's BoxSampler, with a fast path inside a
    /// leaf); 0 far away.
    float density(const Vec3f& p) const;

    /// Transmittance toward the sun at world point p, per channel (ones without shadows or
    /// outside the volume). Thread safe after `prepare`.
    Vec3f sunTransmittance(const Vec3f& p) const;

    /// Seconds the last `prepare` spent building the shadow cache.
    double prepareSeconds() const;

private:
    struct Impl;
    explicit DensityVolume(std::unique_ptr<Impl> impl);
    Impl& impl();
    const Impl& impl() const;
};

}  // namespace spindrift::render
