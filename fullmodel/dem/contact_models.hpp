#pragma once
// The sub-models that fill the four slots of the contact law (contact_law.hpp). Each is a
// stateless struct with static inline functions, so that the force kernel is instantiated per
// combination (force_kernel.cpp) and the hot loop has no virtual calls. Inputs come in as a const
// ContactInput; the only mutable state is the contact's own history.
//
// Formulas: DESIGN.md section 3 (LIGGGHTS 3.8 "hertz tangential history rolling_friction epsd2",
// and Ai, Chen, Rotter, Ooi, Powder Technol. 206 (2011) 269, model C for epsd).
#include <algorithm>
#include <cmath>

#include "contact_law.hpp"
#include "core/vec3.hpp"
#include "material.hpp"

// The slot functions are small and called once per contact: force them inline into the
// per-combination kernel (g++ otherwise leaves the tangential and rolling slots as calls).
#define BELTLAB_HOT [[gnu::always_inline]] inline

namespace beltlab::dem {

/// Geometry and kinematics of one contact between body i and body j (a particle or a wall).
struct ContactInput {
  Vec3 n;                   // unit normal, from j towards i
  double overlap = 0;       // delta > 0, m
  double r_eff = 0;         // R*, m
  double m_eff = 0;         // m*, kg
  double r_i = 0, r_j = 0;  // lever arms from the centres to the contact point, m (wall: r_j = 0)
  Vec3 v_rel;               // v_i - v_j of the body centres (wall: of the wall at the contact), m/s
  Vec3 omega_i, omega_j;    // angular velocities, rad/s (wall: its spin)
  double rolling_inertia = 0;  // Ir = 1/(1/(I_i + m_i r_i^2) + 1/(I_j + m_j r_j^2)), kg m^2
  double dt = 0;
  const PairCoefficients* c = nullptr;
};

/// History of one contact, carried from step to step.
struct ContactHistory {
  Vec3 shear = Vec3::Zero();    // tangential spring displacement xi, m
  Vec3 rolling = Vec3::Zero();  // rolling spring torque Mr, N m
  bool empty() const { return shear.squaredNorm() == 0 && rolling.squaredNorm() == 0; }
  void clear() {
    shear.setZero();
    rolling.setZero();
  }
};

struct ContactOutput {
  double normal_force = 0;  // Fn (>= 0 for clipped laws), N
  Vec3 force;               // total force on i, N
  Vec3 torque_i, torque_j;  // torques on i and j about their centres, N m
  Vec3 tangential_force;    // Ft on i, N
  // Sn, the elastic tangent normal stiffness at the overlap (no dashpot part), N/m; 0 where the
  // clipped normal force is 0.
  double normal_stiffness = 0;
};

/// Normal stiffnesses at the current overlap.
struct NormalStiffness {
  double kn = 0;  // Fn_elastic = kn * delta, N/m
  double Sn = 0;  // tangent normal stiffness (for the dashpot), N/m
  double St = 0;  // tangential stiffness kt, N/m
};

// ---------------- normal slot ----------------
struct HertzNormal {
  static constexpr NormalModel kind = NormalModel::Hertz;
  // LIGGGHTS 3.8 multiplies the dashpot by sqrt(5/6) for Hertz (Tsuji-type damping ~ delta^1/4).
  static constexpr double kDashpotFactor = 0.9128709291752769;  // sqrt(5/6)
  BELTLAB_HOT static NormalStiffness stiffness(const PairCoefficients& c, double overlap,
                                               double r_eff) {
    const double a = std::sqrt(r_eff * overlap);  // contact radius
    return {4.0 / 3.0 * c.E_eff * a, 2.0 * c.E_eff * a, 8.0 * c.G_eff * a};
  }
  /// Elastic energy of the normal spring, integral of Fn d(delta) = 8/15 E* sqrt(R*) delta^2.5.
  static double energy(const PairCoefficients& c, double overlap, double r_eff) {
    return 8.0 / 15.0 * c.E_eff * std::sqrt(r_eff) * std::pow(overlap, 2.5);
  }
  /// Hertz contact duration of an undamped impact at speed v: 2.868 (m*^2/(R* E*^2 v))^(1/5).
  static double contact_time(const PairCoefficients& c, double m_eff, double r_eff, double v) {
    return 2.868 * std::pow(m_eff * m_eff / (r_eff * c.E_eff * c.E_eff * v), 0.2);
  }
  /// Tangent normal stiffness Sn = 2 E* sqrt(R* delta_max) at the deepest overlap of an undamped
  /// impact at speed v, where the kinetic energy 1/2 m* v^2 is all in the spring (energy() above):
  /// delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5). The stiffest this contact gets, N/m.
  static double impact_stiffness(const PairCoefficients& c, double m_eff, double r_eff, double v) {
    const double delta_max =
        std::pow(15.0 * m_eff * v * v / (16.0 * c.E_eff * std::sqrt(r_eff)), 0.4);
    return 2.0 * c.E_eff * std::sqrt(r_eff * delta_max);
  }
};

struct HookeNormal {
  static constexpr NormalModel kind = NormalModel::Hooke;
  static constexpr double kDashpotFactor = 1.0;
  static NormalStiffness stiffness(const PairCoefficients& c, double, double) {
    return {c.kn_linear, c.kn_linear, c.kt_linear};
  }
  static double energy(const PairCoefficients& c, double overlap, double) {
    return 0.5 * c.kn_linear * overlap * overlap;
  }
  static double contact_time(const PairCoefficients& c, double m_eff, double, double) {
    return M_PI * std::sqrt(m_eff / c.kn_linear);
  }
  static double impact_stiffness(const PairCoefficients& c, double, double, double) {
    return c.kn_linear;
  }
};

// ---------------- damping slot ----------------
// gn = 2 f |beta| sqrt(Sn m*), gt = 2 f |beta| sqrt(St m*), f the normal law's dashpot factor
// (DESIGN.md: gn = -2 sqrt(5/6) beta sqrt(Sn m*) with beta < 0).
struct RestitutionDamping {
  static constexpr bool kClip = true;
  template <class Normal>
  static double beta(const PairCoefficients& c) {
    return c.beta_restitution;
  }
};
struct ViscoelasticDamping {
  static constexpr bool kClip = false;  // LIGGGHTS 3.8 lets the force turn attractive
  template <class Normal>
  static double beta(const PairCoefficients& c) {
    return c.beta_viscoelastic;
  }
};
struct NoDamping {
  static constexpr bool kClip = true;
  template <class Normal>
  static double beta(const PairCoefficients&) {
    return 0.0;
  }
};

// ---------------- tangential slot ----------------
/// Rotates a history vector into the current tangent plane, keeping its length (LIGGGHTS).
BELTLAB_HOT void rotate_into_plane(Vec3& h, const Vec3& n) {
  const double len2 = h.squaredNorm();
  if (len2 == 0) return;
  h -= h.dot(n) * n;
  const double l2 = h.squaredNorm();
  if (l2 > 0) h *= std::sqrt(len2 / l2);
}

struct HistoryTangential {
  static constexpr bool kFriction = true;
  /// DESIGN.md: xi += vt dt (projected), Ft = -kt xi - gt vt; if |Ft| > mu_s |Fn| scale Ft to
  /// the cap and reset xi = -Ft/kt (the spring holds the sliding force, no damping while sliding).
  /// The cap applies to the total (spring + dashpot) force, as Coulomb's law and LAMMPS granular
  /// demand. LIGGGHTS 3.8 tests only the spring part and adds the dashpot below the cap, so that
  /// |Ft| exceeds mu_s Fn at the onset of sliding: with e = 0.5 that gave 12 % too much spin in a
  /// gross-sliding oblique impact (tests/dem/test_oblique.cpp).
  BELTLAB_HOT static Vec3 force(const ContactInput& in, const NormalStiffness& s, double fn,
                                double gt, const Vec3& vt, Vec3& shear) {
    rotate_into_plane(shear, in.n);
    shear += vt * in.dt;
    Vec3 ft = -s.St * shear - gt * vt;
    const double cap = in.c->mu_s * std::abs(fn);
    const double f2 = ft.squaredNorm();
    if (f2 > cap * cap) {
      ft *= cap / std::sqrt(f2);
      shear = -ft / s.St;
    }
    return ft;
  }
};
struct NoTangential {
  static constexpr bool kFriction = false;
  static Vec3 force(const ContactInput&, const NormalStiffness&, double, double, const Vec3&,
                    Vec3&) {
    return Vec3::Zero();
  }
};

// ---------------- rolling slot ----------------
struct NoRolling {
  static Vec3 torque(const ContactInput&, const NormalStiffness&, double, Vec3&) {
    return Vec3::Zero();
  }
};

/// Common elastic-plastic rolling spring: Mr += -kr (omega_r dt), |Mr| <= mu_r R* |Fn|;
/// optional dashpot -Cr omega_r while the spring is not at the cap (Ai et al. 2011, model C, f=0).
template <bool kDashpot>
BELTLAB_HOT Vec3 rolling_spring(const ContactInput& in, double kr, double fn, Vec3& mr) {
  Vec3 w = in.omega_i - in.omega_j;
  w -= w.dot(in.n) * in.n;  // rolling part only: no twisting
  rotate_into_plane(mr, in.n);
  mr -= kr * in.dt * w;
  const double cap = in.c->mu_r * in.r_eff * std::abs(fn);
  const double m2 = mr.squaredNorm();
  if (m2 > cap * cap) {
    mr *= cap / std::sqrt(m2);
    return mr;
  }
  if constexpr (kDashpot) {
    const double cr = in.c->eta_r * 2.0 * std::sqrt(in.rolling_inertia * kr);
    return mr - cr * w;
  }
  return mr;
}

struct EpsdRolling {
  BELTLAB_HOT static Vec3 torque(const ContactInput& in, const NormalStiffness& s, double fn,
                                 Vec3& mr) {
    const double kr = 2.25 * s.kn * in.c->mu_r * in.c->mu_r * in.r_eff * in.r_eff;
    return rolling_spring<true>(in, kr, fn, mr);
  }
};
struct Epsd2Rolling {
  BELTLAB_HOT static Vec3 torque(const ContactInput& in, const NormalStiffness& s, double fn,
                                 Vec3& mr) {
    return rolling_spring<false>(in, s.St * in.r_eff * in.r_eff, fn, mr);
  }
};

/// Constant directional torque (Ai et al. 2011, model A; Zhou et al., Physica A 269 (1999) 536;
/// LIGGGHTS "cdt"): Mr = -mu_r R* |Fn| w_r/|w_r| while the pair rolls, no spring and no history.
/// The torque acts at its full value from the first instant of rolling, where a spring (epsd,
/// epsd2) has to be wound up over a rolling angle of about mu_r |Fn| / (kr / R*) first; in a
/// sheared bed, where contacts live short and roll on, that made it the candidate for a stronger
/// shape proxy, which the shear cell does not bear out (docs/calibration.md).
/// Model A alone makes a resting pair oscillate (the torque reverses w_r each step, Ai et al.
/// section 2.1); here the torque is limited to what stops the relative rolling within this step,
/// |Mr| <= Ir |w_r| / dt with Ir the pair's rolling inertia, so a pair comes to rest instead.
struct CdtRolling {
  BELTLAB_HOT static Vec3 torque(const ContactInput& in, const NormalStiffness&, double fn, Vec3&) {
    Vec3 w = in.omega_i - in.omega_j;
    w -= w.dot(in.n) * in.n;  // rolling part only: no twisting
    const double w_norm = w.norm();
    if (w_norm == 0) return Vec3::Zero();
    const double cap = in.c->mu_r * in.r_eff * std::abs(fn);
    const double halt = in.rolling_inertia * w_norm / in.dt;
    return (-std::min(cap, halt) / w_norm) * w;
  }
};

/// One contact, all four slots: Fn = kn delta - gn vn (clipped at zero where the damping model
/// says so), friction from the tangential slot, rolling torque from the rolling slot.
template <class Normal, class Damping, class Tangential, class Rolling>
BELTLAB_HOT void evaluate_contact(const ContactInput& in, ContactHistory& h, ContactOutput& out) {
  const NormalStiffness s = Normal::stiffness(*in.c, in.overlap, in.r_eff);
  const double vn = in.v_rel.dot(in.n);
  const double beta = Damping::template beta<Normal>(*in.c);
  const double gn = 2.0 * Normal::kDashpotFactor * beta * std::sqrt(s.Sn * in.m_eff);
  double fn = s.kn * in.overlap - gn * vn;
  if (Damping::kClip && fn < 0) fn = 0;
  out.normal_force = fn;
  out.normal_stiffness = fn > 0 ? s.Sn : 0.0;
  out.force = fn * in.n;
  out.torque_i.setZero();
  out.torque_j.setZero();
  out.tangential_force.setZero();
  if constexpr (Tangential::kFriction) {
    // slip velocity of the contact point: v_i - v_j - (r_i w_i + r_j w_j) x n
    const Vec3 vt = in.v_rel - vn * in.n - (in.r_i * in.omega_i + in.r_j * in.omega_j).cross(in.n);
    const double gt = gn * in.c->tangential_dashpot_ratio;  // = 2 f beta sqrt(St m*)
    const Vec3 ft = Tangential::force(in, s, fn, gt, vt, h.shear);
    out.tangential_force = ft;
    out.force += ft;
    const Vec3 nxf = in.n.cross(ft);
    out.torque_i = -in.r_i * nxf;
    out.torque_j = -in.r_j * nxf;
  }
  const Vec3 mr = Rolling::torque(in, s, fn, h.rolling);
  out.torque_i += mr;
  out.torque_j -= mr;
}

}  // namespace beltlab::dem
