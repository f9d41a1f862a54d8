// Continuation in the bending stiffness (fem/bending_continuation.hpp): the scaled bending law
// of BeltModel and its exact restoration, and the troughed belt of a transversely stiff belt,
// whose forming load stepping gives up on and the continuation finishes.
#include <unistd.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "fem_test_support.hpp"
#include "fullmodel/fem/belt_model.hpp"
#include "fullmodel/fullmodel.hpp"

using namespace beltlab;

TEST_CASE("bending scale: the bending forces scale with it and 1 restores the law to the bit",
          "[fem]") {
  fem::BeltModel model(fem::BeltMesh(fem::test::strip(1.0, 0.4, 6, 3)),
                       fem::test::material(2.0, 3.0, 0.5, 0.3, 1e7));
  // A bent and stretched state: membrane and bending forces both present.
  Eigen::VectorXd x = model.mesh().reference();
  for (int i = 0; i < model.mesh().control_points(); ++i) {
    const double X = x[3 * i], Y = x[3 * i + 1];
    x[3 * i] *= 1.001;
    x[3 * i + 2] = 0.05 * X * X + 0.08 * Y * Y;
  }
  std::vector<Eigen::Matrix3d> own;
  for (const auto& q : model.quadrature()) own.push_back(q.reference.Db);
  Eigen::VectorXd f1, fh, fq, f1_again;
  model.internal_forces(x, nullptr, f1, nullptr);
  model.set_bending_scale(0.5);
  model.internal_forces(x, nullptr, fh, nullptr);
  model.set_bending_scale(0.25);
  model.internal_forces(x, nullptr, fq, nullptr);
  CHECK(model.bending_scale() == 0.25);
  // f = f_membrane + s f_bending: the steps 1 -> 1/2 and 1/2 -> 1/4 remove 1/2 and 1/4 of the
  // bending forces, to round-off of f (1e-12 of |f|, kept at 1e-9).
  REQUIRE((f1 - fh).norm() > 1e-6 * f1.norm());
  CHECK(((f1 - fh) - 2.0 * (fh - fq)).norm() <= 1e-9 * f1.norm());
  // Back at 1: the same bending law and forces, to the bit (runs that never scale, and the
  // continuation's last solve, see the material's own law).
  model.set_bending_scale(1.0);
  for (size_t k = 0; k < own.size(); ++k) REQUIRE(model.quadrature()[k].reference.Db == own[k]);
  model.internal_forces(x, nullptr, f1_again, nullptr);
  CHECK(f1_again == f1);
  CHECK_THROWS_AS(model.set_bending_scale(0.0), std::invalid_argument);
}

namespace {
double roll_value(const io::RunRecord& r, size_t k, const char* key) {
  return r.results["roll_forces"].as_array()->at(k).as_table()->get(key)->value<double>().value();
}
}  // namespace

TEST_CASE(
    "trough_empty at Dy = 7 N m: the bending continuation finishes the forming and the "
    "wing rolls carry the belt weight",
    "[fem][trough]") {
  // The top of the range of practice (Dy 1.5 ... 7 N m). Load stepping gives up on the belt
  // weight at every load factor (the released bending flings the belt off its rolls, header of
  // bending_continuation.hpp); with 25 Newton iterations per attempt instead of the shipped
  // 100 it gives up sooner, as it does at 100, and the test takes about 30 s.
  namespace fs = std::filesystem;
  const fs::path state = fs::temp_directory_path() /
                         ("beltlab_bending_continuation_" + std::to_string(getpid()) + ".csv");
  auto scene =
      fullmodel::load_scene(std::string(BELTLAB_SOURCE_DIR) + "/data/scenes/trough_empty.toml",
                            {{"mesh.element_width", "0.08"},
                             {"mesh.element_length", "0.05"},
                             {"belt.Dy", "7.0"},
                             {"solver.max_iterations", "25"},
                             {"solver.failure_state", state.string()}});
  fullmodel::RunOptions opt;
  opt.threads = 1;
  const io::RunRecord r = fullmodel::run_scene(scene, opt);
  // The failed attempts saved their state; the run that recovered leaves none behind.
  CHECK_FALSE(fs::exists(state));
  fs::remove(state);
  // The vertical roll reactions carry the belt weight: Newton ends at |r| <= 1e-8 of the force
  // scale (the 10 kN pretension), 1e-4 N against a weight of 180 N, so 1e-6 relative holds
  // with margin (a state of the scaled belt would balance as well; the symmetry checks below
  // and the bitwise restoration test above cover the rest).
  CHECK(r.real("belt_weight_N") > 100.0);
  CHECK(r.real("equilibrium_error") < 1e-6);
  // Mirror symmetry in y (left and right wings) and in x (the belt held at mid-span: the seam
  // station carries what the middle one carries): both to the solver tolerance, 1e-6 relative.
  REQUIRE(r.results["roll_forces"].as_array()->size() == 6u);
  for (size_t st = 0; st < 2; ++st) {
    const double left = roll_value(r, 3 * st, "normal_N"),
                 right = roll_value(r, 3 * st + 2, "normal_N");
    INFO("station " << st << ": wings " << left << ", " << right);
    CHECK(std::abs(left - right) <= 1e-6 * left);
    CHECK(std::abs(roll_value(r, st, "normal_N") - roll_value(r, 3 + st, "normal_N")) <=
          1e-6 * std::max(roll_value(r, 3 + st, "normal_N"), 1.0));
  }
  // The stiff belt bridges the centre roll: as a strip simply supported at its edges on the
  // wings (B = 0.8 m, q = 113 N/m2) it sags 5 q B^4 / (384 Dy) = 0.09 m, while its centre
  // would have to come down 0.16 m from the wing contacts to touch the centre roll. So the
  // wing rolls carry it all, the centre roll (almost) nothing: below 1 % of the wing load.
  const double wing = roll_value(r, 3, "normal_N"), centre = roll_value(r, 4, "normal_N");
  INFO("middle station: wing " << wing << " N, centre " << centre << " N");
  CHECK(wing > 0.25 * r.real("belt_weight_N"));
  CHECK(centre < 0.01 * wing);
}
