#pragma once
// Idler loads of a three-roll troughed station after Krause and Hettler (1974): the bulk pressure
// on the belt in the cross section from an extended Coulomb (earth-pressure) theory, integrated
// over the middle part (centre roll) and the side parts (side rolls).
//
// Sources. Krause, F., Hettler, W.: Die Belastung der Tragrollen von Gurtbandfoerderern mit
// dreiteiligen Tragrollenstationen infolge Foerdergut ..., Wiss. Z. TH Magdeburg 18 (1974) 6/7,
// 667-674, as summarised by seed 001 (Dratt, Katterfeld, Wheeler, bulk solids handling 35 (2015)
// no. 3, sections 1.1-1.2 and eq. 2) and ../shared/DESIGN.md section 8. The original paper and its
// reviews (Wheeler, PhD thesis, Newcastle 2003; Kalff, TU Delft report 2017.TEL.1608) could not be
// read here, so the published form of the pressure distribution is NOT reproduced; what follows is
// derived from the theory as DESIGN.md states it, with every assumption named:
//
//  1. Cross section: DIN 22101 (trough_cross_section.hpp). Depth of bulk above the belt h(y).
//  2. Vertical stress from the overburden, sigma_v = rho g h; lateral stress sigma_h = K sigma_v,
//     the two principal (Rankine), K from the stress state (lateral_stress_ratio.hpp).
//  3. On a side belt (inclined at lambda) Cauchy's formula gives the normal pressure and the shear
//       p_n = sigma_v (cos^2 lambda + K sin^2 lambda)
//       tau = sigma_v (1 - K) sin lambda cos lambda        (> 0: the bulk drags the belt
//       down-slope)
//     and the wall friction against the belt caps the shear, |tau| <= tan(delta) p_n.
//  4. Centre roll: the overburden of the middle part, corrected by what the side parts carry in
//     excess of their own overburden where the wall friction caps the shear, so that the roll
//     forces balance the bulk weight over lT exactly:
//       F_middle + 2 (F_side cos lambda + F_axial sin lambda) = rho g A lT.
//     (Without the cap, p_n cos lambda + tau sin lambda = sigma_v cos lambda: each side roll then
//     carries exactly its own overburden and K only changes how it splits into normal and shear.)
//  5. Roll gap: the belt bends in the middle of the gap; the strip over a half gap loads the
//     adjacent roll's end (the side roll's inner bearing).
//  6. Side roll bearings: lever rule over the roll length with the normal line load p_n lT
//     (roll_bearing_forces.hpp); inner bearing = the end next to the centre roll. The shear is an
//     axial load on the side roll and is reported apart.
// Default state: passive, because the station sees the belt closing (seed 001 section 1.1); it is
// also the state that reproduces seed 001's comparison, in which Krause-Hettler's load ratio is
// much smaller, and its side-roll inner bearing load higher, than the coupled model's.
//
// Loads are bulk-induced unless include_belt_weight (seed 001 compares bulk-induced loads:
// "normal load on the middle idler according to [1]"); with it, the belt's weight on each roll
// (normal and down-slope parts) is added.
#include <cmath>

#include "lateral_stress_ratio.hpp"
#include "trough_cross_section.hpp"

namespace beltlab::baselines {

struct BulkProperties {
  double bulk_density_kg_m3 = 1400.0;         // rho
  double internal_friction_angle_deg = 40.0;  // phi
  double wall_friction_angle_deg = 27.0;      // delta, bulk against the belt cover
};

struct KrauseHettlerInput {
  TroughGeometry trough;
  BulkProperties bulk;
  double idler_spacing_m = 1.0;  // lT
  StressState stress_state = StressState::Passive;
  double lateral_stress_ratio = NAN;  // K; only with StressState::Custom, in (0, 50]
  bool include_belt_weight = false;
  double belt_mass_per_area_kg_m2 = 0;  // needed with include_belt_weight
  double gravity_m_s2 = 9.81;
};

struct KrauseHettlerLoads {
  TroughCrossSection section;
  double lateral_stress_ratio = 0;        // K used
  double bulk_weight_per_length_n_m = 0;  // rho g A
  double bulk_weight_n = 0;               // over lT
  double belt_weight_n = 0;               // over lT (0 unless included)
  double middle_load_n_per_m = 0;         // normal load per length of belt, centre roll
  double side_load_n_per_m = 0;           // normal load per length of belt, one side roll
  double middle_roll_normal_n = 0;        // F_middle = middle load x lT (seed 001: F_F2N)
  double side_roll_normal_n = 0;          // F_side (each side roll; seed 001: F_F1N)
  double side_roll_axial_n = 0;           // along the side roll axis, > 0 towards the centre roll
  double load_ratio = 0;                  // zeta = F_middle / F_side (seed 001 eq. 2)
  double side_inner_bearing_n = 0;        // radial, end next to the centre roll
  double side_outer_bearing_n = 0;        // radial, outer end
  double wall_shear_ratio = 0;        // |tau_Rankine| / p_n: the friction coefficient K would need
  bool wall_friction_capped = false;  // wall_shear_ratio > tan(delta): shear capped (step 3)
};

/// Checks the input (InputError naming the parameter and range) and computes the loads.
KrauseHettlerLoads krause_hettler_loads(const KrauseHettlerInput& in);
/// The same with the cross section of in.trough given (trough_cross_section(in.trough)): a
/// caller that has it already saves its trigonometry.
KrauseHettlerLoads krause_hettler_loads(const KrauseHettlerInput& in,
                                        const TroughCrossSection& section);

}  // namespace beltlab::baselines
