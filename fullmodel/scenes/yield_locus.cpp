#include "yield_locus.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace beltlab::fullmodel {

namespace {

constexpr double kDeg = 180.0 / M_PI;

// The evaluated quantities, in the order of YieldLocusEvaluation's value fields.
enum Output { kPhiLin, kIntercept, kPhiE, kSigma1, kSigmaC, kOutputs };
using Outputs = std::array<double, kOutputs>;

struct Line {
  double intercept = 0, slope = 0;
};

// Weighted least squares tau = c + m sigma (weights w, fixed while the inputs are varied).
Line fit_line(const std::vector<double>& sigma, const std::vector<double>& tau,
              const std::vector<double>& w) {
  double s = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < sigma.size(); ++i) {
    s += w[i];
    sx += w[i] * sigma[i];
    sy += w[i] * tau[i];
    sxx += w[i] * sigma[i] * sigma[i];
    sxy += w[i] * sigma[i] * tau[i];
  }
  const double d = s * sxx - sx * sx;
  return {(sxx * sy - sx * sxy) / d, (s * sxy - sx * sy) / d};
}

// The Schulze construction for one set of inputs; above_Pa: how far the pre-shear point lies
// above the locus (0 if on or below it).
Outputs evaluate(double sigma_pre, double tau_pre, const std::vector<double>& sigma,
                 const std::vector<double>& tau, const std::vector<double>& w, double* above_Pa) {
  const Line l = fit_line(sigma, tau, w);
  const double c = l.intercept, m = l.slope;
  if (!(m > 0))
    throw std::domain_error("the yield locus does not rise with the normal stress (slope " +
                            std::to_string(m) + "): no Mohr circle of steady flow");
  const double k = 1.0 / (1.0 + m * m);  // cos^2 phi_lin
  // The circle's centre s on the sigma axis: through (sigma_pre, tau_pre), at the distance R
  // = (c + m s) cos(phi_lin) from the line: k s^2 - 2 (sigma_pre + k c m) s + (sigma_pre^2 +
  // tau_pre^2 - k c^2) = 0. Of its two roots the smaller is the circle that touches the locus
  // at or before the pre-shear point, where the measured yield locus ends; the larger one
  // would touch it beyond.
  const double b = sigma_pre + k * c * m;
  double disc = b * b - k * (sigma_pre * sigma_pre + tau_pre * tau_pre - k * c * c);
  double above = 0;
  if (disc < 0) {
    // Above the line: no such circle; the one through the locus's point below it is the
    // double root.
    above = tau_pre - (c + m * sigma_pre);
    disc = 0;
  }
  const double s = (b - std::sqrt(disc)) / k;
  const double r = (c + m * s) * std::sqrt(k);
  if (!(s > 0) || !(r > 0) || !(r < s))
    throw std::domain_error("no Mohr circle of steady flow for the pre-shear point (" +
                            std::to_string(sigma_pre) + ", " + std::to_string(tau_pre) + ") Pa");
  if (above_Pa) *above_Pa = above;
  const double phi = std::atan(m);
  return {phi * kDeg, c, std::asin(r / s) * kDeg, s + r,
          2 * c * std::cos(phi) / (1 - std::sin(phi))};
}

}  // namespace

YieldLocusEvaluation evaluate_yield_locus(const StressPoint& pre,
                                          const std::vector<StressPoint>& points) {
  const size_t n = points.size();
  if (n < 2) throw std::invalid_argument("a yield locus needs at least two points");
  if (!(pre.normal_stress_Pa > 0) || !(pre.shear_stress_Pa > 0))
    throw std::invalid_argument("the pre-shear stresses must be positive");
  std::vector<double> sigma(n), tau(n), w(n);
  for (size_t i = 0; i < n; ++i) {
    const StressPoint& p = points[i];
    if (!(p.normal_stress_Pa > 0) || !(p.shear_stress_std_error_Pa > 0))
      throw std::invalid_argument(
          "yield locus points need positive normal stresses and shear stress errors");
    sigma[i] = p.normal_stress_Pa;
    tau[i] = p.shear_stress_Pa;
    w[i] = 1.0 / (p.shear_stress_std_error_Pa * p.shear_stress_std_error_Pa);
  }
  if (*std::max_element(sigma.begin(), sigma.end()) ==
      *std::min_element(sigma.begin(), sigma.end()))
    throw std::invalid_argument("the yield locus points share one normal stress");

  YieldLocusEvaluation e;
  const Outputs v = evaluate(pre.normal_stress_Pa, pre.shear_stress_Pa, sigma, tau, w,
                             &e.preshear_above_locus_Pa);
  const Line l = fit_line(sigma, tau, w);
  double chi2 = 0;
  for (size_t i = 0; i < n; ++i) {
    const double r = tau[i] - l.intercept - l.slope * sigma[i];
    chi2 += w[i] * r * r;
  }
  e.reduced_chi2 = n > 2 ? chi2 / static_cast<double>(n - 2) : 0.0;
  const double birge = std::sqrt(std::max(1.0, e.reduced_chi2));

  // First-order propagation: var(f) = sum_j (df/dx_j)^2 u_j^2 over the independent inputs
  // x = (sigma_pre, tau_pre, sigma_i, tau_i), each derivative a central difference over a
  // thousandth of its input's error.
  Outputs var{};
  std::array<double, 2> pre_x = {pre.normal_stress_Pa, pre.shear_stress_Pa};
  const std::array<double, 2> pre_u = {pre.normal_stress_std_error_Pa,
                                       pre.shear_stress_std_error_Pa};
  auto derivative_term = [&](double& x, double u) {
    if (!(u > 0)) return;
    const double x0 = x, h = 1e-3 * u;
    x = x0 + h;
    const Outputs up = evaluate(pre_x[0], pre_x[1], sigma, tau, w, nullptr);
    x = x0 - h;
    const Outputs down = evaluate(pre_x[0], pre_x[1], sigma, tau, w, nullptr);
    x = x0;
    for (int k = 0; k < kOutputs; ++k) {
      const double d = (up[k] - down[k]) / (2 * h);
      var[k] += d * d * u * u;
    }
  };
  derivative_term(pre_x[0], pre_u[0]);
  derivative_term(pre_x[1], pre_u[1]);
  for (size_t i = 0; i < n; ++i) {
    derivative_term(sigma[i], birge * points[i].normal_stress_std_error_Pa);
    derivative_term(tau[i], birge * points[i].shear_stress_std_error_Pa);
  }
  e.linearized_angle_deg = v[kPhiLin];
  e.linearized_angle_std_error_deg = std::sqrt(var[kPhiLin]);
  e.intercept_Pa = v[kIntercept];
  e.intercept_std_error_Pa = std::sqrt(var[kIntercept]);
  e.effective_angle_deg = v[kPhiE];
  e.effective_angle_std_error_deg = std::sqrt(var[kPhiE]);
  e.major_principal_stress_Pa = v[kSigma1];
  e.major_principal_stress_std_error_Pa = std::sqrt(var[kSigma1]);
  e.unconfined_yield_strength_Pa = v[kSigmaC];
  e.unconfined_yield_strength_std_error_Pa = std::sqrt(var[kSigmaC]);
  return e;
}

}  // namespace beltlab::fullmodel
