// Simply supported orthotropic plate under uniform pressure against Navier's double series
// (Timoshenko & Woinowsky-Krieger, Theory of Plates and Shells, sec. 87):
//   w(a/2, b/2) = 16 q / pi^6 sum_{m,n odd} sin(m pi/2) sin(n pi/2) /
//                 (m n (Dx (m/a)^4 + 2 H (m/a)^2 (n/b)^2 + Dy (n/b)^4)),  H = D1 + 2 Dxy.
// The deflection is 4e-4 of the thickness, so the nonlinear (membrane) part is ~1e-7 and the
// linear series is the reference.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "fem_test_support.hpp"
#include "fullmodel/fem/belt_problem.hpp"

using namespace beltlab::fem;
using beltlab::Vec3;

namespace {
double navier_centre(double a, double b, double q, double Dx, double Dy, double H) {
  double w = 0;
  for (int m = 1; m < 400; m += 2)
    for (int n = 1; n < 400; n += 2) {
      const double s = std::sin(m * M_PI / 2) * std::sin(n * M_PI / 2);
      const double am = m / a, bn = n / b;
      w += s /
           (m * n * (Dx * am * am * am * am + 2 * H * am * am * bn * bn + Dy * bn * bn * bn * bn));
    }
  return 16 * q / std::pow(M_PI, 6) * w;
}
}  // namespace

TEST_CASE("Navier plate: orthotropic simply supported plate converges to the series", "[fem]") {
  const double a = 1.0, b = 0.8, q = 1.0;
  const double Dx = 1000, Dy = 500, Dxy = 200, vxy = 0.2;
  const double H = vxy * Dy + 2 * Dxy;
  const double w_ref = navier_centre(a, b, q, Dx, Dy, H);
  double prev_err = 0, prev_h = 0;
  std::printf("Navier plate (a=%.2f m, b=%.2f m): w_ref = %.6e m\n", a, b, w_ref);
  std::printf("%8s %12s %12s %10s %10s\n", "elements", "w_centre_m", "rel_error", "rate", "time_s");
  double err = 1;
  for (int ne : {4, 8, 16, 32}) {
    const auto t0 = std::chrono::steady_clock::now();
    BeltModel model(BeltMesh(test::strip(a, b, ne, ne)), test::material(Dx, Dy, Dxy, vxy));
    BeltProblem prob(model);
    const auto& mesh = model.mesh();
    for (int j = 0; j < mesh.ny(); ++j)
      for (int i = 0; i < mesh.nx(); ++i)
        if (i == 0 || j == 0 || i == mesh.nx() - 1 || j == mesh.ny() - 1)
          for (int c = 0; c < 3; ++c) prob.fix(mesh.cp(i, j), c);
    prob.dead_load = model.pressure_load(-q);
    Eigen::VectorXd x = mesh.reference();
    NewtonSolver newton;
    prob.solve_static(newton, x, 1, "navier");
    const auto s = mesh.sample(0.5 * a, 0.5 * b);
    const double w = -(mesh.point(x, s) - mesh.point(mesh.reference(), s)).z();
    const double time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    err = std::abs(w - w_ref) / w_ref;
    const double h = 1.0 / ne;
    const double rate = prev_err > 0 ? std::log(prev_err / err) / std::log(prev_h / h) : 0.0;
    std::printf("%8d %12.6e %12.3e %10.2f %10.4f\n", ne, w, err, rate, time);
    prev_err = err;
    prev_h = h;
  }
  // The tolerance: 1 % at the finest mesh.
  CHECK(err < 0.01);
}
