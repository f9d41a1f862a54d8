// The `pipe` scene: the empty cases build no DEM, and a filled pipe's rolls
// carry the belt and the bulk. The shipped data/scenes/pipe.toml made cheap: one panel (the bulk
// over its whole pitch), 35 mm elements across, 30 mm particles (about 500 at VF 40 %).
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "fullmodel/fullmodel.hpp"

using namespace beltlab;

namespace {

io::RunRecord run_small_pipe(const std::string& load_case, std::vector<io::Override> extra = {}) {
  std::vector<io::Override> o = {{"pipe.case", "\"" + load_case + "\""},
                                 {"pipe.panels", "1"},
                                 {"mesh.element_width", "0.035"},
                                 {"bulk.diameters", "[0.03]"},
                                 {"bulk.mass_fractions", "[1.0]"}};
  o.insert(o.end(), extra.begin(), extra.end());
  auto s = fullmodel::load_scene(std::string(BELTLAB_SOURCE_DIR) + "/data/scenes/pipe.toml", o);
  return fullmodel::run_scene(s, {.threads = 2});
}

}  // namespace

TEST_CASE("pipe: the zero-gravity case builds no particles and its roll forces balance",
          "[coupling][pipe][two_cores]") {
  const io::RunRecord r = run_small_pipe("ZG");
  // A scene builds only what it needs: no DEM system, no particles, no DEM time step.
  CHECK(r.stats.particles == 0);
  CHECK_FALSE(r.results.contains("particles_inserted"));
  CHECK_FALSE(r.results.contains("dem_dt_s"));
  // Without gravity the rolls only hold the belt's own forming stress: the resultants of the
  // six roll forces cancel. Vertically to the Newton tolerance (1e-9 of the force scale);
  // sideways up to the reaction of the one control point held in y against the rigid rotation
  // (measured 2.4e-5 of the sum): 1e-4.
  const double sum = r.real("middle_panel_normal_sum_N");
  REQUIRE(sum > 0);
  CHECK(std::abs(r.real("roll_reaction_sum_z_N")) < 1e-6 * sum);
  CHECK(std::abs(r.real("roll_reaction_sum_y_N")) < 1e-4 * sum);
}

TEST_CASE("pipe: a VF40 fill loads the rolls with the belt and bulk weight",
          "[coupling][pipe][two_cores]") {
  const io::RunRecord r = run_small_pipe("VF40", {{"run.settle_time", "1.5"},
                                                  {"run.couple_time", "0.01"},
                                                  {"run.measure_time", "0.01"},
                                                  {"run.static_iterations", "2"},
                                                  {"run.insertion_rounds", "3"}});
  INFO("rolls after the static coupling "
       << r.real("static_roll_reaction_sum_z_N") << " N, belt " << r.real("belt_weight_N")
       << " N, bulk " << r.real("bulk_weight_N") << " N, particles " << r.stats.particles
       << ", bed rms speed " << r.real("bed_rms_speed_m_s") << " m/s");
  CHECK(r.real("particles_inserted") > 300);
  // The fill reaches the case's volume within 3 % (insertion in rounds).
  CHECK(std::abs(r.real("fill_achieved") / 0.4 - 1) < 0.03);
  CHECK(r.real("lost_particles") == 0);
  // The static load path: the belt loaded with the settled bed's mean contact forces puts
  // belt + bulk weight on the rolls. Each round's window counts once the bed's mean forces carry
  // its weight to run.static_support_tolerance (0.5 %): a bed still re-settling after the belt
  // moved carries less or more (1.4 % here after two rounds of one 50 ms window each, before
  // 2026-12-18; -4.8 % on the full VF80 with the overlap at 180 deg). The rolls then carry belt
  // + bulk weight to that tolerance times the bulk's share of the weight, plus the static
  // solve's residual (1e-6 of the force scale): 0.6 %.
  INFO("bed support error " << r.real("static_bed_support_error") << " after "
                            << r.real("static_bed_windows") << " windows");
  CHECK(std::abs(r.real("static_bed_support_error")) <= 0.005);
  CHECK(std::abs(r.real("static_roll_reaction_error")) < 0.006);
  // Both lumpings are partitions of unity: round-off only.
  CHECK(r.real("force_balance_error") < 1e-12);
  // The energy budget of the coupled window closes once the rolls' and the overlap's work on
  // the belt is counted (their penalty energy changes as the bed settles; without it a quick
  // VF80 window gave -2.0): the residual is the integrator's numerical dissipation and
  // round-off. Measured 7e-9 here (the contacts did 2.0 mJ of 2.7 mJ work in), 1.7e-6 over a
  // quick VF80 window of 50 ms; 1e-3 is far below any missing term of that size.
  INFO("energy balance error " << r.real("energy_balance_error") << ", contacts' work "
                               << r.real("energy_work_belt_contacts_J") << " J, work in "
                               << r.real("energy_work_in_J") << " J");
  CHECK(std::abs(r.real("energy_balance_error")) < 1e-3);
  // The static coupling converges: the second round moves a middle-panel roll force by a few
  // per cent of the panel's sum at most (the bed re-settling by the belt's small deflection).
  CHECK(r.real("static_coupling_change") < 0.05);
}

TEST_CASE("pipe: a static coupling window whose bed does not carry its weight is not taken",
          "[coupling][pipe][two_cores]") {
  // A tolerance that no window meets (the bed's forces scatter by more than 1e-6 of its weight
  // from window to window): every round takes all run.static_max_windows windows and warns,
  // naming the keys, and the last window's forces still load the belt.
  const io::RunRecord r = run_small_pipe("VF40", {{"run.settle_time", "0.6"},
                                                  {"run.measure_time", "0"},
                                                  {"run.static_iterations", "1"},
                                                  {"run.insertion_rounds", "1"},
                                                  {"run.static_support_tolerance", "1e-6"},
                                                  {"run.static_max_windows", "2"}});
  CHECK(r.real("static_bed_windows") == 2);
  CHECK(std::abs(r.real("static_bed_support_error")) > 1e-6);
  bool warned = false;
  for (const auto& w : r.warnings)
    warned = warned || (w.find("run.static_max_windows") != std::string::npos &&
                        w.find("carry its weight") != std::string::npos);
  CHECK(warned);
  CHECK(r.real("static_roll_reaction_sum_z_N") > r.real("belt_weight_N"));
}
