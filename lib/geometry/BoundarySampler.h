#pragma once

#include "core/Types.h"
#include "geometry/BoundingBox.h"
#include "geometry/Shape.h"

#include <vector>

namespace spindrift::geometry {

/// Static or rigid boundary particles after Akinci et al. 2012 ("Versatile rigid-fluid
/// coupling for incompressible SPH", eq. 4-5): particles on the surface of a solid at about
/// the fluid spacing, `layers` deep, each with a volume (a lattice cell on a flat wall, more
/// where the sampling is sparser: boundaryVolumes) and the outward normal (into the fluid).
struct BoundaryParticles {
    std::vector<Vec3d> positions;  ///< m
    std::vector<Vec3d> normals;    ///< unit, out of the solid
    std::vector<double> volumes;   ///< m^3
    std::vector<int> layer;        ///< 0 on the surface, 1.. inward

    std::size_t size() const { return positions.size(); }
};

struct BoundarySamplingOptions {
    double spacing = 1;  ///< m, about the fluid particle spacing
    int layers = 1;      ///< layer k lies on the surface moved k * spacing into the solid
    double support = 2;  ///< kernel support of the volume sum, m (default 2 * spacing)
    BoundingBox clip;    ///< particles outside are dropped (the domain plus the layers)
};

/// Samples `solid`'s surface and its inner layers (Shape::offset), drops particles outside
/// the clip box and those closer than a third of the spacing to another (where layers or
/// operands meet), and computes the volumes.
BoundaryParticles sampleBoundary(const Shape& solid, const BoundarySamplingOptions& options);

/// V_b = s^3 max(1, S_k / sum_j W(|x_b - x_j|, H)) for particle b of layer k: Akinci's
/// Shepard volume 1 / sum_j W (the survey's eq. 5; cubic spline of support H, Monaghan 1992
/// with h = H/2) scaled by S_k, the kernel sum that layer k has on a flat wall of `layers`
/// layers sampled on a cubic lattice of spacing s (flatWallKernelSum), and never below the
/// lattice cell s^3. The plain Shepard volume counts only the wall's side of the kernel, so
/// the wall's surface layer got 1.18 s^3 (two layers, H = 2s) or 1.43 s^3 (one layer), and a
/// fluid at rest on the same lattice started 1.5-4.7% over rest density along the walls,
/// which an incompressible solver throws out in its first step. With the scale a flat wall
/// has s^3 per particle, the volume the particles stand for; where the sampling is sparser
/// (convex edges and corners, uneven patches) the volume grows. A larger sum than the flat
/// wall's is the solid wrapping round the particle (a tank's inner edges), and the cell stays.
/// `layer` holds each particle's layer (0 on the surface).
std::vector<double> boundaryVolumes(const std::vector<Vec3d>& positions,
                                    const std::vector<int>& layer,
                                    double spacing,
                                    int layers,
                                    double support);

/// sum_j W(|x_b - x_j|, H) for a particle of layer `layer` (0 on the surface) of a flat wall
/// of `layers` square lattice layers of spacing s, the particle itself included.
double flatWallKernelSum(int layer, int layers, double spacing, double support);

/// The cubic spline kernel W(r) (1/m^3) of support H (m): 8 / (pi H^3) times
/// 6(q^3 - q^2) + 1 for q = r/H <= 1/2, 2 (1 - q)^3 for q <= 1, 0 beyond.
double cubicSpline(double r, double support);

}  // namespace spindrift::geometry
