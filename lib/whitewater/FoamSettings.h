#pragma once

#include "core/Dictionary.h"
#include "core/Types.h"

#include <cstdint>
#include <string>

namespace spindrift::whitewater {

/// A potential's clamping range [min, max] (Ihmsen et al. 2012, eq. 1) and its rate k.
struct PotentialLimits {
    Real min = 0;
    Real max = 1;
    Real k = 0;  ///< diffuse particles per second at full potential (k_ta, k_wc)
};

/// What happens to a diffuse particle that leaves the domain box.
enum class OutsidePolicy { kill, clamp };
/// Which particles the particle budget removes first.
enum class BudgetPolicy { shortestLifetime, oldest };

/// The settings of sphFoam, `system/foamDict` (see etc/foamDict for an annotated example and
/// docs/sphFoam.md for the mapping to SPlisHSPlasH's FoamGenerator options).
///
/// | key | meaning | required | default |
/// |---|---|---|---|
/// | seed | random stream; the same seed gives the same output | no | 1 |
/// | subSteps | advection steps per fluid output interval | no | 1 |
/// | foamScale | global multiplier of the number generated | no | 1 |
/// | trappedAir {min max k} | tau_ta range, k_ta (1/s) | no | 5 20 4000 |
/// | waveCrest {min max k minCosine} | tau_wc range, k_wc (1/s), v.n threshold | no | 2 8 50000 0.6 |
/// | kineticEnergy {min max} | tau_k range (J) | no | 5 50 |
/// | lifetime | (min max) lifetime of a new particle (s) | no | (2 5) |
/// | sprayNeighbours | fewer fluid neighbours than this: spray | no | 6 |
/// | bubbleNeighbours | more fluid neighbours than this: bubble | no | 20 |
/// | spray {drag} | linear air drag of spray (1/s) | no | 0 |
/// | bubble {buoyancy drag} | k_b, k_d (section 4) | no | 2 0.8 |
/// | domain {min max outside} | box (m); outside: kill or clamp | no | unbounded |
/// | maxParticles | particle budget | no | 10000000 |
/// | budgetPolicy | shortestLifetime or oldest: removed first | no | shortestLifetime |
/// | particleSpacing | fluid spacing (m) | no | constant/particleProperties |
/// | support | kernel support H (m) | no | system/sphSchemes, else 2 spacings |
/// | restDensity | kg/m^3, for the particle mass | no | constant/fluidProperties |
struct FoamSettings {
    std::uint64_t seed = 1;
    int subSteps = 1;
    Real foamScale = 1;
    PotentialLimits trappedAir{5, 20, 4000};
    PotentialLimits waveCrest{2, 8, 50000};
    Real minCosine = Real(0.6);  ///< delta^vn of eq. 7: wave crests only where v.n >= this
    PotentialLimits kineticEnergy{5, 50, 0};
    Real lifetimeMin = 2;
    Real lifetimeMax = 5;
    int sprayNeighbours = 6;
    int bubbleNeighbours = 20;
    Real sprayDrag = 0;
    Real buoyancy = 2;
    Real bubbleDrag = Real(0.8);
    bool bounded = false;
    Vec3 domainMin = Vec3::Constant(-1e30f);
    Vec3 domainMax = Vec3::Constant(1e30f);
    OutsidePolicy outside = OutsidePolicy::kill;
    std::int64_t maxParticles = 10'000'000;
    BudgetPolicy budgetPolicy = BudgetPolicy::shortestLifetime;
    Real particleSpacing = 0;  ///< 0: not given
    Real support = 0;          ///< 0: not given
    Real restDensity = 0;      ///< 0: not given

    /// Reads the table above from `d` (every key optional), checking each value; the caller
    /// calls d.reportUnused().
    static FoamSettings read(const Dictionary& d);
};

}  // namespace spindrift::whitewater
