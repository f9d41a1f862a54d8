#include "krause_hettler.hpp"

#include <algorithm>
#include <cmath>

#include "input_checks.hpp"
#include "roll_bearing_forces.hpp"

namespace beltlab::baselines {

namespace {

void check(const KrauseHettlerInput& in) {
  require_in_range("bulk_density_kg_m3", in.bulk.bulk_density_kg_m3, 0.0, 2e4, "kg/m3", true);
  require_in_range("internal_friction_angle_deg", in.bulk.internal_friction_angle_deg, 0.0, 90.0,
                   "deg", true, true);
  // Wall friction beyond internal friction would shear the bulk, not slide it on the belt.
  require_in_range("wall_friction_angle_deg", in.bulk.wall_friction_angle_deg, 0.0,
                   in.bulk.internal_friction_angle_deg,
                   "deg (at most the internal friction angle)");
  require_in_range("idler_spacing_m", in.idler_spacing_m, 0.0, 10.0, "m", true);
  require_in_range("gravity_m_s2", in.gravity_m_s2, 0.0, 100.0, "m/s2", true);
  if (in.include_belt_weight)
    require_in_range("belt_mass_per_area_kg_m2", in.belt_mass_per_area_kg_m2, 0.0, 500.0, "kg/m2",
                     true);
}

}  // namespace

KrauseHettlerLoads krause_hettler_loads(const KrauseHettlerInput& in) {
  return krause_hettler_loads(in, trough_cross_section(in.trough));
}

KrauseHettlerLoads krause_hettler_loads(const KrauseHettlerInput& in,
                                        const TroughCrossSection& section) {
  check(in);
  KrauseHettlerLoads r;
  r.section = section;
  const TroughCrossSection& c = r.section;
  if (in.stress_state == StressState::Custom) {
    if (!std::isfinite(in.lateral_stress_ratio))
      throw InputError("stress_state = custom needs lateral_stress_ratio (K) in (0, 50]");
    require_in_range("lateral_stress_ratio", in.lateral_stress_ratio, 0.0, 50.0, "-", true);
    r.lateral_stress_ratio = in.lateral_stress_ratio;
  } else {
    r.lateral_stress_ratio =
        lateral_stress_ratio(in.stress_state, in.bulk.internal_friction_angle_deg);
  }
  const double K = r.lateral_stress_ratio, lT = in.idler_spacing_m;
  const double gamma = in.bulk.bulk_density_kg_m3 * in.gravity_m_s2;  // N/m3
  const double sl = c.sin_lambda, cl = c.cos_lambda;
  const double mu_w = std::tan(radians(in.bulk.wall_friction_angle_deg));

  // Side belt traction per unit vertical stress (header, step 3): normal and capped shear.
  const double cn = cl * cl + K * sl * sl;
  const double ct_rankine = (1 - K) * sl * cl;
  const double ct = std::clamp(ct_rankine, -mu_w * cn, mu_w * cn);
  r.wall_shear_ratio = std::fabs(ct_rankine) / cn;  // cn >= cos^2(70 deg) > 0
  r.wall_friction_capped = std::fabs(ct_rankine) > mu_w * cn;

  // Overburden integrals. h falls linearly along a side belt from the bend (xi = 0) to zero at
  // the loaded edge (xi_e), and linearly across the flat part from the centre line to the bend.
  const double a = c.flat_half_width_m, xi_e = c.loaded_side_length_m;
  const double h_bend = c.depth_at_bend_m;
  const double side_h_dxi = 0.5 * h_bend * xi_e;                     // m2, one side
  const double middle_h_dy = a * (c.depth_at_centre_m + h_bend);     // m2, both halves
  const double side_excess = (cn * cl + ct * sl - cl) * side_h_dxi;  // step 4, zero if uncapped

  r.bulk_weight_per_length_n_m = gamma * c.area_m2;
  r.bulk_weight_n = r.bulk_weight_per_length_n_m * lT;
  r.side_load_n_per_m = gamma * cn * side_h_dxi;
  r.middle_load_n_per_m = gamma * (middle_h_dy - 2 * side_excess);
  double side_axial_n_per_m = gamma * ct * side_h_dxi;

  // Side roll bearings (step 5-6): roll coordinate x = xi - s/2; the strip over the half gap goes
  // to the inner end. Normal line load on the belt, N/m of roll: w(xi) = gamma cn h(xi) lT.
  const double half_gap = 0.5 * in.trough.roll_gap_m, L = in.trough.side_roll_length_m;
  const double w_bend = gamma * cn * h_bend * lT;
  auto w_at = [&](double xi) { return w_bend * std::max(0.0, 1 - xi / xi_e); };
  const double xi_gap = std::min(half_gap, xi_e);
  const double gap_strip = 0.5 * (w_bend + w_at(xi_gap)) * xi_gap;
  BearingForces bf{gap_strip, 0.0};
  if (xi_e > half_gap) {
    const auto roll = bearing_forces_linear_load(L, 0.0, xi_e - half_gap, w_at(half_gap), 0.0);
    bf.inner_n += roll.inner_n;
    bf.outer_n += roll.outer_n;
  }

  if (in.include_belt_weight) {
    // Belt weight per unit area q_B' = m' g: its part on the flat belt loads the centre roll; on a
    // side roll its normal part loads the roll uniformly and its down-slope part axially.
    const double qb = in.belt_mass_per_area_kg_m2 * in.gravity_m_s2;  // N/m2
    const double xi_b = c.side_belt_length_m;
    r.belt_weight_n = qb * in.trough.belt_width_m * lT;
    r.middle_load_n_per_m += qb * 2 * a;
    r.side_load_n_per_m += qb * cl * xi_b;
    side_axial_n_per_m += qb * sl * xi_b;
    const double wb = qb * cl * lT;  // N/m of roll
    bf.inner_n += wb * half_gap;
    const auto roll = bearing_forces_linear_load(L, 0.0, xi_b - half_gap, wb, wb);
    bf.inner_n += roll.inner_n;
    bf.outer_n += roll.outer_n;
  }

  r.middle_roll_normal_n = r.middle_load_n_per_m * lT;
  r.side_roll_normal_n = r.side_load_n_per_m * lT;
  r.side_roll_axial_n = side_axial_n_per_m * lT;
  r.load_ratio = r.middle_roll_normal_n / r.side_roll_normal_n;
  r.side_inner_bearing_n = bf.inner_n;
  r.side_outer_bearing_n = bf.outer_n;
  return r;
}

}  // namespace beltlab::baselines
