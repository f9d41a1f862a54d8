#include "designer/indentation_resistance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>

#include "baselines/input_checks.hpp"
#include "core/error.hpp"

namespace beltlab::designer {

using baselines::require_in_range;
using baselines::require_positive;

namespace {

// Gauss-Legendre nodes and weights on [-1, 1] (16 points: exact for polynomials of degree 31),
// from Newton's iteration on P_16 started at the Chebyshev estimate.
struct GaussLegendre {
  static constexpr int kN = 16;
  std::array<double, kN> x{}, w{};
  GaussLegendre() {
    for (int i = 0; i < kN; ++i) {
      double z = std::cos(std::numbers::pi * (i + 0.75) / (kN + 0.5));
      double dp = 0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1, p1 = z;
        for (int k = 2; k <= kN; ++k) {
          const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = kN * (z * p1 - p0) / (z * z - 1);
        const double dz = p1 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[i] = z;
      w[i] = 2 / ((1 - z * z) * dp * dp);
    }
  }
};

const GaussLegendre& gauss() {
  static const GaussLegendre g;
  return g;
}

// h(z) = exp(-z) - 1 + z without the cancellation of small z (series below 0.1, 14 terms: the
// remainder is below 1e-16 relative).
double exp_remainder(double z) {
  if (z >= 0.1) return std::exp(-z) - 1 + z;
  double term = z * z / 2, sum = 0;
  for (int k = 2; k < 16; ++k) {
    sum += term;
    term *= -z / (k + 1);
  }
  return sum;
}

// The Maxwell arm's dimensionless stress m(s, lambda) = lambda (1 + lambda)(1 - e^{-s/lambda})
// - lambda s, written as lambda (1 - e^{-z}) - lambda^2 h(z), z = s/lambda, which keeps its
// accuracy from lambda -> 0 (relaxed arm) to lambda -> infinity (glassy arm: m -> s(2 - s)/2).
double arm_stress(double s, double lambda) {
  const double z = s / lambda;
  return lambda * (-std::expm1(-z)) - lambda * lambda * exp_remainder(z);
}

// Dimensionless stress S(s) = E_inf s(2 - s)/2 + sum_i E_i m(s, lambda_i); sigma = a^2/(R h) S.
struct StressShape {
  double relaxed_modulus_Pa;
  std::vector<double> arm_moduli_Pa, lambdas;
  double operator()(double s) const {
    double v = relaxed_modulus_Pa * s * (2 - s) / 2;
    for (std::size_t i = 0; i < lambdas.size(); ++i)
      v += arm_moduli_Pa[i] * arm_stress(s, lambdas[i]);
    return v;
  }
};

// The root of f in [lo, hi] (f(lo) and f(hi) of opposite signs, given as flo, fhi) by Brent's
// method (Brent, Algorithms for Minimization without Derivatives, 1973, ch. 4: bisection,
// secant and inverse quadratic interpolation), to |x - root| <= 2 eps |x| + tol/2: the bracket
// of a bisection in a few evaluations instead of some fifty.
template <class F>
double brent_root(const F& f, double lo, double hi, double flo, double fhi, double tol) {
  double a = lo, b = hi, fa = flo, fb = fhi, c = a, fc = fa, d = b - a, e = d;
  for (int it = 0; it < 200; ++it) {
    if ((fb > 0) == (fc > 0)) {
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double t = 2 * std::numeric_limits<double>::epsilon() * std::abs(b) + 0.5 * tol;
    const double m = 0.5 * (c - b);
    if (std::abs(m) <= t || fb == 0) return b;
    if (std::abs(e) >= t && std::abs(fa) > std::abs(fb)) {
      double p, q, r;
      const double s = fb / fa;
      if (a == c) {
        p = 2 * m * s;
        q = 1 - s;
      } else {
        q = fa / fc;
        r = fb / fc;
        p = s * (2 * m * q * (q - r) - (b - a) * (r - 1));
        q = (q - 1) * (r - 1) * (s - 1);
      }
      if (p > 0)
        q = -q;
      else
        p = -p;
      if (2 * p < std::min(3 * m * q - std::abs(t * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = m;
        e = m;
      }
    } else {
      d = m;
      e = m;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > t ? d : (m > 0 ? t : -t);
    fb = f(b);
  }
  return b;
}

// The exit point s_b in (1, 2]: the first zero of S after the roll's lowest point (s = 1). S > 0
// at s = 1 (every arm has been loaded monotonically up to there); an elastic cover leaves at 2.
double exit_point(const StressShape& S) {
  constexpr int kScan = 64;
  double lo = 1, flo = S(1.0);
  for (int k = 1; k <= kScan; ++k) {
    double hi = 1 + static_cast<double>(k) / kScan;
    const double fhi = S(hi);
    if (fhi <= 0) {
      if (k == kScan && fhi >= -1e-14 * std::abs(flo)) return 2.0;  // elastic: S(2) = 0
      return brent_root(S, lo, hi, flo, fhi, 0.0);
    }
    lo = hi;
    flo = fhi;
  }
  return 2.0;
}

// int_0^{s_b} S ds and int_0^{s_b} S (s - 1) ds by composite Gauss-Legendre; the exponential
// layers of width lambda_i near the entry get their own panels (lambda_i 2^k, k = -3 ... 6).
void integrate(const StressShape& S, double s_b, double* load, double* moment) {
  std::vector<double> cuts{0.0, s_b};
  for (double lam : S.lambdas)
    for (int k = -3; k <= 6; ++k) {
      const double c = lam * std::ldexp(1.0, k);
      if (c > 0 && c < s_b) cuts.push_back(c);
    }
  if (s_b > 1) cuts.push_back(1.0);
  std::sort(cuts.begin(), cuts.end());
  const auto& g = gauss();
  double l = 0, m = 0;
  for (std::size_t p = 0; p + 1 < cuts.size(); ++p) {
    const double a = cuts[p], b = cuts[p + 1];
    if (b - a <= 0) continue;
    const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
    for (int i = 0; i < GaussLegendre::kN; ++i) {
      const double s = mid + half * g.x[i];
      const double f = S(s) * g.w[i] * half;
      l += f;
      m += f * (s - 1);
    }
  }
  *load = l;
  *moment = m;
}

}  // namespace

void CoverRubber::validate() const {
  require_positive("cover rubber relaxed_modulus_Pa (E_inf)", relaxed_modulus_Pa, "Pa");
  for (std::size_t i = 0; i < arms.size(); ++i) {
    const std::string n = "cover rubber arm " + std::to_string(i);
    require_in_range(n + " modulus_Pa", arms[i].modulus_Pa, 0.0, INFINITY, "Pa", false, true);
    require_positive(n + " relaxation_time_s", arms[i].relaxation_time_s, "s");
  }
  require_in_range("cover rubber reference_temperature_K", reference_temperature_K, 150.0, 500.0,
                   "K");
  require_in_range("cover rubber wlf_c1", wlf_c1, 0.0, 100.0, "-");
  require_positive("cover rubber wlf_c2_K", wlf_c2_K, "K");
}

double CoverRubber::shift_factor(double temperature_K) const {
  if (wlf_c1 == 0) return 1.0;
  const double dT = temperature_K - reference_temperature_K;
  if (wlf_c2_K + dT <= 0) {
    std::ostringstream os;
    os << "temperature_K = " << temperature_K << " is outside the WLF range (> "
       << reference_temperature_K - wlf_c2_K << " K for T_ref = " << reference_temperature_K
       << " K, c2 = " << wlf_c2_K << " K)";
    throw InputError(os.str());
  }
  return std::pow(10.0, -wlf_c1 * dT / (wlf_c2_K + dT));
}

double CoverRubber::storage_modulus_Pa(double omega) const {
  double e = relaxed_modulus_Pa;
  for (const auto& arm : arms) {
    const double wt = omega * arm.relaxation_time_s;
    e += arm.modulus_Pa * wt * wt / (1 + wt * wt);
  }
  return e;
}

double CoverRubber::loss_modulus_Pa(double omega) const {
  double e = 0;
  for (const auto& arm : arms) {
    const double wt = omega * arm.relaxation_time_s;
    e += arm.modulus_Pa * wt / (1 + wt * wt);
  }
  return e;
}

IndentationResult indentation_rolling_resistance(const IndentationInput& in,
                                                 const CoverRubber& rubber) {
  require_in_range("roll_diameter_m", in.roll_diameter_m, 0.0, 2.0, "m", true);
  require_in_range("belt_speed_m_s", in.belt_speed_m_s, 0.0, 20.0, "m/s", true);
  require_in_range("normal_load_N", in.normal_load_N, 0.0, 1e6, "N");
  require_in_range("load_width_m", in.load_width_m, 0.0, 5.0, "m", true);
  require_in_range("cover_thickness_m", in.cover_thickness_m, 0.0, 0.05, "m", true);
  rubber.validate();
  const double temperature = in.temperature_K.value_or(rubber.reference_temperature_K);
  require_in_range("temperature_K", temperature, 150.0, 500.0, "K");
  // A roll the belt does not press on (a side roll the belt has lifted off, a full-model run
  // whose bed has not reached the station) has no contact and no indentation loss.
  if (in.normal_load_N == 0) return IndentationResult{};
  const double a_T = rubber.shift_factor(temperature);

  const double R = in.roll_diameter_m / 2, h = in.cover_thickness_m, v = in.belt_speed_m_s;
  const double load_per_width = in.normal_load_N / in.load_width_m;  // W'
  StressShape S{rubber.relaxed_modulus_Pa, {}, {}};
  double glassy = rubber.relaxed_modulus_Pa;
  for (const auto& arm : rubber.arms) {
    S.arm_moduli_Pa.push_back(arm.modulus_Pa);
    S.lambdas.push_back(0);
    glassy += arm.modulus_Pa;
  }
  // W'(a) - W' for a trial entry length a (lambda_i = v tau_i a_T / a).
  double s_b = 2, psi = 0, phi = 0;
  auto load_mismatch = [&](double a) {
    for (std::size_t i = 0; i < rubber.arms.size(); ++i)
      S.lambdas[i] = v * rubber.arms[i].relaxation_time_s * a_T / a;
    s_b = exit_point(S);
    double moment = 0;
    integrate(S, s_b, &psi, &moment);
    phi = -moment;
    return a * a * a / (R * h) * psi - load_per_width;
  };
  // Elastic bounds: W' = (2/3)(E/h) a^3 / R with the glassy (all arms) and the relaxed modulus;
  // the viscoelastic a lies between them (widened by 2 against the cut-off of the exit).
  double lo = 0.5 * std::cbrt(1.5 * load_per_width * R * h / glassy);
  double hi = 2.0 * std::cbrt(1.5 * load_per_width * R * h / rubber.relaxed_modulus_Pa);
  double flo = load_mismatch(lo), fhi = load_mismatch(hi);
  for (int k = 0; k < 60 && flo > 0; ++k) flo = load_mismatch(lo *= 0.5);
  for (int k = 0; k < 60 && fhi < 0; ++k) fhi = load_mismatch(hi *= 2);
  if (flo > 0 || fhi < 0)
    throw InstabilityError("indentation_rolling_resistance: no contact length carries the load " +
                           std::to_string(load_per_width) + " N/m");
  // In log a the mismatch is close to linear (W' ~ a^3 at a fixed Deborah number).
  const auto log_mismatch = [&](double t) { return load_mismatch(std::exp(t)); };
  const double a = std::exp(brent_root(log_mismatch, std::log(lo), std::log(hi), flo, fhi, 0.0));
  load_mismatch(a);

  IndentationResult r;
  r.entry_length_m = a;
  r.exit_length_m = (s_b - 1) * a;
  r.indentation_depth_m = a * a / (2 * R);
  r.max_strain = r.indentation_depth_m / h;
  if (r.indentation_depth_m > 0.1 * R || r.max_strain > 0.5) {
    std::ostringstream os;
    os << "indentation_rolling_resistance: indentation depth " << r.indentation_depth_m
       << " m (strain " << r.max_strain << ") is outside the thin-contact, small-strain range of"
       << " the Winkler model (depth <= 0.1 R = " << 0.1 * R << " m, strain <= 0.5): normal_load_N"
       << " = " << in.normal_load_N << " is too large for this cover";
    throw InputError(os.str());
  }
  r.resistance_N_per_m = a * a * a * a / (R * R * h) * phi;
  r.resistance_N = r.resistance_N_per_m * in.load_width_m;
  r.resistance_factor = r.resistance_N / in.normal_load_N;
  r.contact_time_s = (r.entry_length_m + r.exit_length_m) / v;
  r.indentation_frequency_Hz = 1 / r.contact_time_s;
  CoverRubber shifted = rubber;
  for (auto& arm : shifted.arms) arm.relaxation_time_s *= a_T;
  r.loss_factor_at_indentation_frequency =
      shifted.loss_factor(2 * std::numbers::pi * r.indentation_frequency_Hz);
  r.normalised_resistance = r.resistance_N_per_m * std::cbrt(R * R * rubber.relaxed_modulus_Pa) /
                            std::cbrt(std::pow(load_per_width, 4) * h);
  r.inverse_deborah_numbers = S.lambdas;
  if (!std::isfinite(r.resistance_N) || r.resistance_N < -1e-12 * in.normal_load_N)
    throw InstabilityError("indentation_rolling_resistance: non-physical resistance " +
                           std::to_string(r.resistance_N) + " N");
  return r;
}

}  // namespace beltlab::designer
