#include "restitution_damping.hpp"

#include <cmath>
#include <map>
#include <mutex>

#include "contact_law.hpp"

namespace beltlab::dem {

namespace {

// Dimensionless normal force of the clipped damped contact (see the header).
double accel(NormalModel model, double b, double x, double xd) {
  if (x <= 0) return 0;
  double f;
  if (model == NormalModel::Hertz)
    f = -std::pow(x, 1.5) - std::sqrt(5.0) * b * std::pow(x, 0.25) * xd;
  else
    f = -x - 2.0 * b * xd;
  return std::min(f, 0.0);  // clipped: the contact never pulls
}

}  // namespace

double restitution_of_damping(NormalModel model, double b) {
  // Integrate from first touch (x = 0, x' = 1) until separation (x back to 0). The Hertz
  // contact lasts about 3.2 dimensionless time units; 2e-4 steps give e to better than 1e-6.
  const double h = 2e-4;
  double x = 0, v = 1;
  for (int step = 0; step < 10000000; ++step) {
    const double k1x = v, k1v = accel(model, b, x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = accel(model, b, x + 0.5 * h * k1x, k2x);
    const double k3x = v + 0.5 * h * k2v, k3v = accel(model, b, x + 0.5 * h * k2x, k3x);
    const double k4x = v + h * k3v, k4v = accel(model, b, x + h * k3x, k4x);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (xn <= 0 && vn < 0) return -vn;  // separated: rebound speed / impact speed
    if (vn >= 0 && xn > 0 && accel(model, b, xn, vn) == 0 && v < 0) return 0;  // stuck
    x = xn;
    v = vn;
  }
  return 0;
}

double damping_for_restitution(NormalModel model, double e) {
  if (e >= 1.0) return 0.0;
  static std::mutex mutex;
  static std::map<std::pair<int, double>, double> cache;
  std::lock_guard<std::mutex> lock(mutex);
  const auto key = std::make_pair(static_cast<int>(model), e);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  // e(b) falls monotonically from 1 at b = 0; bracket, then bisect.
  double lo = 0, hi = 1;
  while (restitution_of_damping(model, hi) > e && hi < 1e3) hi *= 2;
  for (int it = 0; it < 60 && hi - lo > 1e-7; ++it) {
    const double mid = 0.5 * (lo + hi);
    (restitution_of_damping(model, mid) > e ? lo : hi) = mid;
  }
  const double b = 0.5 * (lo + hi);
  cache[key] = b;
  return b;
}

}  // namespace beltlab::dem
