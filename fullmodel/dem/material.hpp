#pragma once
// Materials and the table of pair coefficients that the contact law reads.
// Effective moduli after DESIGN.md section 3 (Hertz-Mindlin as LIGGGHTS 3.8 implements it).
#include <string>
#include <vector>

namespace beltlab::dem {

enum class NormalModel;

struct Material {
  std::string name;
  double density_kg_m3 = 2500;
  double youngs_modulus_Pa = 1e7;
  double poisson_ratio = 0.3;
  double shear_modulus_Pa() const { return youngs_modulus_Pa / (2.0 * (1.0 + poisson_ratio)); }
};

/// Interaction properties of one pair of materials, as the user gives them.
struct PairProperties {
  double restitution = 0.5;         // normal coefficient of restitution e, (0, 1]
  double friction = 0.5;            // sliding friction mu_s
  double rolling_friction = 0.0;    // rolling friction mu_r (torque cap mu_r R* Fn)
  double rolling_damping = 0.3;     // eta_r of the epsd model (Ai et al. 2011), [0, 1]
  double normal_stiffness_N_m = 0;  // hooke only: kn
  double tangential_stiffness_ratio = 2.0 / 7.0;  // hooke only: kt / kn
};

/// Everything the contact law needs for one pair of materials, precomputed once. Real is
/// double for one pair, or a register of lanes for several contacts at once (contact_lanes.hpp).
template <class Real>
struct PairCoefficientsT {
  Real E_eff = 0;  // E* = 1/((1-v1^2)/E1 + (1-v2^2)/E2)
  Real G_eff = 0;  // G* = 1/(2(2-v1)(1+v1)/E1 + 2(2-v2)(1+v2)/E2)
  Real restitution = 1;
  Real mu_s = 0, mu_r = 0, eta_r = 0;
  // |beta| = -ln(e)/sqrt(ln(e)^2 + pi^2): the damping ratio of the LIGGGHTS viscoelastic law.
  Real beta_viscoelastic = 0;
  // Damping ratio calibrated so that the rebound restitution equals e exactly for the scene's
  // normal law with the force clipped at zero (see restitution_damping.hpp).
  Real beta_restitution = 0;
  Real kn_linear = 0, kt_linear = 0;  // hooke stiffnesses
  // sqrt(St / Sn), the tangential dashpot over the normal one (gt = gn sqrt(St/Sn), DESIGN.md
  // section 3): a constant of the pair for either normal law, sqrt(4 G*/E*) for Hertz (St = 8 G*
  // a, Sn = 2 E* a) and sqrt(kt/kn) for Hooke, so that a contact takes one square root less.
  // Set by finalise from the normal slot's stiffness (contact_models.hpp); 0 where Sn is 0.
  Real tangential_dashpot_ratio = 0;

  static constexpr int kFields = 11;
  /// Calls f(a.field, b.field) for every field, in declaration order: how coefficients of one
  /// layout are copied into another (a pair's into a lane of several).
  template <class A, class B, class F>
  static void for_each_field(A& a, B& b, F f) {
    f(a.E_eff, b.E_eff);
    f(a.G_eff, b.G_eff);
    f(a.restitution, b.restitution);
    f(a.mu_s, b.mu_s);
    f(a.mu_r, b.mu_r);
    f(a.eta_r, b.eta_r);
    f(a.beta_viscoelastic, b.beta_viscoelastic);
    f(a.beta_restitution, b.beta_restitution);
    f(a.kn_linear, b.kn_linear);
    f(a.kt_linear, b.kt_linear);
    f(a.tangential_dashpot_ratio, b.tangential_dashpot_ratio);
  }
};
using PairCoefficients = PairCoefficientsT<double>;
// A field added above must be added to for_each_field too.
static_assert(sizeof(PairCoefficients) == PairCoefficients::kFields * sizeof(double));

class MaterialTable {
 public:
  int add_material(Material m);  // returns its id
  /// Sets the properties of the pair (a, b), symmetric.
  void set_pair(int a, int b, const PairProperties& p);
  /// Computes the coefficients of every pair that was set. Pairs that can touch must be set:
  /// DemSystem checks that against the particles and walls in use.
  void finalise(NormalModel normal_model);
  int size() const { return static_cast<int>(materials_.size()); }
  int id_of(const std::string& name) const;  // -1 if absent
  const Material& material(int id) const { return materials_[id]; }
  const PairCoefficients& pair(int a, int b) const { return coeffs_[a * size() + b]; }
  const PairProperties& properties(int a, int b) const { return props_[a * size() + b]; }
  bool has_pair(int a, int b) const { return set_[a * size() + b]; }

 private:
  std::vector<Material> materials_;
  std::vector<PairProperties> props_;
  std::vector<PairCoefficients> coeffs_;
  std::vector<char> set_;
  void grow();
};

}  // namespace beltlab::dem
