// Results files: HDF5 readable with units and inputs, JSON summary keys, no silent overwrite.
#include <H5Cpp.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "../cli/cli_test_support.hpp"
#include "core/error.hpp"
#include "fullmodel/io/output_files.hpp"
#include "fullmodel/io/run_reader.hpp"

using namespace beltlab;
namespace fs = std::filesystem;

namespace {
io::RunRecord sample_record() {
  io::RunRecord r;
  r.scene = "test";
  r.set("sag_max_m", 0.0123, "m");
  r.set("steps_done", 42LL);
  toml::array rolls;
  rolls.push_back(toml::table{{"station", 1}, {"normal_N", 100.5}});
  r.set_node("roll_forces", std::move(rolls), {{"normal_N", "N"}});
  auto& s = r.add_series("dem", {"time", "energy"}, {"s", "J"});
  s.append({0.0, 1.0});
  s.append({0.1, 0.5});
  r.fields.push_back({"final/particles/radius", 2, 1, {0.001, 0.002}, "m"});
  r.stats.steps = 42;
  return r;
}
}  // namespace

TEST_CASE("HDF5 results hold results with units, series and fields", "[io]") {
  const beltlab_test::ScratchDir dir("beltlab_test_h5");
  const fs::path f = dir / "run.h5";
  io::write_hdf5(sample_record(), {"beltlab test", "2026-01-01T00:00:00Z"}, f);
  H5::H5File h(f.string(), H5F_ACC_RDONLY);
  double v = 0;
  H5::DataSet d = h.openDataSet("/results/sag_max_m");
  d.read(&v, H5::PredType::NATIVE_DOUBLE);
  CHECK(v == 0.0123);
  H5::Attribute u = d.openAttribute("unit");
  std::string unit;
  u.read(u.getStrType(), unit);
  CHECK(unit == "m");
  std::vector<double> t(2);
  h.openDataSet("/time_series/dem/energy").read(t.data(), H5::PredType::NATIVE_DOUBLE);
  CHECK(t[1] == 0.5);
  CHECK(h.nameExists("/results/roll_forces/0/normal_N"));
  CHECK(h.nameExists("/fields/final/particles/radius"));
  // No temporary file is left behind (atomic write).
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir.path))
    files += e.path().filename().string()[0] == '.';
  CHECK(files == 0);
}

TEST_CASE("a results file read back (in the isolated reader) gives the record written", "[io]") {
  // io::read_hdf5 parses in a child process and hands the record back as an image: what comes
  // back is what was written (numbers as reals), from a file at a real path (the core driver
  // must not open that path instead of the image: a slice's belt file failed so).
  const beltlab_test::ScratchDir dir("beltlab_test_read_back");
  const fs::path f = dir / "run.h5";
  const io::RunRecord written = sample_record();
  io::write_hdf5(written, {"beltlab test", "2026-01-01T00:00:00Z"}, f);
  const io::RunRecord r = io::read_hdf5(f);
  CHECK(r.scene == "test");
  CHECK(r.real("sag_max_m") == 0.0123);
  CHECK(r.real("steps_done") == 42.0);
  CHECK(r.result_units.at("sag_max_m") == "m");
  CHECK(r.stats.steps == 42);
  REQUIRE(r.fields.size() == written.fields.size());
  CHECK(r.fields[0].data == written.fields[0].data);
  // Columns come back in name order: energy, time.
  CHECK(r.series_named("dem").column(0) == std::vector<double>{1.0, 0.5});
}

TEST_CASE("existing outputs are refused without --overwrite", "[io]") {
  const beltlab_test::ScratchDir dir("beltlab_test_exists");
  const fs::path f = dir / "r.json";
  std::ofstream(f) << "{}";
  CHECK_THROWS_AS(io::check_output_path(f, false, "--json"), OutputError);
  CHECK_NOTHROW(io::check_output_path(f, true, "--json"));
  CHECK_THROWS_WITH(io::check_output_path("/nonexistent_dir/x.h5", true, "--out"),
                    Catch::Contains("does not exist"));
}

TEST_CASE("JSON summary has the run statistics and results at top level", "[io]") {
  const auto json = io::to_json(io::summary_table(sample_record(), {"x", "y"}));
  for (const char* k : {"\"scene\"", "\"particles\"", "\"steps\"", "\"dt_s\"", "\"wall_time_s\"",
                        "\"particle_steps_per_s\"", "\"sag_max_m\"", "\"units\""})
    CHECK_THAT(json, Catch::Contains(k));
}
