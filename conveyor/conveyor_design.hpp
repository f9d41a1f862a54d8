#pragma once
// One troughed belt conveyor, described once: the belt, the three-roll idler station, the
// operating point and the bulk it carries. The scenes (trough, slice), the analytic baselines
// (`beltlab estimate`), the training runs, the reduced model and the designer all read a design
// through this type; its TOML form is the key table of design_keys.hpp, whose key paths are the
// trough scene's own (trough.idler_spacing, belt.Ex, bulk.fill, ...), so that a scene file, a rig
// file and a design file say the same thing the same way.
//
// Rig of the defaults: Hettler's test rig with grit as seed 001 (Dratt, Katterfeld, Wheeler,
// bulk solids handling 35 (2015) no. 3, section 2.1) gives it: B = 800 mm fabric belt,
// lT = 1 m, troughing angle 36 deg, rolls 108 x 315 mm, Fpre 10 kN, grit of 1400 kg/m3, internal
// friction 40 deg, wall friction 27 deg, dynamic angle of repose 15 deg.
#include <string>
#include <vector>

#include "baselines/din_sag.hpp"
#include "baselines/hettler_flexure.hpp"
#include "baselines/krause_hettler.hpp"
#include "baselines/trough_cross_section.hpp"

namespace beltlab::conveyor {

struct DesignKey;  // design_keys.hpp

/// The belt as the full model's orthotropic shell sees it (docs/fem.md) and as a belt catalogue
/// gives it (membrane moduli are per thickness: modulus per width = E t).
struct Belt {
  double width_m = 0.8;                  // B
  double thickness_m = 0.01;             // t, carcass and covers
  double density_kg_m3 = 1150.0;         // mean density: mass per area / thickness
  double Ex_Pa = 6.3e8;                  // membrane modulus along the belt (carcass)
  double Ey_Pa = 2.0e8;                  // membrane modulus across the belt
  double Gxy_Pa = 3.0e7;                 // in-plane shear modulus
  double vxy = 0.3;                      // major Poisson ratio
  double Dx_N_m = 5.0;                   // bending stiffness per width, along the belt
  double Dy_N_m = 3.0;                   // transverse bending stiffness per length
  double Dxy_N_m = 1.0;                  // torsional stiffness
  double kelvin_voigt_time_s = 0.0;      // stiffness-proportional damping of the rubber
  double top_cover_m = 0.004;            // carrying-side cover thickness
  double bottom_cover_m = 0.002;         // pulley-side cover: the one indented by the rolls
  double rated_tension_N_per_m = 6.3e5;  // nominal breaking strength per width (EP 630: 630 N/mm)

  double mass_per_area_kg_m2() const { return density_kg_m3 * thickness_m; }
  /// m'_B, kg/m.
  double mass_per_length_kg_m() const { return mass_per_area_kg_m2() * width_m; }
};

/// The three-roll troughed idler station (three rolls of one length) and its spacing.
struct IdlerStation {
  double idler_spacing_m = 1.0;       // lT
  double troughing_angle_deg = 36.0;  // lambda, of the side rolls
  double roll_diameter_m = 0.108;
  double roll_length_m = 0.315;  // each of the three rolls (bearing span)
  double roll_edge_radius_m = 0.005;
  double roll_gap_m = 0.01;  // between the centre roll's end and a side roll's

  /// Stations per metre of conveyor (carrying side), 1/m.
  double stations_per_m() const { return 1.0 / idler_spacing_m; }
};

struct Operation {
  double pretension_N = 10000.0;  // Fpre, the belt tension at the stations
  double belt_speed_m_s = 0.0;    // v (the trough scene's default: a belt at rest)
  double gravity_m_s2 = 9.81;
};

struct Bulk {
  double bulk_density_kg_m3 = 1400.0;
  double internal_friction_angle_deg = 40.0;  // phi (Krause-Hettler's K)
  double wall_friction_angle_deg = 27.0;      // delta, against the belt's top cover
  double surcharge_angle_deg = 15.0;          // beta, the dynamic angle of repose (DIN 22101)
  double fill = 1.0;         // bulk as a fraction of the full DIN 22101 cross section
  double free_edge_m = 0.0;  // unloaded belt along each edge; 0: DIN 22101, 0.05 B + 0.025 m
};

/// What the analytic baselines (baselines/) need of a design, derived in one place.
struct BaselineInputs {
  /// Krause-Hettler at the full DIN 22101 cross section (fill 1), bulk-induced loads plus the
  /// belt's weight, passive state: the trough scene's comparison.
  baselines::KrauseHettlerInput krause_hettler;
  baselines::TroughCrossSection cross_section;  // the full DIN 22101 section
  double belt_weight_N_per_m = 0;               // q_belt = m'_B g
  double bulk_weight_N_per_m = 0;               // q_bulk = rho g A fill
  double idler_spacing_m = 0, pretension_N = 0, belt_speed_m_s = 0;

  double belt_weight_per_span_N() const { return belt_weight_N_per_m * idler_spacing_m; }  // F_B
  double bulk_weight_per_span_N() const { return bulk_weight_N_per_m * idler_spacing_m; }  // F_L
};

struct ConveyorDesign {
  Belt belt;
  IdlerStation station;
  Operation operation;
  Bulk bulk;

  /// False, and why (naming the key of design_keys.hpp and the allowed range), when the design
  /// cannot be a troughed conveyor: a value out of its range, a belt narrower than the centre
  /// roll or wider than the three rolls, a bulk section that does not fit, vxy^2 >= Ex/Ey, wall
  /// friction above internal friction, a pretension not above m'_B v^2.
  bool IsValid(std::string* why) const;

  /// The DIN 22101 geometry of the station and the loaded belt (baselines/).
  baselines::TroughGeometry trough_geometry() const;
  /// The inputs of every baseline. Throws InputError for an invalid design.
  BaselineInputs to_baseline_inputs() const;
  /// The same for a design that differs from a valid one only in the keys `changed` (a batch
  /// of designs about one base: the reduced model's): only their ranges are checked again, and
  /// every check that joins keys is made. For any other design, to_baseline_inputs().
  BaselineInputs to_baseline_inputs(const std::vector<const DesignKey*>& changed) const;

 private:
  // changed null: every key's range checked.
  BaselineInputs to_baseline_inputs_checked(const std::vector<const DesignKey*>* changed) const;
};

/// DIN 22101 sag of a design at its pretension: (q_belt + q_bulk) lT^2 / (8 Fpre).
baselines::DinSag din_sag(const BaselineInputs& inputs);
/// Hettler's flexure resistance (belt + bulk) per idler spacing at the design's pretension and
/// speed, eqs. (3)-(4) of seed 001 with F_B, F_L over lT (baselines/hettler_flexure.hpp), N.
double hettler_flexure_resistance_N(const BaselineInputs& inputs);

/// Hettler's flexure resistance at a design point, N per idler spacing: the baseline the full
/// model's bulk flexure resistance is compared with (seed 001 figs. 9-10; the trough study and the
/// slice scene).
struct HettlerFlexure {
  double total_N = 0;  // belt + bulk, eq. (4) (hettler_flexure_resistance_N)
  double bulk_N = 0;   // its bulk share by DIN 22101's split 18 : 5 (seed 001 section 2.3)
  double belt_N() const { return total_N - bulk_N; }
};
HettlerFlexure hettler_flexure(const BaselineInputs& inputs);
HettlerFlexure hettler_flexure(const ConveyorDesign& design);

}  // namespace beltlab::conveyor
