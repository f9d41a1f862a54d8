#include "contact_law.hpp"

#include "core/error.hpp"
#include "core/known_names.hpp"

namespace beltlab::dem {

const std::vector<ModelEntry<NormalModel>>& normal_models() {
  static const std::vector<ModelEntry<NormalModel>> t = {
      {"hertz", NormalModel::Hertz, "Hertz: Fn = 4/3 E* sqrt(R*) delta^1.5"},
      {"hooke", NormalModel::Hooke, "linear spring: Fn = kn delta (pairs[].normal_stiffness)"},
  };
  return t;
}
const std::vector<ModelEntry<DampingModel>>& damping_models() {
  static const std::vector<ModelEntry<DampingModel>> t = {
      {"restitution", DampingModel::Restitution,
       "dashpot calibrated to give restitution e exactly; force clipped at zero"},
      {"viscoelastic", DampingModel::Viscoelastic,
       "LIGGGHTS 3.8: beta = ln e / sqrt(ln^2 e + pi^2), force not clipped (side-by-side runs)"},
      {"none", DampingModel::None, "no dashpot (e = 1)"},
  };
  return t;
}
const std::vector<ModelEntry<TangentialModel>>& tangential_models() {
  static const std::vector<ModelEntry<TangentialModel>> t = {
      {"history", TangentialModel::History,
       "Mindlin spring with history, rotated into the tangent plane, Coulomb cap mu_s Fn"},
      {"none", TangentialModel::None, "frictionless"},
  };
  return t;
}
const std::vector<ModelEntry<RollingModel>>& rolling_models() {
  static const std::vector<ModelEntry<RollingModel>> t = {
      {"none", RollingModel::None, "no rolling resistance"},
      {"epsd", RollingModel::Epsd,
       "elastic-plastic spring-dashpot, Ai et al. 2011 model C: kr = 2.25 kn mu_r^2 R*^2, "
       "dashpot eta_r 2 sqrt(Ir kr)"},
      {"epsd2", RollingModel::Epsd2, "LIGGGHTS epsd2: kr = kt R*^2, no dashpot"},
      {"cdt", RollingModel::Cdt,
       "constant directional torque, Ai et al. 2011 model A: mu_r R* Fn against the rolling, "
       "no spring"},
  };
  return t;
}

template <class Enum>
static Enum lookup(const std::vector<ModelEntry<Enum>>& table, const std::string& name,
                   const char* slot) {
  for (const auto& e : table)
    if (name == e.name) return e.model;
  throw InputError(
      std::string("dem.contact.") + slot + " = \"" + name +
      "\" is not a known model; allowed: " + known_names(table, &ModelEntry<Enum>::name));
}

template <class Enum>
static const char* name_of(const std::vector<ModelEntry<Enum>>& table, Enum m) {
  for (const auto& e : table)
    if (e.model == m) return e.name;
  return "?";
}

ContactLawSpec ContactLawSpec::from_names(const std::string& normal, const std::string& damping,
                                          const std::string& tangential,
                                          const std::string& rolling) {
  ContactLawSpec s;
  s.normal = lookup(normal_models(), normal, "normal");
  s.damping = lookup(damping_models(), damping, "damping");
  s.tangential = lookup(tangential_models(), tangential, "tangential");
  s.rolling = lookup(rolling_models(), rolling, "rolling");
  return s;
}

std::string ContactLawSpec::describe() const {
  return std::string(name_of(normal_models(), normal)) + " / " +
         name_of(damping_models(), damping) + " / " + name_of(tangential_models(), tangential) +
         " / " + name_of(rolling_models(), rolling);
}

}  // namespace beltlab::dem
