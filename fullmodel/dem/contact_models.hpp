#pragma once
// The sub-models that fill the four slots of the contact law (contact_law.hpp). Each is a
// stateless struct with static inline functions, so that the force kernel is instantiated per
// combination (force_kernel.cpp) and the hot loop has no virtual calls. Inputs come in as a const
// ContactInput; the only mutable state is the contact's own history.
//
// The slots are templates over the real type (contact_lanes.hpp): one contact's double, or a
// register of lanes that evaluates several contacts at once, with the branches as masks.
//
// Formulas: DESIGN.md section 3 (LIGGGHTS 3.8 "hertz tangential history rolling_friction epsd2",
// and Ai, Chen, Rotter, Ooi, Powder Technol. 206 (2011) 269, model C for epsd).
#include <algorithm>
#include <cmath>

#include "contact_lanes.hpp"
#include "contact_law.hpp"
#include "core/vec3.hpp"
#include "material.hpp"

// The slot functions are small and called once per contact: force them inline into the
// per-combination kernel (g++ otherwise leaves the tangential and rolling slots as calls).
#define BELTLAB_HOT [[gnu::always_inline]] inline

namespace beltlab::dem {

/// Geometry and kinematics of one contact between body i and body j (a particle or a wall);
/// with Real = Lanes and V3 = LaneVec3, of one contact per lane.
template <class Real, class V3>
struct ContactInputT {
  V3 n;                   // unit normal, from j towards i
  Real overlap = 0;       // delta > 0, m
  Real r_eff = 0;         // R*, m
  Real m_eff = 0;         // m*, kg
  Real r_i = 0, r_j = 0;  // lever arms from the centres to the contact point, m (wall: r_j = 0)
  V3 v_rel;               // v_i - v_j of the body centres (wall: of the wall at the contact), m/s
  V3 omega_i, omega_j;    // angular velocities, rad/s (wall: its spin)
  Real rolling_inertia = 0;  // Ir = 1/(1/(I_i + m_i r_i^2) + 1/(I_j + m_j r_j^2)), kg m^2
  double dt = 0;
  const PairCoefficientsT<Real>* c = nullptr;
};
using ContactInput = ContactInputT<double, Vec3>;

/// History of one contact, carried from step to step.
template <class V3>
struct ContactHistoryT {
  V3 shear = V3::Zero();    // tangential spring displacement xi, m
  V3 rolling = V3::Zero();  // rolling spring torque Mr, N m
  void clear() {
    shear.setZero();
    rolling.setZero();
  }
};
using ContactHistory = ContactHistoryT<Vec3>;

template <class Real, class V3>
struct ContactOutputT {
  Real normal_force = 0;  // Fn (>= 0 for clipped laws), N
  V3 force;               // total force on i, N
  V3 torque_i, torque_j;  // torques on i and j about their centres, N m
  V3 tangential_force;    // Ft on i, N
  // Sn, the elastic tangent normal stiffness at the overlap (no dashpot part), N/m; 0 where the
  // clipped normal force is 0.
  Real normal_stiffness = 0;
};
using ContactOutput = ContactOutputT<double, Vec3>;

/// Normal stiffnesses at the current overlap.
template <class Real>
struct NormalStiffnessT {
  Real kn = 0;  // Fn_elastic = kn * delta, N/m
  Real Sn = 0;  // tangent normal stiffness (for the dashpot), N/m
  Real St = 0;  // tangential stiffness kt, N/m
};
using NormalStiffness = NormalStiffnessT<double>;

// ---------------- normal slot ----------------
struct HertzNormal {
  static constexpr NormalModel kind = NormalModel::Hertz;
  // LIGGGHTS 3.8 multiplies the dashpot by sqrt(5/6) for Hertz (Tsuji-type damping ~ delta^1/4).
  static constexpr double kDashpotFactor = 0.9128709291752769;  // sqrt(5/6)
  template <class Real>
  BELTLAB_HOT static NormalStiffnessT<Real> stiffness(const PairCoefficientsT<Real>& c,
                                                      const Real& overlap, const Real& r_eff) {
    const Real a = lane::sqrt(r_eff * overlap);  // contact radius
    return {4.0 / 3.0 * c.E_eff * a, 2.0 * c.E_eff * a, 8.0 * c.G_eff * a};
  }
  /// Elastic energy of the normal spring, integral of Fn d(delta) = 8/15 E* sqrt(R*) delta^2.5,
  /// as 8/15 E* sqrt(R* delta) delta^2 (a square root instead of a power).
  static double energy(const PairCoefficients& c, double overlap, double r_eff) {
    return 8.0 / 15.0 * c.E_eff * std::sqrt(r_eff * overlap) * (overlap * overlap);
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
  template <class Real>
  BELTLAB_HOT static NormalStiffnessT<Real> stiffness(const PairCoefficientsT<Real>& c, const Real&,
                                                      const Real&) {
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
  template <class Normal, class Real>
  static Real beta(const PairCoefficientsT<Real>& c) {
    return c.beta_restitution;
  }
};
struct ViscoelasticDamping {
  static constexpr bool kClip = false;  // LIGGGHTS 3.8 lets the force turn attractive
  template <class Normal, class Real>
  static Real beta(const PairCoefficientsT<Real>& c) {
    return c.beta_viscoelastic;
  }
};
struct NoDamping {
  static constexpr bool kClip = true;
  template <class Normal, class Real>
  static Real beta(const PairCoefficientsT<Real>&) {
    return Real(0.0);
  }
};

// ---------------- tangential slot ----------------
/// Rotates a history vector into the current tangent plane, keeping its length (LIGGGHTS).
template <class V3>
BELTLAB_HOT void rotate_into_plane(V3& h, const V3& n) {
  const auto len2 = h.squaredNorm();
  if (!lane::any(len2 != 0)) return;
  h -= h.dot(n) * n;
  const auto l2 = h.squaredNorm();
  // A history along the normal has nothing left to rotate (and a zero one stays zero).
  h *= lane::select(l2 > 0, lane::sqrt(len2 / l2), 1.0);
}

struct HistoryTangential {
  static constexpr bool kFriction = true;
  /// DESIGN.md: xi += vt dt (projected), Ft = -kt xi - gt vt; if |Ft| > mu_s |Fn| scale Ft to
  /// the cap and reset xi = -Ft/kt (the spring holds the sliding force, no damping while sliding).
  /// The cap applies to the total (spring + dashpot) force, as Coulomb's law and LAMMPS granular
  /// demand. LIGGGHTS 3.8 tests only the spring part and adds the dashpot below the cap, so that
  /// |Ft| exceeds mu_s Fn at the onset of sliding: with e = 0.5 that gave 12 % too much spin in a
  /// gross-sliding oblique impact (tests/dem/test_oblique.cpp).
  template <class Real, class V3>
  BELTLAB_HOT static V3 force(const ContactInputT<Real, V3>& in, const NormalStiffnessT<Real>& s,
                              const Real& fn, const Real& gt, const V3& vt, V3& shear) {
    rotate_into_plane(shear, in.n);
    shear += vt * in.dt;
    V3 ft = -s.St * shear - gt * vt;
    const Real cap = in.c->mu_s * lane::abs(fn);
    const Real f2 = ft.squaredNorm();
    const auto sliding = f2 > cap * cap;
    if (lane::any(sliding)) {
      ft *= lane::select(sliding, cap / lane::sqrt(f2), 1.0);
      shear = lane::select(sliding, -ft / s.St, shear);
    }
    return ft;
  }
};
struct NoTangential {
  static constexpr bool kFriction = false;
  template <class Real, class V3>
  static V3 force(const ContactInputT<Real, V3>&, const NormalStiffnessT<Real>&, const Real&,
                  const Real&, const V3&, V3&) {
    return V3::Zero();
  }
};

// ---------------- rolling slot ----------------
struct NoRolling {
  template <class Real, class V3>
  static V3 torque(const ContactInputT<Real, V3>&, const NormalStiffnessT<Real>&, const Real&,
                   V3&) {
    return V3::Zero();
  }
};

/// The pair's relative rolling velocity (Ai et al. 2011): omega_i - omega_j without its part
/// along n, the twisting, which no rolling model here resists.
template <class Real, class V3>
BELTLAB_HOT V3 relative_rolling_velocity(const ContactInputT<Real, V3>& in) {
  V3 w = in.omega_i - in.omega_j;
  w -= w.dot(in.n) * in.n;
  return w;
}

/// Common elastic-plastic rolling spring: Mr += -kr (omega_r dt), |Mr| <= mu_r R* |Fn|;
/// optional dashpot -Cr omega_r while the spring is not at the cap (Ai et al. 2011, model C, f=0).
template <bool kDashpot, class Real, class V3>
BELTLAB_HOT V3 rolling_spring(const ContactInputT<Real, V3>& in, const Real& kr, const Real& fn,
                              V3& mr) {
  const V3 w = relative_rolling_velocity(in);
  rotate_into_plane(mr, in.n);
  mr -= kr * in.dt * w;
  const Real cap = in.c->mu_r * in.r_eff * lane::abs(fn);
  const Real m2 = mr.squaredNorm();
  const auto at_cap = m2 > cap * cap;
  if (lane::any(at_cap)) mr *= lane::select(at_cap, cap / lane::sqrt(m2), 1.0);
  if constexpr (kDashpot) {
    const Real cr = in.c->eta_r * 2.0 * lane::sqrt(in.rolling_inertia * kr);
    return lane::select(at_cap, mr, mr - cr * w);
  }
  return mr;
}

struct EpsdRolling {
  template <class Real, class V3>
  BELTLAB_HOT static V3 torque(const ContactInputT<Real, V3>& in, const NormalStiffnessT<Real>& s,
                               const Real& fn, V3& mr) {
    const Real kr = 2.25 * s.kn * in.c->mu_r * in.c->mu_r * in.r_eff * in.r_eff;
    return rolling_spring<true>(in, kr, fn, mr);
  }
};
struct Epsd2Rolling {
  template <class Real, class V3>
  BELTLAB_HOT static V3 torque(const ContactInputT<Real, V3>& in, const NormalStiffnessT<Real>& s,
                               const Real& fn, V3& mr) {
    return rolling_spring<false>(in, Real(s.St * in.r_eff * in.r_eff), fn, mr);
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
  template <class Real, class V3>
  BELTLAB_HOT static V3 torque(const ContactInputT<Real, V3>& in, const NormalStiffnessT<Real>&,
                               const Real& fn, V3&) {
    const V3 w = relative_rolling_velocity(in);
    const Real w_norm = w.norm();
    const auto rolling = w_norm != 0;
    if (!lane::any(rolling)) return V3::Zero();
    const Real cap = in.c->mu_r * in.r_eff * lane::abs(fn);
    const Real halt = in.rolling_inertia * w_norm / in.dt;
    return lane::select(rolling, V3((-lane::min(cap, halt) / w_norm) * w), V3::Zero());
  }
};

/// One contact, all four slots: Fn = kn delta - gn vn (clipped at zero where the damping model
/// says so), friction from the tangential slot, rolling torque from the rolling slot.
template <class Normal, class Damping, class Tangential, class Rolling, class Real, class V3>
BELTLAB_HOT void evaluate_contact(const ContactInputT<Real, V3>& in, ContactHistoryT<V3>& h,
                                  ContactOutputT<Real, V3>& out) {
  const NormalStiffnessT<Real> s = Normal::stiffness(*in.c, in.overlap, in.r_eff);
  const Real vn = in.v_rel.dot(in.n);
  const Real beta = Damping::template beta<Normal>(*in.c);
  const Real gn = 2.0 * Normal::kDashpotFactor * beta * lane::sqrt(s.Sn * in.m_eff);
  Real fn = s.kn * in.overlap - gn * vn;
  if constexpr (Damping::kClip) fn = lane::max(fn, Real(0.0));
  out.normal_force = fn;
  out.normal_stiffness = lane::select(fn > 0, s.Sn, Real(0.0));
  out.force = fn * in.n;
  out.torque_i.setZero();
  out.torque_j.setZero();
  out.tangential_force.setZero();
  if constexpr (Tangential::kFriction) {
    // slip velocity of the contact point: v_i - v_j - (r_i w_i + r_j w_j) x n
    const V3 vt = in.v_rel - vn * in.n - (in.r_i * in.omega_i + in.r_j * in.omega_j).cross(in.n);
    const Real gt = gn * in.c->tangential_dashpot_ratio;  // = 2 f beta sqrt(St m*)
    const V3 ft = Tangential::force(in, s, fn, gt, vt, h.shear);
    out.tangential_force = ft;
    out.force += ft;
    const V3 nxf = in.n.cross(ft);
    out.torque_i = -in.r_i * nxf;
    out.torque_j = -in.r_j * nxf;
  }
  const V3 mr = Rolling::torque(in, s, fn, h.rolling);
  out.torque_i += mr;
  out.torque_j -= mr;
}

}  // namespace beltlab::dem
