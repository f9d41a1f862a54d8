// The `slice` scene (seed 001 section 2.2-2.3): a slice of bulk between frictionless
// walls carried at belt speed over a stored belt shape. The belt files are made here from a
// cheap trough_empty run (the shipped file at 50 mm elements, a few seconds): its belt is 10 x
// as heavy as the real one, which stands in for the bulk load of a loaded trough (belt 90 N/m +
// bulk about 980 N/m at the full DIN cross section, seed 001's rig), so that the span sags as a
// loaded one does (about 17 mm at 10 kN and 4 m/s, DIN 22101's z = q lT^2 / (8 T_eff)).
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "../cli/cli_test_support.hpp"
#include "core/error.hpp"
#include "fullmodel/fem/belt_mesh.hpp"
#include "fullmodel/fullmodel.hpp"
#include "fullmodel/io/output_files.hpp"
#include "fullmodel/io/run_reader.hpp"
#include "fullmodel/scenes/trough_rig.hpp"

using namespace beltlab;
namespace fs = std::filesystem;

namespace {

const std::string kSource = BELTLAB_SOURCE_DIR;

// One folder per test process, removed with its files when the process ends.
const fs::path& test_dir() {
  static const beltlab_test::ScratchDir d("beltlab_slice_test");
  return d.path;
}

// One thread throughout: the cases are small, and on a shared machine an oversubscribed OpenMP
// team is many times slower (the slice ran 9 x slower on 2 threads than on 1 at a load of 14).

/// The trough_empty record the belt files come from, run once per process.
const io::RunRecord& deflected_record() {
  static const io::RunRecord r = [] {
    auto s = fullmodel::load_scene(kSource + "/data/scenes/trough_empty.toml",
                                   {{"mesh.element_length", "0.05"},
                                    {"mesh.element_width", "0.05"},
                                    {"belt.density", "11500"},
                                    {"belt.speed", "4"}});
    return fullmodel::run_scene(s, {.threads = 1});
  }();
  return r;
}

const io::Field& field(const io::RunRecord& r, const std::string& path) {
  const io::Field* f = r.find_field(path);
  if (!f) throw std::runtime_error("no field " + path);
  return *f;
}

io::Field& field(io::RunRecord& r, const std::string& path) {
  return const_cast<io::Field&>(field(std::as_const(r), path));
}

fs::path write_record(const io::RunRecord& r, const std::string& name) {
  const fs::path p = test_dir() / name;
  io::write_hdf5(r, {"test_slice", io::utc_now_iso8601()}, p.string() + ".tmp");
  fs::rename(p.string() + ".tmp", p);
  return p;
}

/// The deflected belt as trough_empty left it.
fs::path deflected_file() {
  static const fs::path p = write_record(deflected_record(), "deflected.h5");
  return p;
}

/// The same belt without longitudinal deflection: every control-point column given the cross
/// section (y, z) of the column nearest the station at x = lT (the belt on the rolls), x kept.
/// The surface is then the troughed profile extruded along x.
fs::path flat_file() {
  static const fs::path p = [] {
    io::RunRecord r = deflected_record();
    const fem::BeltMesh mesh(fullmodel::trough_strip_spec(r.config->root()));
    auto& cp = field(r, "final/belt/control_points").data;
    const double lT = r.config->root().sub("trough").real("idler_spacing");
    int i0 = 0;
    const int mid = mesh.ny() / 2;
    for (int i = 0; i < mesh.nx(); ++i)
      if (std::abs(cp[3 * mesh.cp(i, mid)] - lT) < std::abs(cp[3 * mesh.cp(i0, mid)] - lT)) i0 = i;
    for (int j = 0; j < mesh.ny(); ++j)
      for (int i = 0; i < mesh.nx(); ++i)
        for (int a = 1; a < 3; ++a) cp[3 * mesh.cp(i, j) + a] = cp[3 * mesh.cp(i0, j) + a];
    return write_record(r, "flat.h5");
  }();
  return p;
}

/// The shipped slice scene, made cheap: 10 and 20 mm particles (about 900), a 0.2 m run-in.
io::RunRecord run_slice(const fs::path& belt, std::vector<io::Override> extra = {}) {
  std::vector<io::Override> o = {{"slice.belt_file", "\"" + belt.string() + "\""},
                                 {"bulk.diameters", "[0.01, 0.02]"},
                                 {"bulk.mass_fractions", "[0.3, 0.7]"},
                                 {"slice.run_in", "0.2"}};
  o.insert(o.end(), extra.begin(), extra.end());
  return fullmodel::run_scene(fullmodel::load_scene(kSource + "/data/scenes/slice.toml", o),
                              {.threads = 1});
}

}  // namespace

TEST_CASE("slice: over an undeflected belt the slice meets no resistance", "[slice]") {
  const io::RunRecord r = run_slice(flat_file());
  const double W = r.real("bulk_weight_N");
  INFO("Fx mean " << r.real("fx_mean_N") << " N, peak " << r.real("fx_peak_N") << " N at "
                  << r.real("fx_peak_t_norm") << ", weight " << W << " N, particles "
                  << r.stats.particles << ", U from D "
                  << r.real("bulk_flexure_resistance_energy_N") << " N, walls "
                  << r.real("fx_walls_mean_N") << " N");
  // A few particles bounce over the belt edges while the bed falls in; they leave the slice
  // and carry no load (parked below the belt). At most 1 %.
  CHECK(r.real("particles_fallen_off") <= 0.01 * r.stats.particles);
  // The belt's shape does not change along x and its surface, the walls and the bulk move at
  // the same speed: the run is the settled bed at rest seen from a moving frame, the belt's
  // normal forces have no x component, and nothing deforms: no resistance. Measured by the
  // energy the slice dissipates over the span (bulk_flexure_resistance_energy_N = D / w, per
  // idler spacing): what is left is the settling that had not ended (measured 0.11 N).
  // Tolerance 0.02 W (0.9 N): a ninth of the value over the deflected belt below (8.2 N) and
  // 25 times below the belt friction, 0.51 W lT / w, that a surface velocity not matching the
  // bulk's would dissipate.
  CHECK(std::abs(r.real("bulk_flexure_resistance_energy_N")) < 0.02 * W);
  // Fx itself need not average to zero: the settled bed can hold a static x force between the
  // belt's friction and the frictionless walls (it does no work). The walls balance it: their
  // mean x force on the bulk equals Fx's mean to the momentum the bulk gains, 1 % of W.
  CHECK(r.real("fx_walls_mean_N") == Approx(r.real("fx_mean_N")).margin(0.01 * W));
  // The belt carries the slice's weight (z force of the particles on the belt = -W): the
  // walls are frictionless and carry none of it; 1 % for the bed's vertical motion.
  CHECK(r.real("fz_mean_N") == Approx(-W).epsilon(0.01));
}

TEST_CASE("slice: over the deflected belt Fx is a resistance peaking before the idler; no FEM",
          "[slice]") {
  const io::RunRecord r = run_slice(deflected_file());
  const double W = r.real("bulk_weight_N");
  INFO("Fx mean " << r.real("fx_mean_N") << " N, peak " << r.real("fx_peak_N") << " N at "
                  << r.real("fx_peak_t_norm") << ", weight " << W << " N, particles "
                  << r.stats.particles << ", impulse error " << r.real("impulse_balance_error")
                  << ", U from D " << r.real("bulk_flexure_resistance_energy_N") << " N, U "
                  << r.real("bulk_flexure_resistance_N") << " N");
  CHECK(r.real("particles_fallen_off") <= 0.01 * r.stats.particles);  // as above
  // Seed 001 figs. 5-8: Fx is a resistance (mean > 0), near zero until the largest sag, rising
  // after 0.5 lT with its peak at 0.87 ... 0.9 lT. A rigid, lossless slice would give a mean
  // of zero (its weight's and inertia's x forces integrate to zero over a span that starts and
  // ends at the same height and slope), so a positive mean is the bulk's dissipation; the
  // peak is required in the closing half of the span.
  CHECK(r.real("fx_mean_N") > 1e-3 * W);
  // The dissipation the deflection causes, beyond the flat belt's tolerance (measured 8.2 N,
  // 0.18 W; the same within 0.5 % with slice.wall_speed = belt_surface, while Fx's mean and
  // peak change by 40 and 47 %: Fx carries the friction of the bulk forced along x at v over
  // a belt whose surface moves at v cos^2 of its slope there, docs/scenes.md).
  CHECK(r.real("bulk_flexure_resistance_energy_N") > 0.02 * W);
  CHECK(r.real("fx_peak_t_norm") > 0.5);
  CHECK(r.real("fx_peak_t_norm") < 1.0);
  // One peak, as the seed's (profile_peak.hpp): the largest Fx a quarter span or more away is
  // well below it, so its position is an output (measured margin 0.82; under 0.25 the run warns:
  // the empty belt's slices that moved their peak across the span had 0.085-0.22).
  INFO("Fx peak runner-up " << r.real("fx_peak_second_N") << " N at "
                            << r.real("fx_peak_second_t_norm") << ", margin "
                            << r.real("fx_peak_margin"));
  CHECK(r.real("fx_peak_margin") > 0.25);
  CHECK(r.real("bulk_flexure_resistance_N") ==
        Approx(r.real("fx_mean_N") * r.real("idler_spacing_m") / r.real("slice_width_m")));
  // The momentum of the bulk changes by the impulse of the belt, the walls and gravity:
  // velocity Verlet's trapezoidal rule leaves only the end terms; 1e-3.
  CHECK(r.real("impulse_balance_error") < 1e-3);
  // No FEM: the belt is the stored shape rebuilt, not solved. The surface the particles met is
  // the stored one to round-off, and the record holds none of a belt solve's results.
  const auto& stored = field(deflected_record(), "final/belt/nodes").data;
  const auto& rebuilt = field(r, "slice/belt/nodes").data;
  REQUIRE(rebuilt.size() == stored.size());
  double diff = 0;
  for (size_t i = 0; i < stored.size(); ++i)
    diff = std::max(diff, std::abs(rebuilt[i] - stored[i]));
  CHECK(diff < 1e-12);
  for (const char* key : {"dofs", "newton_iterations", "cholmod_factorisations",
                          "umfpack_factorisations", "fem_dt_s", "subcycles"})
    CHECK(r.results.get(key) == nullptr);
  for (const auto& s : r.series) {
    CHECK(s.name() != "steps");
    CHECK(s.name() != "coupled");
  }
}

TEST_CASE("slice: a missing, damaged or unsuitable belt file is refused naming the key",
          "[slice]") {
  auto scene = [](const std::string& file, std::vector<io::Override> extra = {}) {
    extra.push_back({"slice.belt_file", "\"" + file + "\""});
    return fullmodel::load_scene(kSource + "/data/scenes/slice.toml", extra);
  };
  const std::string missing = (test_dir() / "no_such_trough.h5").string();
  CHECK_THROWS_AS(fullmodel::run_scene(scene(missing)), InputError);
  CHECK_THROWS_WITH(fullmodel::run_scene(scene(missing)),
                    Catch::Matchers::Contains("slice.belt_file") &&
                        Catch::Matchers::Contains(missing) &&
                        Catch::Matchers::Contains("no such file"));
  // Truncated: the first half of a good file.
  const fs::path good = deflected_file(), cut = test_dir() / "truncated.h5";
  {
    std::ifstream in(good, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut, std::ios::binary).write(bytes.data(), bytes.size() / 2);
  }
  CHECK_THROWS_AS(fullmodel::run_scene(scene(cut.string())), InputError);
  CHECK_THROWS_WITH(
      fullmodel::run_scene(scene(cut.string())),
      Catch::Matchers::Contains("slice.belt_file") && Catch::Matchers::Contains(cut.string()));
  // A trough_empty file without its belt shape.
  io::RunRecord r = deflected_record();
  std::erase_if(r.fields, [](const io::Field& f) { return f.path == "final/belt/control_points"; });
  const fs::path lacking = write_record(r, "no_control_points.h5");
  CHECK_THROWS_AS(fullmodel::run_scene(scene(lacking.string())), InputError);
  CHECK_THROWS_WITH(fullmodel::run_scene(scene(lacking.string())),
                    Catch::Matchers::Contains("slice.belt_file") &&
                        Catch::Matchers::Contains("final/belt/control_points"));
  // Walls with friction are not the seed's. The grit-wall pair is the scene's own pairs[0]; the
  // material file's pairs (grit-grit, grit-belt) come after it.
  CHECK_THROWS_AS(fullmodel::run_scene(scene(good.string(), {{"pairs.0.friction", "0.3"}})),
                  InputError);
  CHECK_THROWS_WITH(fullmodel::run_scene(scene(good.string(), {{"pairs.0.friction", "0.3"}})),
                    Catch::Matchers::Contains("slice.wall_material"));
}
