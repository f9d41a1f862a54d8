// The beltlab command line: exit codes, messages, output files.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_test_support.hpp"

namespace fs = std::filesystem;

using beltlab_test::scenes;
namespace {
beltlab_test::CliResult run(const std::string& args) {
  return beltlab_test::run_beltlab(args);
}
}  // namespace

TEST_CASE("beltlab --version prints the version", "[cli]") {
  const auto r = run("--version");
  CHECK(r.code == 0);
  CHECK_THAT(r.output, Catch::Contains("beltlab"));
}

TEST_CASE("a bad --set value exits 2 naming the key", "[cli]") {
  const auto r = run("run " + scenes + "impact.toml --set dem.dt=-1 --quiet");
  CHECK(r.code == 2);
  CHECK_THAT(r.output, Catch::Contains("dem.dt") && Catch::Contains("out of range"));
}

TEST_CASE("run writes HDF5 and JSON, refuses to overwrite them, replaces with --overwrite",
          "[cli]") {
  const beltlab_test::ScratchDir scratch("beltlab_cli_out");
  const fs::path& dir = scratch.path;
  const std::string out = (dir / "r.h5").string(), json = (dir / "r.json").string();
  const std::string base = "run " + scenes +
                           "impact.toml --set impact.duration=5e-5 --quiet --out " + out +
                           " --json " + json + " --vtk " + (dir / "vtk").string();
  REQUIRE(run(base).code == 0);
  CHECK(fs::exists(out));
  CHECK(fs::exists(dir / "vtk" / "particles.pvd"));
  std::ifstream is(json);
  std::stringstream ss;
  ss << is.rdbuf();
  for (const char* k : {"\"inputs\"", "\"scene\"", "\"particles\"", "\"steps\"", "\"dt_s\"",
                        "\"wall_time_s\"", "\"particle_steps_per_s\"", "\"contacts\""})
    CHECK_THAT(ss.str(), Catch::Contains(k));
  // The HDF5 file is readable by h5py (python3-h5py is installed by scripts/install_packages.sh),
  // with units on results and the inputs echoed. Strings are fixed-length (docs/results_format.md),
  // which h5py returns as bytes.
  const std::string py =
      "/usr/bin/python3 -c \"import h5py,sys; f=h5py.File(sys.argv[1]); "
      "assert f.attrs['scene'].decode()=='impact'; assert 'dem.dt' in [k.decode() for k in "
      "f['inputs/keys'][:]]; "
      "assert f['results/dt_s'].attrs['unit'].decode()=='s'; assert "
      "f['fields/final/particles/position'].shape[1]==3\" " +
      out;
  CHECK(std::system(py.c_str()) == 0);
  const auto mtime = fs::last_write_time(out);
  const auto again = run(base);
  CHECK(again.code == 3);
  CHECK_THAT(again.output, Catch::Contains("--overwrite"));
  CHECK(fs::last_write_time(out) == mtime);
  CHECK(run(base + " --overwrite").code == 0);
}
