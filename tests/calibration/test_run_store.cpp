// The calibration run store keeps its runs in sequence order whatever order they are added in
// (runs of an MPI batch finish in any order), on disk as in memory; a damaged runs file is
// refused with a message.
#include <H5Cpp.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "calibration/run_store.hpp"
#include "fullmodel/io/hdf5_datasets.hpp"
#include "fullmodel/io/output_files.hpp"

using namespace beltlab::calibration;
namespace fs = std::filesystem;

TEST_CASE("the run store orders runs by sequence, not by arrival", "[calibration]") {
  const fs::path dir = fs::temp_directory_path() / "beltlab_run_store_order";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    RunStore store(dir / "runs.h5", {"mu_s"}, false);
    for (long long s : {2, 0, 3, 1}) {
      StoredRun r;
      r.target = "t";
      r.key = "k" + std::to_string(s);
      r.sequence = s;
      r.params = {0.1 * static_cast<double>(s)};
      r.value = static_cast<double>(s);
      store.add(r);
      REQUIRE(store.find(r.key)->value == static_cast<double>(s));
    }
    for (size_t i = 0; i < 4; ++i) CHECK(store.runs()[i].sequence == static_cast<long long>(i));
  }
  const RunStore reread(dir / "runs.h5", {"mu_s"}, false);
  REQUIRE(reread.runs().size() == 4);
  for (size_t i = 0; i < 4; ++i) {
    CHECK(reread.runs()[i].key == "k" + std::to_string(i));
    CHECK(reread.runs()[i].sequence == static_cast<long long>(i));
  }
  fs::remove_all(dir);
}

TEST_CASE("the run store refuses a runs file whose datasets disagree, naming the dataset",
          "[calibration][bad_input]") {
  // A runs file whose 'target' has fewer entries than 'key' (written by hand, as a damaged or
  // foreign file would be): the reader indexed every dataset by the key count before, an
  // out-of-range read; now an InputError that names the file, the dataset and the counts.
  const fs::path dir = fs::temp_directory_path() / "beltlab_run_store_mismatch";
  fs::remove_all(dir);
  fs::create_directories(dir);
  RunsFileContent content{{"mu_s", "mu_r"}, {}};
  for (int i = 0; i < 3; ++i) {
    StoredRun r;
    r.target = "t";
    r.key = "k" + std::to_string(i);
    r.sequence = i;
    r.params = {0.1 * i, 0.2};
    content.runs.push_back(r);
  }
  auto write = [&](const fs::path& file, const RunsFileContent& c, const std::string& cut) {
    // The image of `c`, with dataset `cut` rewritten with one value fewer.
    const std::string image = runs_file_image(c);
    beltlab::io::write_text_atomically(file, image);
    if (cut.empty()) return;
    H5::H5File f(file.string(), H5F_ACC_RDWR);
    f.unlink(cut);
    if (cut == "target")
      beltlab::io::write_strings(f, cut, {"t", "t"});
    else
      beltlab::io::write_numbers(f, cut, std::vector<double>{0.1, 0.2, 0.3}, 1,
                                 H5::PredType::NATIVE_DOUBLE, "-");
  };
  write(dir / "good.h5", content, "");
  CHECK(RunStore(dir / "good.h5", {"mu_s", "mu_r"}, false).runs().size() == 3);
  write(dir / "target.h5", content, "target");
  CHECK_THROWS_WITH(RunStore(dir / "target.h5", {"mu_s", "mu_r"}, false),
                    Catch::Contains("target.h5") && Catch::Contains("'target' holds 2 values") &&
                        Catch::Contains("expected 3") && Catch::Contains("--fresh"));
  write(dir / "params.h5", content, "params");
  CHECK_THROWS_WITH(RunStore(dir / "params.h5", {"mu_s", "mu_r"}, false),
                    Catch::Contains("'params' holds 3 values") && Catch::Contains("expected 6"));
  // Non-finite parameters would poison every surrogate fitted to the runs.
  content.runs[1].params[0] = std::nan("");
  write(dir / "nan.h5", content, "");
  CHECK_THROWS_WITH(RunStore(dir / "nan.h5", {"mu_s", "mu_r"}, false),
                    Catch::Contains("non-finite"));
  // A file over other parameters names both lists.
  CHECK_THROWS_WITH(RunStore(dir / "good.h5", {"mu_s"}, false),
                    Catch::Contains("[mu_s, mu_r]") && Catch::Contains("[mu_s]"));
  fs::remove_all(dir);
}
