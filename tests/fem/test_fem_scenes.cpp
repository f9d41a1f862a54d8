// The belt scenes end to end on coarse meshes: equilibrium of the roll reactions with the belt
// weight and loads, symmetry of the trough, and the stops for bad input.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <string>

#include "core/error.hpp"
#include "fullmodel/fem/belt_material.hpp"
#include "fullmodel/fullmodel.hpp"

using namespace beltlab;

namespace {
std::string scene_file(const std::string& name) {
  return std::string(BELTLAB_SOURCE_DIR) + "/data/scenes/" + name + ".toml";
}
io::RunRecord run(const std::string& name, std::vector<io::Override> o) {
  auto scene = fullmodel::load_scene(scene_file(name), o);
  fullmodel::RunOptions opt;
  opt.threads = 1;
  return fullmodel::run_scene(scene, opt);
}
/// Message of the InputError a scene stops with, "" if none.
template <class E>
std::string error_of(const std::string& name, std::vector<io::Override> o) {
  try {
    run(name, std::move(o));
  } catch (const E& e) {
    return e.what();
  }
  return "";
}
double roll_value(const io::RunRecord& r, size_t k, const char* key) {
  return r.results["roll_forces"].as_array()->at(k).as_table()->get(key)->value<double>().value();
}
/// Left and right wing rolls of every station carry the same forces: 1e-6 relative;
/// the mesh, loads and supports are mirror symmetric in y, so only round-off separates them.
void check_wings_symmetric(const io::RunRecord& r, size_t stations) {
  for (size_t st = 0; st < stations; ++st)
    for (const char* key : {"normal_N", "bearing_inner_N", "bearing_outer_N"}) {
      const double left = roll_value(r, 3 * st, key), right = roll_value(r, 3 * st + 2, key);
      INFO("station " << st << " " << key << ": " << left << " vs " << right);
      CHECK(std::abs(left - right) <= 1e-6 * std::max(std::abs(left), 1e-9));
    }
}
}  // namespace

TEST_CASE("belt_span: roll reactions balance weight and load; sag near the string formula",
          "[fem]") {
  const auto r = run("belt_span", {{"span.spans", "2"}, {"mesh.element_width", "0.2"}});
  // 0.1 %; Newton converges to 1e-8 of the forces, so the balance holds to ~1e-8.
  CHECK(r.real("equilibrium_error") < 1e-3);
  // The continuous two-span belt with bending stiffness and ends on the rolls: the string
  // formula is a design estimate, within 5 % here (8 EI/(F l^2) = 0.3 % is the bending part).
  CHECK(r.real("sag_relative_to_din") == Approx(1.0).epsilon(0.05));
  CHECK(r.real("sag_ratio") > 0);
}

TEST_CASE("trough_empty: symmetric roll forces and equilibrium", "[fem]") {
  const auto r = run("trough_empty", {{"mesh.element_width", "0.08"},
                                      {"mesh.element_length", "0.05"},
                                      {"trough.periodic", "false"}});
  CHECK(r.real("equilibrium_error") < 1e-3);
  check_wings_symmetric(r, 3);
  CHECK(r.real("load_ratio") > 0);
  CHECK(r.real("sag_max_m") > 0);
}

TEST_CASE("trough_empty periodic: image stations agree, symmetric wings, equilibrium, seam",
          "[fem][periodic]") {
  const auto r =
      run("trough_empty", {{"mesh.element_width", "0.08"}, {"mesh.element_length", "0.05"}});
  // Three stations periodic: stations 0 (at the seam, carrying both sides of it) and 1 are
  // modelled, station 2 is station 0's image.
  REQUIRE(r.results["roll_forces"].as_array()->size() == 6u);
  // Equilibrium: 0.1 %; Newton leaves ~1e-8.
  CHECK(r.real("equilibrium_error") < 1e-3);
  check_wings_symmetric(r, 2);
  // The empty belt is periodic with lT as well, and the mesh (the same number of elements per
  // span) maps onto itself under x -> x + P/2, the belt held at mid-span (a mirror plane): the
  // station across the seam carries what the middle one carries, to the solver tolerance (1e-8
  // of the forces; 1e-6 kept as margin).
  for (size_t roll = 0; roll < 3; ++roll)
    for (const char* key : {"normal_N", "bearing_inner_N", "bearing_outer_N"}) {
      const double seam = roll_value(r, roll, key), middle = roll_value(r, 3 + roll, key);
      INFO("roll " << roll << " " << key << ": seam station " << seam << ", middle " << middle);
      CHECK(std::abs(seam - middle) <= 1e-6 * std::abs(middle));
    }
  // The image of xi = 0 at xi = L: same y and z, P further in x (knot-line nodes of the final
  // shape, one row of nx + 1 per eta), to round-off of the coordinates (1e-12 m).
  const io::Field* nodes = r.find_field("final/belt/nodes");
  REQUIRE(nodes != nullptr);
  const double P = r.real("period_m");
  size_t per_row = 1;  // nodes per eta row: until x falls back to the row start
  while (per_row < nodes->rows && nodes->data[3 * per_row] > nodes->data[3 * (per_row - 1)])
    ++per_row;
  REQUIRE(nodes->rows % per_row == 0);
  for (size_t row = 0; row < nodes->rows / per_row; ++row) {
    const double* first = &nodes->data[3 * row * per_row];
    const double* last = &nodes->data[3 * (row * per_row + per_row - 1)];
    CHECK(last[0] - first[0] == Approx(P).margin(1e-12));
    CHECK(std::abs(last[1] - first[1]) < 1e-12);
    CHECK(std::abs(last[2] - first[2]) < 1e-12);
  }
  // The stations end at their nominal spacing: P = 2 lT to the sag's shortening of the chord.
  CHECK(P == Approx(2.0).epsilon(1e-3));
  CHECK(r.real("load_ratio") > 0);
}

TEST_CASE("bad input: non-positive stiffness, thickness or spacing is refused by name", "[fem]") {
  for (const auto& [key, value] :
       std::vector<std::pair<std::string, std::string>>{{"belt.Ex", "0.0"},
                                                        {"belt.Dy", "-1.0"},
                                                        {"belt.thickness", "0.0"},
                                                        {"span.idler_spacing", "0.0"}}) {
    const std::string msg = error_of<InputError>("belt_span", {{key, value}});
    INFO(key << " = " << value << ": " << msg);
    CHECK(msg.find(key) != std::string::npos);
    CHECK(msg.find("allowed") != std::string::npos);
  }
  // The C++ API checks the same (callers that bypass the scene schema).
  fem::BeltMaterial m;
  m.Ex_Pa = m.Ey_Pa = m.Gxy_Pa = 1e8;
  m.thickness_m = 0.01;
  m.density_kg_m3 = 1000;
  m.Dx_Nm = 0;
  m.Dy_Nm = m.Dxy_Nm = 1;
  CHECK_THROWS_WITH(m.validate("belt"), Catch::Contains("belt.Dx"));
}

TEST_CASE("bad input: rolls that cannot touch the belt, mesh too coarse for the contact", "[fem]") {
  // Wing rolls beyond the belt edges: 0.8 m belt, centre roll 0.315 m, gap 0.3 m.
  const std::string far = error_of<InputError>("trough_empty", {{"trough.roll_gap", "0.3"}});
  INFO(far);
  CHECK(far.find("cannot touch the belt") != std::string::npos);
  const std::string coarse = error_of<InputError>("belt_span", {{"mesh.element_length", "0.1"}});
  INFO(coarse);
  CHECK(coarse.find("mesh.element_length") != std::string::npos);
  CHECK(coarse.find("too coarse") != std::string::npos);
}

TEST_CASE("bad input: a Newton solve that does not converge names step, history and state",
          "[fem]") {
  const std::string state =
      (std::filesystem::temp_directory_path() / "beltlab_fem_failure_test.csv").string();
  std::filesystem::remove(state);
  const std::string msg =
      error_of<InstabilityError>("belt_span", {{"solver.max_iterations", "1"},
                                               {"solver.load_steps", "1"},
                                               {"mesh.element_width", "0.2"},
                                               {"solver.failure_state", "\"" + state + "\""}});
  INFO(msg);
  CHECK(msg.find("did not converge") != std::string::npos);
  CHECK(msg.find("residual history") != std::string::npos);
  CHECK(msg.find("step '") != std::string::npos);
  CHECK(std::filesystem::exists(state));
  std::filesystem::remove(state);
}

TEST_CASE("pipe_empty: ZG roll forces balance, VF0 roll reactions carry the belt weight", "[fem]") {
  const std::vector<io::Override> coarse = {{"pipe.panels", "1"}, {"mesh.element_width", "0.035"}};
  auto zg = coarse;
  zg.push_back({"pipe.case", "\"ZG\""});
  const auto r0 = run("pipe_empty", zg);
  double sum = 0;
  for (size_t k = 0; k < 6; ++k) sum += roll_value(r0, k, "normal_N");
  // Without gravity the rolls only hold the belt's spring-back: their resultants cancel (the one
  // support left, a y restraint against rigid rotation, takes the rest): 1e-3 of the roll forces.
  CHECK(std::abs(r0.real("roll_reaction_sum_z_N")) < 1e-3 * sum);
  CHECK(std::abs(r0.real("roll_reaction_sum_y_N")) < 1e-3 * sum);
  // The two lower side rolls mirror each other up to the spiral of the overlap: within 1 %.
  CHECK(roll_value(r0, 1, "normal_N") == Approx(roll_value(r0, 5, "normal_N")).epsilon(0.01));
  auto vf0 = coarse;
  vf0.push_back({"pipe.case", "\"VF0\""});
  const auto r1 = run("pipe_empty", vf0);
  CHECK(r1.real("equilibrium_error") < 1e-3);
  // Without self-contact the overlap's layers pass through each other where the inner edge
  // springs out onto the rolls: their mid-surfaces come closer than one thickness t = 8 mm
  // (half of it: they cross).
  const double t = 0.008;
  CHECK(r1.real("overlap_min_distance_m") < 0.5 * t);

  // With it they stay one thickness apart, to the penalty's penetration: k_n = 1e9 Pa/m, and
  // the pressure concentrates where the outer layer's free edge bears on the inner layer
  // (measured 1.2e-4 m = 1.5 % of t, 1.2e5 Pa); 5 % of t bounds it. The layers sliding into
  // place takes tens of Newton iterations (about 220 in all), hence the larger limit.
  auto contact = vf0;
  contact.push_back({"pipe.self_contact", "true"});
  contact.push_back({"solver.max_iterations", "150"});
  const auto r2 = run("pipe_empty", contact);
  CHECK(r2.real("equilibrium_error") < 1e-3);
  CHECK(r2.real("overlap_min_distance_m") > 0.95 * t);
  CHECK(r2.real("overlap_max_penetration_m") < 0.05 * t);
  CHECK(r2.real("overlap_contact_force_N") > 0);
}
