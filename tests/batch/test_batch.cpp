// The batch layer without MPI (no launcher, one rank): job order, seeds, errors, and the two
// encodings a job and a record travel in between ranks.
#include <catch2/catch.hpp>
#include <set>

#include "batch/batch.hpp"
#include "batch/session.hpp"
#include "batch/wire.hpp"
#include "core/error.hpp"
#include "fullmodel/io/output_files.hpp"
#include "fullmodel/io/run_reader.hpp"

using namespace beltlab;

namespace {

const std::string scenes = std::string(BELTLAB_SOURCE_DIR) + "/data/scenes/";

// A packing of 40 beads settling for 20 ms: a fraction of a second, and its result depends on
// the seed (random insertion).
batch::Job tiny_packing(unsigned long long seed) {
  batch::Job j;
  j.scene = io::read_toml_file(scenes + "packing.toml");
  io::apply_overrides(j.scene, {io::parse_override("packing.particles=40"),
                                io::parse_override("packing.box_size=[0.03, 0.03, 0.06]"),
                                io::parse_override("packing.fill_top=0.05"),
                                io::parse_override("packing.settle_time=0.02"),
                                io::parse_override("packing.measure_time=0.005")});
  j.source = scenes + "packing.toml";
  j.options.threads = 1;
  j.options.seed = seed;
  return j;
}

double final_mean_z(const io::RunRecord& r) {
  const io::Field* f = r.find_field("final/particles/position");
  if (!f) FAIL("no final positions");
  double z = 0;
  for (size_t i = 0; i < f->rows; ++i) z += f->data[i * 3 + 2] / f->rows;
  return z;
}

}  // namespace

TEST_CASE("job seeds depend on the batch seed and the job index only", "[batch]") {
  std::set<unsigned long long> seen;
  for (size_t i = 0; i < 1000; ++i) {
    const auto s = batch::job_seed(7, i);
    CHECK(s == batch::job_seed(7, i));
    CHECK(s < (1ULL << 62));
    seen.insert(s);
  }
  CHECK(seen.size() == 1000);
  CHECK(batch::job_seed(7, 0) != batch::job_seed(8, 0));
}

TEST_CASE("without mpirun a session is one rank and batches run in job order", "[batch]") {
  REQUIRE_FALSE(batch::Session::launched_by_mpi());
  int argc = 1;
  char name[] = "beltlab_tests";
  char* args[] = {name, nullptr};
  char** argv = args;
  batch::Session session(argc, argv);
  CHECK(session.is_root());
  CHECK(session.size() == 1);
  CHECK_FALSE(session.distributed());
  CHECK(session.serve() == 0);
  REQUIRE(batch::Session::active() == &session);

  std::vector<batch::Job> jobs;
  for (size_t i = 0; i < 4; ++i) jobs.push_back(tiny_packing(batch::job_seed(3, i)));
  std::vector<size_t> order;
  std::vector<io::RunRecord> records(jobs.size());
  batch::run_batch(jobs, [&](batch::Outcome&& o) {
    REQUIRE_FALSE(o.error);
    CHECK(o.rank == 0);
    order.push_back(o.index);
    records[o.index] = std::move(o.record);
  });
  CHECK(order == std::vector<size_t>{0, 1, 2, 3});
  for (size_t i = 0; i < jobs.size(); ++i) CHECK(records[i].stats.seed == jobs[i].options.seed);
  // Different seeds give different packings; the same seed the same packing, whatever its place
  // in the batch (a job's result depends on the job alone).
  CHECK(final_mean_z(records[0]) != final_mean_z(records[1]));
  std::vector<batch::Job> reversed(jobs.rbegin(), jobs.rend());
  const auto again = batch::run_batch(reversed);
  for (size_t i = 0; i < jobs.size(); ++i) {
    CHECK(again[i].index == i);
    CHECK(final_mean_z(again[jobs.size() - 1 - i].record) == final_mean_z(records[i]));
  }
}

TEST_CASE("a failing job comes back as its error; the other jobs still run", "[batch]") {
  std::vector<batch::Job> jobs{tiny_packing(1), tiny_packing(2), tiny_packing(3)};
  jobs[0].options.vtk_dir = "/tmp/not_in_a_batch";
  io::apply_overrides(jobs[1].scene, {io::parse_override("dem.dt=-1")});
  const auto out = batch::run_batch(jobs);
  REQUIRE(out.size() == 3);
  CHECK_THROWS_AS(std::rethrow_exception(out[0].error), InputError);
  CHECK_THROWS_WITH(std::rethrow_exception(out[0].error), Catch::Contains("only rank 0"));
  CHECK_THROWS_WITH(std::rethrow_exception(out[1].error), Catch::Contains("dem.dt"));
  CHECK_FALSE(out[2].error);
  CHECK(out[2].record.stats.seed == 3);

  // An exception from the caller's handler ends the batch: later jobs do not run.
  int handled = 0;
  CHECK_THROWS_AS(batch::run_batch(jobs,
                                   [&](batch::Outcome&&) {
                                     ++handled;
                                     throw OutputError("stop");
                                   }),
                  OutputError);
  CHECK(handled == 1);
  batch::BatchOptions bad;
  bad.poll_interval_s = 0;
  std::string why;
  CHECK_FALSE(bad.IsValid(&why));
  CHECK_THAT(why, Catch::Contains("poll_interval_s"));
}

TEST_CASE("a job and its outcome survive the messages between ranks", "[batch][io]") {
  batch::Job job = tiny_packing(42);
  job.options.threads = 2;
  const std::string message = batch::wire::encode_job(5, job);
  CHECK(batch::wire::job_index(message) == 5);
  const batch::Job back = batch::wire::decode_job(message);
  CHECK(back.scene == job.scene);
  CHECK(back.source == job.source);
  CHECK(back.options.seed == 42);
  CHECK(back.options.threads == 2);

  batch::Outcome failed;
  failed.index = 3;
  failed.error = std::make_exception_ptr(InstabilityError("overlap blow-up"));
  const auto f = batch::wire::decode_outcome(batch::wire::encode_outcome(failed), 1);
  CHECK(f.index == 3);
  CHECK(f.rank == 1);
  CHECK_THROWS_AS(std::rethrow_exception(f.error), InstabilityError);
  CHECK_THROWS_WITH(std::rethrow_exception(f.error), "overlap blow-up");
}

TEST_CASE("a record read back from its HDF5 image writes the same file", "[batch][io]") {
  const io::RunRecord original = batch::run_job(tiny_packing(9));
  const io::RunRecord once = io::read_hdf5_image(io::hdf5_image(original, {}), "image 1");
  const io::RunRecord twice = io::read_hdf5_image(io::hdf5_image(once, {}), "image 2");
  // What the file holds comes back: the scene, inputs, statistics, every numeric result (as a
  // real), the time series and the fields.
  CHECK(once.scene == original.scene);
  // The inputs as stored, not validated (fullmodel::config_of validates them on request).
  CHECK_FALSE(once.config);
  REQUIRE_FALSE(once.inputs.empty());
  CHECK(once.inputs.toml == original.inputs.toml);
  CHECK(once.inputs.table == original.inputs.table);
  CHECK(once.stats.seed == 9);
  CHECK(once.stats.steps == original.stats.steps);
  CHECK(once.stats.wall_time_s == original.stats.wall_time_s);
  CHECK(once.warnings == original.warnings);
  for (auto&& [k, v] : original.results)
    if (v.is_number())
      CHECK(once.real(std::string(k.str())) == original.real(std::string(k.str())));
  REQUIRE(once.series.size() == original.series.size());
  for (const auto& s : original.series) {
    const auto& b = once.series_named(s.name());
    CHECK(b.rows() == s.rows());
    for (const auto& c : s.columns()) CHECK(b.column(c) == s.column(c));
  }
  REQUIRE(once.fields.size() == original.fields.size());
  for (const auto& f : original.fields) {
    bool found = false;
    for (const auto& g : once.fields)
      if (g.path == f.path) {
        found = true;
        CHECK(g.data == f.data);
        CHECK(g.cols == f.cols);
        CHECK(g.unit == f.unit);
      }
    CHECK(found);
  }
  // And the round trip is exact from then on: writing what was read loses nothing more.
  CHECK(twice.results == once.results);
  CHECK(twice.result_units == once.result_units);
  CHECK(twice.fields.size() == once.fields.size());
  CHECK_THROWS_AS(io::read_hdf5_image("not an HDF5 file", "garbage"), InputError);
}
