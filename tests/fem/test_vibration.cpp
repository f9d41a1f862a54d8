// Free vibration of a simply supported strip with Kelvin-Voigt damping. The damping force is
// tau K v, so every mode is damped with zeta = tau omega / 2 and rings at omega_d =
// omega sqrt(1 - zeta^2); the first mode has omega = (pi/l)^2 sqrt(EI/m') (Euler-Bernoulli; the
// Kirchhoff-Love shell has no rotary inertia either). The strip is released from its static
// deflection under uniform load (98.6 % first mode; the higher modes die faster, zeta ~ omega).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "fem_test_support.hpp"
#include "fullmodel/fem/generalized_alpha.hpp"

using namespace beltlab::fem;
using beltlab::Vec3;

TEST_CASE("free vibration: Kelvin-Voigt frequency and decay", "[fem]") {
  const double L = 1.0, b = 0.1, Dx = 10.0, t = 0.01, rho = 1000.0;  // m' = 1 kg/m
  const double EI = Dx * b, mp = rho * t * b;
  const double omega = std::pow(M_PI / L, 2) * std::sqrt(EI / mp);
  const double zeta = 0.05, tau = 2 * zeta / omega;
  BeltMaterial mat = test::material(Dx, Dx, 0.5 * Dx, 0.0, 1e8, t, rho);
  mat.kelvin_voigt_time_s = tau;
  BeltModel model(BeltMesh(test::strip(L, b, 16, 1)), mat);
  const auto& mesh = model.mesh();
  BeltProblem prob(model);
  test::simply_support(prob);
  // Static deflection (small: 1e-4 L, linear regime) as the initial shape, then release.
  prob.dead_load = model.traction_load(Vec3(0, 0, -0.5));
  Eigen::VectorXd x = mesh.reference();
  NewtonSolver newton;
  prob.solve_static(newton, x, 1, "initial shape");
  prob.dead_load.setZero();
  // rho_inf = 1 (trapezoidal rule): no numerical damping, so the measured decay is the
  // material's; 80 steps per period keep the period error (omega dt)^2/12 below 1e-3.
  GeneralizedAlpha integrator(prob, 1.0);
  integrator.start(x, Eigen::VectorXd::Zero(x.size()));
  const double wd = omega * std::sqrt(1 - zeta * zeta), T = 2 * M_PI / wd, dt = T / 80;
  const auto mid = mesh.sample(0.5 * L, 0.5 * b);
  std::vector<double> ts, ws;
  for (int k = 0; k <= 4 * 80; ++k) {
    if (k > 0) integrator.step(newton, dt);
    ts.push_back(integrator.time());
    ws.push_back(mesh.point(integrator.position(), mid).z());
  }
  // Upward zero crossings (linear interpolation) give the period; peaks (parabolic fit) the decay.
  std::vector<double> up, peaks, peak_t;
  for (size_t k = 1; k < ws.size(); ++k)
    if (ws[k - 1] < 0 && ws[k] >= 0) up.push_back(ts[k - 1] + dt * ws[k - 1] / (ws[k - 1] - ws[k]));
  for (size_t k = 1; k + 1 < ws.size(); ++k)
    if (ws[k] < ws[k - 1] && ws[k] <= ws[k + 1]) {
      const double a = ws[k - 1], c = ws[k], d = ws[k + 1], den = a - 2 * c + d;
      const double s = 0.5 * (a - d) / den;
      peaks.push_back(c - 0.25 * (a - d) * s);
      peak_t.push_back(ts[k] + s * dt);
    }
  REQUIRE(up.size() >= 3);
  REQUIRE(peaks.size() >= 3);
  const double T_num = (up.back() - up.front()) / (up.size() - 1);
  const double delta = std::log(peaks.front() / peaks.back()) / (peaks.size() - 1);
  const double zeta_num = delta / std::sqrt(4 * M_PI * M_PI + delta * delta);
  std::printf("free vibration: omega_d %.5f rad/s (analytic %.5f), zeta %.5f (analytic %.5f)\n",
              2 * M_PI / T_num, wd, zeta_num, zeta);
  // 2 %: time-integration period error ~1e-3, mesh error of mode 1 ~1e-5, higher-mode
  // remnants in the peaks below 1e-3 after the first period.
  CHECK(2 * M_PI / T_num == Approx(wd).epsilon(0.02));
  CHECK(zeta_num == Approx(zeta).epsilon(0.02));
}
