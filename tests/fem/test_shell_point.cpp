// The analytic gradient and Hessian of the Kirchhoff-Love point energy against central finite
// differences, at a strongly deformed, curved state (so every term of the Hessian is exercised).
#include <catch2/catch.hpp>
#include <random>

#include "fullmodel/fem/kirchhoff_love_point.hpp"

using namespace beltlab::fem;

namespace {
/// A curved reference point with orthotropic, coupled laws.
ShellPointReference curved_reference(Vec15& q0) {
  q0 << 1, 0, 0, 0, 1, 0, 0, 0, 0.5, 0, 0.2, 0.3, 0.1, 0, 0;
  ShellPointReference ref;
  set_reference_geometry(q0, ref);
  ref.Am << 3, 1, 0.2, 1, 2, 0.1, 0.2, 0.1, 1.5;
  ref.Db << 2, 0.5, 0.1, 0.5, 1, 0.05, 0.1, 0.05, 0.7;
  return ref;
}
}  // namespace

TEST_CASE("shell point: gradient and Hessian match finite differences", "[fem]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Vec15 q0;
  ShellPointReference ref = curved_reference(q0);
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

TEST_CASE("shell point: the Kelvin-Voigt gradient from strain rates", "[fem]") {
  // material_rate is the viscous stress's virtual work per tau: for any variation dq,
  // material_rate . dq = (Am de/dt) . de + (Db dk/dt) . dk, with the strain rates and the
  // strain variations taken here by central differences of the point's strains alone
  // (membrane_strain and curvature), independently of the code's Jacobians.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Vec15 q0;
  const ShellPointReference ref = curved_reference(q0);
  Vec15 q = q0, rate, dq;
  for (int i = 0; i < 15; ++i) q[i] += u(rng), rate[i] = u(rng), dq[i] = u(rng);
  const auto s = evaluate_shell_point(q, ref, true, &rate);
  const auto strains = [&](const Vec15& x) {
    const auto p = evaluate_shell_point(x, ref, false);
    return std::pair{p.membrane_strain, p.curvature};
  };
  // Central differences along a direction, step 1e-6 (as above: 1e-6 relative agreement).
  const double h = 1e-6;
  const auto derivative = [&](const Vec15& dir) {
    const auto [ep, kp] = strains(q + h * dir);
    const auto [em, km] = strains(q - h * dir);
    return std::pair{Eigen::Vector3d((ep - em) / (2 * h)), Eigen::Vector3d((kp - km) / (2 * h))};
  };
  const auto [e_rate, k_rate] = derivative(rate);
  const auto [de, dk] = derivative(dq);
  const double expected = (ref.Am * e_rate).dot(de) + (ref.Db * k_rate).dot(dk);
  CHECK(s.material_rate.dot(dq) == Approx(expected).epsilon(1e-6));
  // And it is the product with the full material matrix (the tangent's Kelvin-Voigt part), to
  // rounding (1e-12 relative: two orders of summation of the same 15 x 15 product).
  for (int i = 0; i < 15; ++i)
    CHECK(s.material_rate[i] == Approx((s.material * rate)[i]).epsilon(1e-12).margin(1e-13));
  // Without the tangent it is the same.
  const auto lean = evaluate_shell_point(q, ref, false, &rate);
  CHECK((lean.material_rate - s.material_rate).norm() == 0.0);
}
