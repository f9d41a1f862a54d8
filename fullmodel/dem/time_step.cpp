#include "time_step.hpp"

#include <cmath>
#include <sstream>

namespace beltlab::dem {

double rayleigh_time(double radius, double density, double shear_modulus, double poisson) {
  return M_PI * radius * std::sqrt(density / shear_modulus) / (0.1631 * poisson + 0.8766);
}

TimeStepReport time_step_report(const DemSystem& s, double dt, double impact_speed,
                                double rayleigh_fraction) {
  TimeStepReport r;
  const auto& p = s.particles();
  const auto& mt = s.materials();
  const int nm = mt.size();
  std::vector<double> rmin(nm, INFINITY);
  for (size_t i = 0; i < p.size(); ++i)
    rmin[p.material[i]] = std::min(rmin[p.material[i]], p.radius[i]);
  r.rayleigh_s = INFINITY;
  r.hertz_s = INFINITY;
  std::vector<char> wall_mat(nm, 0);
  for (int w = 0; w < s.wall_count(); ++w) wall_mat[s.wall(w).material()] = 1;
  for (int a = 0; a < nm; ++a) {
    if (!std::isfinite(rmin[a])) continue;
    const Material& m = mt.material(a);
    r.rayleigh_s = std::min(r.rayleigh_s, rayleigh_time(rmin[a], m.density_kg_m3,
                                                        m.shear_modulus_Pa(), m.poisson_ratio));
    const double ma = m.density_kg_m3 * 4.0 / 3.0 * M_PI * std::pow(rmin[a], 3);
    for (int b = 0; b < nm; ++b) {
      const PairCoefficients& c = mt.pair(a, b);
      double m_eff, r_eff;
      if (std::isfinite(rmin[b])) {
        const double mb = mt.material(b).density_kg_m3 * 4.0 / 3.0 * M_PI * std::pow(rmin[b], 3);
        m_eff = ma * mb / (ma + mb);
        r_eff = rmin[a] * rmin[b] / (rmin[a] + rmin[b]);
      } else if (wall_mat[b]) {
        m_eff = ma;
        r_eff = rmin[a];
      } else {
        continue;
      }
      const double tc = s.options().law.normal == NormalModel::Hertz
                            ? HertzNormal::contact_time(c, m_eff, r_eff, impact_speed)
                            : HookeNormal::contact_time(c, m_eff, r_eff, impact_speed);
      r.hertz_s = std::min(r.hertz_s, tc);
    }
  }
  if (!std::isfinite(r.rayleigh_s)) {
    r.dt_s = dt;
    r.criterion = dt > 0 ? "given" : "";
    return r;
  }
  if (dt > 0) {
    r.dt_s = dt;
    r.criterion = "given";
  } else {
    const double by_rayleigh = rayleigh_fraction * r.rayleigh_s,
                 by_hertz = kSafeHertzFraction * r.hertz_s;
    r.dt_s = std::min(by_rayleigh, by_hertz);
    r.criterion = by_rayleigh <= by_hertz ? "rayleigh" : "hertz";
  }
  r.fraction_rayleigh = r.dt_s / r.rayleigh_s;
  r.fraction_hertz = r.dt_s / r.hertz_s;
  if (r.fraction_rayleigh > kMaxRayleighFraction || r.fraction_hertz > kMaxHertzFraction) {
    std::ostringstream os;
    os << "time step too large for the stiffness: dem.dt = " << r.dt_s << " s is "
       << r.fraction_rayleigh << " of the Rayleigh time " << r.rayleigh_s << " s and "
       << r.fraction_hertz << " of the Hertz contact time " << r.hertz_s << " s at " << impact_speed
       << " m/s; allowed (0, "
       << std::min(kMaxRayleighFraction * r.rayleigh_s, kMaxHertzFraction * r.hertz_s)
       << "] s (at most " << kMaxRayleighFraction << " dt_R and t_contact/"
       << 1.0 / kMaxHertzFraction << "), safe at most "
       << std::min(kSafeRayleighFraction * r.rayleigh_s, kSafeHertzFraction * r.hertz_s)
       << " s, or 0: automatic";
    r.too_large = os.str();
  }
  std::ostringstream os;
  if (r.fraction_rayleigh > kSafeRayleighFraction) {
    os << "time step " << r.dt_s << " s is " << r.fraction_rayleigh << " of the Rayleigh time "
       << r.rayleigh_s << " s (safe: <= " << kSafeRayleighFraction << ")";
    r.warnings.push_back(os.str());
    os.str("");
  }
  if (r.fraction_hertz > kSafeHertzFraction) {
    os << "time step " << r.dt_s << " s is " << r.fraction_hertz << " of the contact time "
       << r.hertz_s << " s at " << impact_speed << " m/s (safe: <= " << kSafeHertzFraction
       << ", i.e. 20 steps per contact)";
    r.warnings.push_back(os.str());
  }
  return r;
}

}  // namespace beltlab::dem
