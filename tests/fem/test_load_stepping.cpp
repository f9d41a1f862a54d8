// Static load stepping (BeltProblem::solve_static): a load step whose Newton solve fails is
// halved and the ramp goes on; the state the failed attempt saved for its diagnosis is removed
// once the ramp has succeeded (a saved state means a failure), and kept
// when the ramp fails for good.
#include <unistd.h>
#include <catch2/catch.hpp>
#include <filesystem>

#include "fem_test_support.hpp"
#include "fullmodel/fem/belt_problem.hpp"

using namespace beltlab::fem;
using beltlab::Vec3;

namespace {
/// A cantilever strip (clamped at x = 0) under a dead tip force large enough that one load step
/// needs more Newton iterations than `max_iterations` allows, while halves converge.
int ramp_tip_load(int max_iterations, int steps, const std::string& state_path) {
  BeltModel model(BeltMesh(test::strip(1.0, 0.1, 16, 1)),
                  test::material(1.0, 1.0, 0.5, 0.0, 1e7, 0.01));
  BeltProblem prob(model);
  const auto& mesh = model.mesh();
  for (int j = 0; j < mesh.ny(); ++j)
    for (int i = 0; i < 2; ++i)
      for (int c = 0; c < 3; ++c) prob.fix(mesh.cp(i, j), c);
  // Tip force 3 EI / L^2 (EI = 0.1 N m2): a tip rotation of about 60 degrees.
  prob.dead_load = model.end_line_load(1, Vec3(0, 0, -3.0 * 0.1 / 0.1));
  NewtonOptions opt;
  opt.max_iterations = max_iterations;
  opt.failure_state_path = state_path;
  NewtonSolver newton(opt);
  Eigen::VectorXd x = mesh.reference();
  return prob.solve_static(newton, x, steps, "tip load");
}
}  // namespace

TEST_CASE("load stepping: a halved step recovers and leaves no failure state", "[fem]") {
  namespace fs = std::filesystem;
  const fs::path state =
      fs::temp_directory_path() / ("beltlab_load_step_" + std::to_string(getpid()) + ".csv");
  fs::remove(state);
  // How many iterations the one-step ramp needs when allowed enough.
  const int one_step = ramp_tip_load(100, 1, state.string());
  REQUIRE_FALSE(fs::exists(state));
  INFO("one load step needs " << one_step << " Newton iterations");
  REQUIRE(one_step > 4);
  // Allowed fewer, the first attempt fails (writing the state), the halves converge: the ramp
  // succeeds and the stale state is gone.
  const int limit = one_step - 1;
  const int halved = ramp_tip_load(limit, 1, state.string());
  CHECK(halved > 0);
  CHECK_FALSE(fs::exists(state));
  // Allowed one iteration, no increment converges down to 1/64: the failure stands, with its
  // state.
  CHECK_THROWS_AS(ramp_tip_load(1, 1, state.string()), NewtonFailure);
  CHECK(fs::exists(state));
  fs::remove(state);
}
