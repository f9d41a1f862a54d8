// The analytic gradient and Hessian of the Kirchhoff-Love point energy against central finite
// differences, at a strongly deformed, curved state (so every term of the Hessian is exercised).
#include <catch2/catch.hpp>
#include <random>

#include "fullmodel/fem/kirchhoff_love_point.hpp"

using namespace beltlab::fem;

TEST_CASE("shell point: gradient and Hessian match finite differences", "[fem]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Vec15 q0;
  q0 << 1, 0, 0, 0, 1, 0, 0, 0, 0.5, 0, 0.2, 0.3, 0.1, 0, 0;
  ShellPointReference ref;
  set_reference_geometry(q0, ref);
  ref.Am << 3, 1, 0.2, 1, 2, 0.1, 0.2, 0.1, 1.5;
  ref.Db << 2, 0.5, 0.1, 0.5, 1, 0.05, 0.1, 0.05, 0.7;
  ref.transport = 0.3;
  Vec15 q = q0;
  for (int i = 0; i < 15; ++i) q[i] += u(rng);
  const auto s = evaluate_shell_point(q, ref, true);
  // Step h = 1e-6 balances truncation (h^2 ~ 1e-12) against round-off (1e-16/h ~ 1e-10):
  // agreement to 1e-6 relative is what central differences can show.
  const double h = 1e-6;
  for (int i = 0; i < 15; ++i) {
    Vec15 qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    const auto sp = evaluate_shell_point(qp, ref, false), sm = evaluate_shell_point(qm, ref, false);
    CHECK(s.gradient[i] == Approx((sp.energy - sm.energy) / (2 * h)).epsilon(1e-6).margin(1e-8));
    const Vec15 col = (sp.gradient - sm.gradient) / (2 * h);
    for (int j = 0; j < 15; ++j)
      CHECK(s.hessian(j, i) == Approx(col[j]).epsilon(1e-5).margin(1e-6));
  }
}
