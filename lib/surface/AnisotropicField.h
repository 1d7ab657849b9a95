#pragma once

#include "surface/ScalarField.h"

#include <vector>

namespace spindrift::surface {

/// Yu & Turk (2010, "Reconstructing surfaces of particle-based fluids using anisotropic
/// kernels"): the colour field with each particle's kernel stretched along its neighbourhood,
/// f(x) = sum_j V_j W(x - x_bar_j, G_j), W(r, G) = 8 / pi det(G) w(|G r|) (the cubic spline
/// shape), with
/// - smoothed centres x_bar_i = (1 - lambda) x_i + lambda x_s,i (one Laplacian smoothing
///   pass, eq. 6), x_s,i the weighted mean of the neighbours within R_s, with the weight
///   w_ij = 1 - (|x_i - x_j| / R)^3 of eq. 11 (R = R_s here, R_a below). The paper leaves
///   the smoothing support open; R_s = h moves surface particles inwards by about a
///   quarter of h, where R_a = 2h would move them by twice that;
/// - the weighted covariance C_i about the weighted mean x_w,i of the neighbours within
///   R_a (eq. 10), C = R diag(s_1 >= s_2 >= s_3) R^T
///   by Eigen's closed-form 3x3 solver;
/// - G_i = (1 / h) R diag(1 / t_k) R^T with t = k_s (s_1, max(s_2, s_1 / k_r),
///   max(s_3, s_1 / k_r)) when particle i has more than N_eps neighbours, else t = k_n
///   (eq. 15). The paper's k_s = 1400 is tied to its units; here k_s = 1 / (0.15 R_a^2),
///   which is 1 / (the covariance of a uniformly filled neighbourhood), so that G = I / h
///   inside the fluid and the kernel keeps its size. Stretches are capped at `maxStretch`,
///   which bounds how far a particle reaches;
/// - V_j = m / rho_j from the isotropic SPH density at the original positions.
///
/// Usage (surfaceDict):
/// | key | meaning | required | default |
/// |---|---|---|---|
/// | type | anisotropic | yes | |
/// | isoValue | surface threshold on f, in (0, 1) | no | 0.6 |
/// | neighbourhoodRadius | R_a in kernel radii h | no | 2 (the paper's 2h) |
/// | smoothingRadius | R_s in kernel radii h | no | 1 |
/// | smoothing | lambda | no | 0.9 |
/// | minNeighbours | N_eps | no | 25 |
/// | kr | k_r, largest axis ratio | no | 4 |
/// | kn | k_n, kernel scale of sparse particles | no | 0.5 |
/// | maxStretch | cap on t_k | no | 2.5 |
///
/// ```
/// field { type anisotropic; neighbourhoodRadius 2; smoothing 0.9; }
/// ```
class AnisotropicField : public ScalarField {
public:
    struct Parameters {
        double neighbourhoodRadius = 2.0;  ///< in h
        double smoothingRadius = 1.0;      ///< in h
        double smoothing = 0.9;            ///< lambda
        int minNeighbours = 25;            ///< N_eps
        double kr = 4.0;
        double kn = 0.5;
        double maxStretch = 2.5;
    };

    AnisotropicField(const FieldSettings& settings, double isoValue, const Parameters& p);

    std::string type() const override { return "anisotropic"; }
    void prepare(const ParticleGrid& grid) override;
    double reach() const override { return reach_; }
    void evaluate(const ParticleGrid&, const LatticePatch&, FieldScratch&, float*) const override;
    float fog(float g) const override;

    /// Per sorted particle after prepare(): smoothed centre (relative to the grid origin, m),
    /// G (xx yy zz xy xz yz, 1/m) and its largest stretch t_max.
    struct Kernel {
        float cx, cy, cz;
        float g[6];
        float amplitude;  ///< V 8 / pi det(G)
        float stretch;    ///< t_max
    };
    Kernel kernel(std::size_t sorted) const;

private:
    Parameters p_;
    double reach_ = 0;    ///< h t_max + the largest centre shift
    float maxShift_ = 0;  ///< largest |x_bar - x|
    std::vector<float> cx_, cy_, cz_, amp_, reachOf_;
    std::vector<float> g_[6];
};

}  // namespace spindrift::surface
