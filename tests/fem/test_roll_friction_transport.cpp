// The rolls' axial friction history moves with the belt's material through the Eulerian mesh
// (fullmodel/fem/roll_contact.hpp): the brush model of rolling contact (Johnson, Contact
// Mechanics, 1985, sec. 8.4).
//
// A flat belt, pressed by delta onto a roll whose axis is across it (y), runs at v over it in a
// stationary shape that drifts sideways, y = y_ref + gamma X (a belt running at the angle gamma
// to the roll's normal plane). Its material then moves along the roll axis at gamma v, relative
// to the roll, which is free to spin but not to move along its axis. Material enters the contact
// patch |X| < a with no slip and sticks: at X its elastic slip is gamma (X + a) for v > 0 (it
// entered at -a) and gamma (X - a) for v < 0, and the axial force on the roll is
//   F = k_t sum_points w u = +- k_t gamma W 2 a^2     (W the belt width on the roll),
// a^2 = (R + t/2)^2 - (R + t/2 - delta)^2 from the belt's lower surface at depth delta.
// The shape does not change at any fixed X, so a history kept at a fixed X would never slip
// and give F = 0: the check separates the two. The result must not depend on the step either.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "fem_test_support.hpp"
#include "fullmodel/fem/belt_model.hpp"
#include "fullmodel/fem/idler_station.hpp"
#include "fullmodel/fem/roll_contact.hpp"

using namespace beltlab::fem;

namespace {
constexpr double kLength = 0.2, kWidth = 0.1, kThickness = 0.01;  // strip, m
constexpr double kRadius = 0.054, kDepth = 0.004, kDrift = 1e-3;  // roll, m; delta; gamma

struct BrushRun {
  double axial_N = 0;
  int contact_points = 0;
  // The centre row's points along X (relative to the roll) and their elastic slip, m.
  std::vector<std::pair<double, double>> row_slip;
};

/// The belt of the file comment at speed v, held in its drifting shape x on the roll.
struct DriftingBelt {
  BeltModel model;
  Eigen::VectorXd x;
  std::unique_ptr<RollContact> contact;

  DriftingBelt(double v, int elements_x)
      : model(BeltMesh(test::strip(kLength, kWidth, elements_x, 4)),
              test::material(2.0, 1.0, 0.5, 0.1, 1e8, kThickness), v),
        x(model.mesh().reference()) {
    double y_centre = 0;
    const int n = model.mesh().control_points();
    for (int i = 0; i < n; ++i) y_centre += x[3 * i + 1] / n;
    // The roll under the middle of the strip, its top at z = 0; the belt's mid-surface at
    // t/2 - delta, so its lower surface is delta into the roll.
    std::vector<IdlerRoll> rolls =
        flat_station(0, 0.5 * kLength, RollSize{0.3, 2 * kRadius, 0.005}, 0.0);
    rolls[0].inner_end.y() += y_centre;
    ContactParameters cp;
    cp.friction = 0.5;
    cp.tangential_penalty_Pa_m = 1e8;
    contact = std::make_unique<RollContact>(model, rolls, cp);
    for (int i = 0; i < n; ++i) {
      x[3 * i + 1] += kDrift * (x[3 * i] - 0.5 * kLength);  // B-splines reproduce it exactly
      x[3 * i + 2] += 0.5 * kThickness - kDepth;
    }
  }
};

/// The belt run at v with step dt until the patch holds only material that entered it during
/// the run (2a = 41 mm of travel; 150 mm run: the linear interpolation spreads the front of
/// fresh material, by about 10 mm after 60 mm), the shape held.
BrushRun run_brush(double v, double dt, int elements_x) {
  DriftingBelt belt(v, elements_x);
  const int steps = static_cast<int>(std::ceil(0.15 / (std::abs(v) * dt)));
  for (int s = 0; s < steps; ++s) {
    belt.contact->begin_step(dt, 1.0);
    belt.contact->commit(belt.x);
  }
  BrushRun out;
  const auto forces = belt.contact->roll_forces(belt.x);
  out.axial_N = forces[0].axial_N;
  out.contact_points = forces[0].contact_points;
  const auto state = belt.contact->committed_state();
  const auto& q = belt.model.quadrature();
  const double centre_eta = q[q.size() / 2].eta;
  for (size_t k = 0; k < q.size(); ++k)
    if (q[k].eta == centre_eta) out.row_slip.emplace_back(q[k].xi - 0.5 * kLength, state.slip[k]);
  std::sort(out.row_slip.begin(), out.row_slip.end());
  return out;
}
}  // namespace

TEST_CASE("roll friction: the elastic slip moves with the belt (brush model), at any step",
          "[fem][contact][friction]") {
  const double v = GENERATE(2.0, -2.0);  // m/s, both directions of travel
  const double kt = 1e8;
  const double a = std::sqrt(std::pow(kRadius + 0.5 * kThickness, 2) -
                             std::pow(kRadius + 0.5 * kThickness - kDepth, 2));
  // 5 mm elements; steps of 0.4 and 0.1 mm of travel.
  const BrushRun coarse = run_brush(v, 2e-4, 40), fine = run_brush(v, 5e-5, 40);
  const double brush = (v > 0 ? 1 : -1) * kt * kDrift * kWidth * 2 * a * a;
  INFO("v " << v << " m/s: axial force " << coarse.axial_N << " N (dt 2e-4 s), " << fine.axial_N
            << " N (5e-5 s); brush " << brush << " N; " << coarse.contact_points
            << " contact points");
  REQUIRE(coarse.contact_points > 0);
  // 1. Inside the patch the slip changes along X at the creep rate gamma (the material's axial
  // speed over its speed, both signs of v): its slope between the patch's interior points, to 1e-3
  // (the stationary slip is exactly linear there, item 4; measured 1e-9).
  std::vector<std::pair<double, double>> inside;
  for (const auto& [X, u] : coarse.row_slip)
    if (std::abs(X) < a - 2e-3) inside.push_back({X, u});
  REQUIRE(inside.size() >= 10);
  const double slope =
      (inside.back().second - inside.front().second) / (inside.back().first - inside.front().first);
  CHECK(slope == Approx(kDrift).epsilon(1e-3));
  // 2. The material entered with no slip where the patch begins: the slip extrapolated to zero
  // lies at the patch's edge -+a, to within one spacing of the points (<= 2.25 mm here: the
  // slip grows from the last point outside the contact, interpolated linearly).
  const auto& first = v > 0 ? inside.front() : inside.back();  // first in the material's path
  const double entry = first.first - first.second / slope;
  CHECK(std::abs(entry - (v > 0 ? -a : a)) < 2.25e-3);
  // 3. The axial force: the brush model's to 8 %. Two errors of the point quadrature make it:
  // the entry just above (up to 2.25 mm on a mean slip of gamma a = gamma 21 mm, +4 % here) and
  // the contact patch's edges, which the points' weights do not follow (+2 %; the normal force
  // has the same). Measured +5.5 %.
  CHECK(coarse.axial_N == Approx(brush).epsilon(0.08));
  // 4. The step does not matter: the stationary slip of the scheme has u_k - u_(k-1) =
  // gamma (X_k - X_(k-1)) whatever the interpolation weight d / (X_k - X_(k-1)), so a quarter
  // of the step gives the same force up to round-off (1e-6; measured 1e-11).
  CHECK(fine.axial_N == Approx(coarse.axial_N).epsilon(1e-6));
}

TEST_CASE("roll friction: a static solve keeps the history at fixed X (no transport)",
          "[fem][contact][friction]") {
  // Without begin_step (static solves) the commit adds the change of shape at each point: the
  // stationary shape then adds no slip, and the axial force stays 0.
  DriftingBelt belt(2.0, 40);
  RollContact& contact = *belt.contact;
  const Eigen::VectorXd& x = belt.x;
  contact.commit(x);  // the first commit adds the drift from the reference (1e-4 m at most)
  const double after_first = contact.roll_forces(x)[0].axial_N;
  for (int s = 0; s < 50; ++s) contact.commit(x);
  // Bitwise: the increments are exactly zero at a fixed X.
  CHECK(contact.roll_forces(x)[0].axial_N == after_first);
}
