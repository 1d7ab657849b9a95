#pragma once

#include "core/Registry.h"
#include "core/Types.h"
#include "surface/ParticleGrid.h"
#include "surface/SimdFloat.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace spindrift::surface {

/// The settings every scalar field takes, named so that splashsurf's map one to one:
/// `particleRadius` (-r), `smoothingLength` (-l, in particle radii; the kernel's compact
/// support is twice that, as in splashsurf) and `cubeSize` (-c, in particle radii).
struct FieldSettings {
    double particleRadius = 0.025;  ///< r, m
    double smoothingLength = 2.0;   ///< l, multiples of r; kernel support h = 2 l r
    double cubeSize = 0.5;          ///< c, multiples of r; grid cell = c r
    /// Kernel compact support radius h = 2 l r, m.
    double kernelRadius() const { return 2.0 * smoothingLength * particleRadius; }
    /// Grid cell edge, m.
    double cellSize() const { return cubeSize * particleRadius; }
};

/// A box of vertices of the global grid lattice: vertex (i, j, k), 0 <= i < count[0], ...,
/// is the global vertex first + stride * (i, j, k), at cellSize * (global index) from the
/// ParticleGrid origin. The fine blocks use stride 1, the coarse lattice stride = block size.
struct LatticePatch {
    std::array<int, 3> first{};
    std::array<int, 3> count{};
    int stride = 1;
    int size() const { return count[0] * count[1] * count[2]; }
};

/// Per-thread working memory for ScalarField::evaluate, reused from call to call so that the
/// hot loop allocates nothing once warm.
struct FieldScratch {
    std::vector<float> vx, vy, vz;          ///< vertex positions, padded
    std::vector<float> p[12];               ///< gathered per-candidate data
    std::vector<float> acc[16];             ///< per-vertex accumulators
    std::vector<std::uint32_t> candidates;  ///< sorted indices
};

/// An implicit function of the particles, sampled on the grid lattice: the value g at a
/// vertex is negative inside the fluid and positive outside, zero on the surface. Fields whose
/// natural quantity grows inwards (a density: the colour field, metaballs, anisotropic
/// kernels) report g = iso - f; distance fields (Zhu-Bridson, Solenthaler) g = phi - iso.
///
/// Life cycle: create (Register.cpp, by keyword), prepare() once per particle set (densities,
/// smoothed centres, anisotropy), then evaluate() many times from worker threads.
///
/// evaluate() sums the contributions of the candidate particles in ascending sorted order, one
/// vertex per SIMD lane, each lane accumulating in candidate order; a candidate outside the
/// support adds exactly zero. A vertex therefore gets the same bits whichever patch it is
/// evaluated in, as long as every particle that reaches it is a candidate of that patch. The
/// narrow band relies on this where blocks share faces.
class ScalarField {
public:
    explicit ScalarField(const FieldSettings& settings, double isoValue);
    virtual ~ScalarField() = default;
    ScalarField(const ScalarField&) = delete;
    ScalarField& operator=(const ScalarField&) = delete;

    /// The keyword it was selected by (`colourField`, ...).
    virtual std::string type() const = 0;
    /// Per-particle precomputation over the sorted particles (their cells are the blocks).
    virtual void prepare(const ParticleGrid& grid) = 0;
    /// Farthest distance at which a particle changes the field, m; before prepare() an upper
    /// bound (the grid's margin is sized with it). The kernel radius unless a field says
    /// otherwise.
    virtual double reach() const { return settings_.kernelRadius(); }
    /// Values g at the vertices of `patch` into out[patch.size()], x fastest, then y, z.
    virtual void evaluate(const ParticleGrid& grid,
                          const LatticePatch& patch,
                          FieldScratch& scratch,
                          float* out) const = 0;
    /// g where no particle reaches (> 0: outside): iso for the density-like fields.
    virtual float farValue() const { return static_cast<float>(iso_); }
    /// The fog density in [0, 1] (1 inside) that g stands for, for the `density` volume.
    virtual float fog(float g) const = 0;

    const FieldSettings& settings() const { return settings_; }
    double isoValue() const { return iso_; }

protected:
    /// Fills scratch.vx/vy/vz with the patch's vertex positions relative to the grid origin,
    /// padded with copies of the last vertex to a multiple of `multiple` (of simdLanes);
    /// returns that count.
    int latticePositions(const LatticePatch& patch,
                         FieldScratch& scratch,
                         int multiple = simdLanes) const;
    /// Sorted indices (ascending) of the particles within `radius` of the patch's bounding box
    /// into scratch.candidates.
    void gatherCandidates(const ParticleGrid& grid,
                          const LatticePatch& patch,
                          double radius,
                          FieldScratch& scratch) const;
    /// The positions of scratch.candidates (relative to the grid origin) into scratch.p[0..2],
    /// in candidate order, and `extra` (per sorted particle) into scratch.p[3] when given.
    /// Returns the candidate count.
    int candidatePositions(const ParticleGrid& grid,
                           FieldScratch& scratch,
                           const float* extra = nullptr) const;
    /// SPH particle volumes V_i = m / rho_i with rho_i = sum_j m W(x_i - x_j, h) (the
    /// cubic spline, self included), in sorted order, as the colour field of Mueller et al.
    /// (2003) weights them. Returned as a_i = V_i * 8 / (pi h^3): the factor of w(q).
    std::vector<float> kernelWeightedVolumes(const ParticleGrid& grid, double h) const;

    FieldSettings settings_;
    double iso_;
};

/// The scalar fields by keyword (`field { type colourField; ... }` in surfaceDict), filled
/// once by registerScalarFields.
Registry<ScalarField, const FieldSettings&>& scalarFields();

/// Adds metaballs, colourField, zhuBridson, solenthaler and anisotropic to `registry`
/// (Register.cpp). Each creator reads its own keys from the `field` dictionary.
void registerScalarFields(Registry<ScalarField, const FieldSettings&>& registry);

}  // namespace spindrift::surface
