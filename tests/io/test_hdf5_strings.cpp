// The string layer of every beltlab HDF5 file (fullmodel/io/hdf5_datasets.*): strings are
// fixed-length and come back exactly, and a variable-length string (the route by which a damaged
// file hung libhdf5 1.10.8 in the fuzzer) is refused by name before HDF5 reads its heap.
#include <H5Cpp.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../cli/cli_test_support.hpp"
#include "core/error.hpp"
#include "fullmodel/io/hdf5_datasets.hpp"
#include "fullmodel/io/run_reader.hpp"

using namespace beltlab;
namespace fs = std::filesystem;

namespace {
// A file of this name in a folder of the test process, removed with it when the process ends.
fs::path fresh_file(const std::string& name) {
  static const beltlab_test::ScratchDir dir("beltlab_test_hdf5_strings");
  const fs::path f = dir / name;
  fs::remove(f);
  return f;
}
}  // namespace

TEST_CASE("HDF5 strings are fixed-length and round-trip exactly", "[io]") {
  const fs::path f = fresh_file("beltlab_test_strings.h5");
  // Empty strings (HDF5 has no zero-length type: one pad byte), a long one, and lists whose
  // members differ in length: each comes back byte for byte, padding stripped.
  const std::string long_text(70000, 'x');
  const std::vector<std::string> list = {"", "m", "kg m^-3", "N"};
  {
    H5::H5File h(f.string(), H5F_ACC_TRUNC);
    H5::Group root = h.openGroup("/");
    io::write_string_attribute(root, "empty", "");
    io::write_string_attribute(root, "unit", "N m");
    io::write_string_dataset(root, "long", long_text);
    io::write_strings(root, "list", list);
    io::write_strings(root, "none", {});
  }
  H5::H5File h(f.string(), H5F_ACC_RDONLY);
  H5::Group root = h.openGroup("/");
  CHECK(io::read_string_attribute(root, "empty").empty());
  CHECK(io::read_string_attribute(root, "unit") == "N m");
  CHECK(root.openAttribute("unit").getStrType().isVariableStr() == false);
  CHECK(io::read_strings(root, "long") == std::vector<std::string>{long_text});
  CHECK(io::read_strings(root, "list") == list);
  CHECK(io::read_strings(root, "none").empty());
}

TEST_CASE("variable-length strings are refused with the object's name", "[io]") {
  const fs::path f = fresh_file("beltlab_test_vlen.h5");
  {
    H5::H5File h(f.string(), H5F_ACC_TRUNC);
    H5::Group root = h.openGroup("/");
    H5::StrType vlen(H5::PredType::C_S1, H5T_VARIABLE);
    const char* value = "beltlab-run-2";
    root.createAttribute("format", vlen, H5::DataSpace(H5S_SCALAR)).write(vlen, &value);
  }
  H5::H5File h(f.string(), H5F_ACC_RDONLY);
  H5::Group root = h.openGroup("/");
  CHECK_THROWS_WITH(io::read_string_attribute(root, "format"),
                    Catch::Contains("attribute 'format' is a variable-length string"));
  // The run reader names the file too.
  CHECK_THROWS_WITH(io::read_hdf5(f),
                    Catch::Contains(f.string()) && Catch::Contains("variable-length string"));
}

TEST_CASE("the fuzzer's hanging run file is refused at once", "[io]") {
  // bench/fuzz_findings/run_reader_hang_vlen_attribute.bin: a beltlab-run-1 file whose damaged
  // global heap made H5Aread loop forever in libhdf5 1.10.8. It must now be an InputError, read
  // in well under 10 s (it takes 0.05 s; the bound is loose so a loaded machine cannot make it
  // flaky). Should the hang come back, ctest's per-test timeout (900 s) ends the test as failed.
  const fs::path bin =
      fs::path(BELTLAB_SOURCE_DIR) / "bench/fuzz_findings/run_reader_hang_vlen_attribute.bin";
  std::ifstream in(bin, std::ios::binary);
  REQUIRE(in);
  std::stringstream bytes;
  bytes << in.rdbuf();
  const auto start = std::chrono::steady_clock::now();
  CHECK_THROWS_AS(io::read_hdf5_image(bytes.str(), "reproducer"), InputError);
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < 10.0);
}

TEST_CASE("every damaged run file the fuzzer found is refused with an InputError", "[io]") {
  // bench/fuzz_findings/run_reader_*.bin: inputs on which the run reader hung, ran out of memory
  // or libhdf5 misbehaved (a leak, a 240 TB request, a read of freed memory). Each must come back
  // as an InputError naming the file from io::read_hdf5, which parses in a child process. The
  // ones beltlab's own checks refuse before libhdf5 goes wrong (not named libhdf5_*) must do so
  // in this process too, as file images (how MPI ranks' records are read).
  int found = 0;
  for (const auto& e :
       fs::directory_iterator(fs::path(BELTLAB_SOURCE_DIR) / "bench/fuzz_findings")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("run_reader_", 0) != 0) continue;
    ++found;
    INFO(name);
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    CHECK_THROWS_WITH(io::read_hdf5(e.path()), Catch::Contains(e.path().string()));
    if (name.find("libhdf5") == std::string::npos)
      CHECK_THROWS_WITH(io::read_hdf5_image(bytes.str(), name), Catch::Contains(name));
  }
  CHECK(found >= 5);
}
