// The axially moving belt in the Eulerian view (docs/fem.md, "Eulerian moving belt"), integrated
// in time by generalised-alpha on a belt periodic in x (dynamics of the periodic belt,
// the transport and Coriolis terms).
//
// A string of mass m' per length, axial speed v and tension T moves by
//   w_tt + 2 v w_Xt + v^2 w_XX = c^2 w_XX,   c^2 = T / m'
// (Wickert & Mote, J. Appl. Mech. 57, 1990, eq. 1 without bending): the waves travel at v + c
// downstream and v - c (upstream for v < c) in the fixed frame. Released from rest in the fixed
// frame (w_t = 0) with shape f, d'Alembert gives
//   w(X, t) = (c - v)/(2c) f(X - (v + c) t) + (c + v)/(2c) f(X - (v - c) t),
// a travelling, not a standing, wave for v != 0. Without the Coriolis term 2 v w_Xt both waves
// would travel at +-sqrt(c^2 - v^2) (a standing wave): the test separates the two.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "fem_test_support.hpp"
#include "fullmodel/fem/generalized_alpha.hpp"

using namespace beltlab::fem;

TEST_CASE("moving periodic belt: waves travel at v + c and v - c (d'Alembert)",
          "[fem][periodic][dynamics]") {
  const double v_over_c = GENERATE(0.0, 0.5, 0.8);
  const double L = 1.0, B = 0.1, t = 0.01, rho = 1000.0, E = 1e9;  // m' = rho t B = 1 kg/m
  const double mp = rho * t * B;
  // The force through the seam: T - m' v^2 in the Eulerian view (docs/fem.md), set here so that
  // c^2 - v^2 = 1000 m2/s2 whatever v/c.
  const double seam_force = 1000.0;
  const double c_nominal = std::sqrt(seam_force / mp / (1 - v_over_c * v_over_c));
  const double v = v_over_c * c_nominal;
  // Bending stiffness negligible against tension: k^2 Dx / (T/B) = 4e-6 for the 2 pi / L wave.
  StripSpec spec = test::strip(L, B, 40, 1);
  spec.periodic_x = true;
  BeltModel model(BeltMesh(spec), test::material(1e-3, 1e-3, 5e-4, 0.0, E, t, rho), v);
  const auto& mesh = model.mesh();
  BeltProblem prob(model);
  // Pretension in the plane (z held), released for the wave.
  NewtonOptions opt;
  opt.relative_tolerance = 1e-12;
  NewtonSolver newton(opt);
  Eigen::VectorXd x = test::pretension_periodic_in_plane(prob, seam_force, newton);
  for (int k = 0; k < mesh.control_points(); ++k) prob.fixed[3 * k + 2] = 0;
  // The wave speed from the solved state: the transverse stiffness per reference length is the
  // seam force over the stretch lambda = P / L (the nominal tension along the stretched
  // tangent), plus the transport term's -m' v^2 already in the seam force; so
  // c^2 - v^2 = seam_force / (lambda m'). lambda - 1 = 1e-3 here.
  const double lambda = mesh.period(x) / L;
  const double c = std::sqrt(seam_force / (lambda * mp) + v * v);

  // Initial shape f = A sin(2 pi X / L) at the control points' Greville abscissae (the
  // reference x of a control point on the flat strip); A = 1e-4 L keeps the stretch of the wave,
  // (k A)^2 / 2 = 2e-7, far below the pretension strain.
  const double A = 1e-4 * L, k = 2 * M_PI / L;
  const Eigen::VectorXd X = mesh.reference();
  for (int cp = 0; cp < mesh.control_points(); ++cp) x[3 * cp + 2] = A * std::sin(k * X[3 * cp]);
  // The spline through those control points is the sine scaled by the spline's attenuation of
  // that wave number (1 - O((k h)^2), about 0.3 % at h = L/40): read the amplitude off the
  // shape rather than assume A, so the comparison measures the motion, not the interpolation.
  const auto quarter = mesh.sample(0.25 * L, 0.5 * B);
  const double A_shape = mesh.point(x, quarter).z();
  CHECK(A_shape == Approx(A).epsilon(0.01));

  // rho_inf = 1 (trapezoidal rule): no numerical damping; 100 steps per period of the fast wave
  // give a phase error (omega dt)^2 / 12 = 3.3e-4 rad per rad.
  GeneralizedAlpha integrator(prob, 1.0);
  integrator.start(x, Eigen::VectorXd::Zero(x.size()));
  const double fast_period = L / (c + v), dt = fast_period / 100;
  // Until the slower wave has travelled one wavelength (the pattern's full cycle).
  const int steps = static_cast<int>(std::ceil(L / (c - v) / dt));
  const double at[3] = {0.0, 0.25 * L, 0.6 * L};
  double worst = 0;
  for (int n = 1; n <= steps; ++n) {
    integrator.step(newton, dt);
    const double tn = integrator.time();
    for (double Xp : at) {
      const double f1 = std::sin(k * (Xp - (v + c) * tn)), f2 = std::sin(k * (Xp - (v - c) * tn));
      const double w_exact = A_shape * ((c - v) / (2 * c) * f1 + (c + v) / (2 * c) * f2);
      const double w = mesh.point(integrator.position(), mesh.sample(Xp, 0.5 * B)).z();
      worst = std::max(worst, std::abs(w - w_exact) / A_shape);
    }
  }
  std::printf(
      "moving periodic belt v/c = %.1f: c = %.3f m/s, v = %.3f m/s, %d steps, "
      "max |w - w_dAlembert| / A = %.2e\n",
      v_over_c, c, v, steps, worst);
  // 1 % of the amplitude. The phase error of the time integration grows over the run to
  // 3.3e-4 rad per rad of the fast wave, 2 pi (c + v) / (c - v) = 57 rad at v/c = 0.8: 1.9e-2 rad
  // there, a worst-case error of 1e-2 A on the fast wave's share (c - v)/(2c) = 0.1 of the
  // amplitude, so 2e-3 A; the consistent-mass B-spline dispersion at k h = 0.16 is of order
  // 1e-5. Measured 1.5e-3 to 1.9e-3 (4e-4 to 5e-4 at 200 steps per period: the time step
  // rules).
  // Without the Coriolis term the waves would be standing, not travelling: an error of order A
  // (measured 1.1 A at v/c = 0.5 with the term switched off).
  CHECK(worst < 0.01);
}
