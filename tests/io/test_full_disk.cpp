// Outputs on a full file system (core/atomic_file.hpp, cli/run_outputs.hpp, the checkpoint hook):
// no crash, no temporary file left, the results that fit kept and the others named, a restart
// file that does not fit a warning while the run goes on. The small file system is a tmpfs
// mounted for the test in a mount namespace of its own (unshare --mount: it vanishes with the
// test's shell and is seen by no other process); where that is not allowed (not root) the test
// is skipped with a message.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../restart/restart_test_support.hpp"
#include "fullmodel/io/restart_file.hpp"

namespace fs = std::filesystem;
using namespace beltlab;
using beltlab_test::scenes;
using beltlab_test::ScratchDir;
using beltlab_test::text_of;

namespace {

struct SmallDiskRun {
  int code = 0;        // beltlab's exit code
  std::string output;  // its standard output and error
  std::string files;   // `ls -A` of the small file system after the run
};

// A small file system for one test: a tmpfs mounted on `mount_point` (an empty folder in `dir`)
// inside a private mount namespace for each run, the logs and scripts in `logs`.
struct SmallDisk {
  ScratchDir dir, logs;
  fs::path mount_point;
  explicit SmallDisk(const std::string& name)
      : dir(name), logs(name + "_logs"), mount_point(dir / "disk") {
    fs::create_directories(mount_point);
  }
  // False where no private mount namespace with a tmpfs can be made (not root).
  bool available() const {
    const std::string probe =
        "unshare --mount --propagation private sh -c 'mount -t tmpfs -o "
        "size=4k beltlab_test " +
        mount_point.string() + "' > /dev/null 2>&1";
    return std::system(probe.c_str()) == 0;
  }
  // Mounts a tmpfs of `kib` KiB, runs `beltlab ARGS`, lists the file system and copies `keep` (a
  // file on it, if it exists) to `keep_to`, all in one private mount namespace.
  SmallDiskRun run(int kib, const std::string& args, const fs::path& keep = {},
                   const fs::path& keep_to = {}) const {
    const fs::path script = logs / "small_disk.sh", out = logs / "small_disk.out",
                   listing = logs / "small_disk.ls", code = logs / "small_disk.code";
    std::ofstream(script) << "mount -t tmpfs -o size=" << kib << "k beltlab_test " << mount_point
                          << " || exit 90\n"
                          << BELTLAB_BINARY << " " << args << " > " << out << " 2>&1\n"
                          << "echo $? > " << code << "\n"
                          << "ls -A " << mount_point << " > " << listing << "\n"
                          << (keep.empty() ? std::string()
                                           : "[ -f " + keep.string() + " ] && cp " + keep.string() +
                                                 " " + keep_to.string() + "\n")
                          << "exit 0\n";
    const std::string cmd =
        "unshare --mount --propagation private sh " + script.string() + " > /dev/null 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    return {std::stoi(text_of(code)), text_of(out), text_of(listing)};
  }
};

const char* const kNoNamespace =
    "skipped: no private mount namespace with a tmpfs here (unshare --mount needs root)";

}  // namespace

TEST_CASE(
    "results on a full file system: no crash, the JSON summary kept, the HDF5 file named as not "
    "written, no temporary file",
    "[io][cli][two_cores]") {
  const SmallDisk disk("beltlab_full_disk_results");
  if (!disk.available()) {
    WARN(kNoNamespace);
    return;
  }
  const fs::path& mounted = disk.mount_point;
  // 2000 beads, a few steps: the JSON summary is 7 kB, the HDF5 file about 0.2 MB.
  const std::string run = "run " + scenes +
                          "packing.toml --set packing.particles=2000 "
                          "--set packing.settle_time=0.0002 --set packing.measure_time=0 "
                          "--threads 2 --quiet --out " +
                          (mounted / "run.h5").string() + " --json " +
                          (mounted / "run.json").string();
  SmallDiskRun r = disk.run(64, run);
  INFO(r.output);
  CHECK(r.code == 3);  // an output error, not a crash (139 before)
  CHECK_THAT(r.output,
             Catch::Contains("not all its results were written") &&
                 Catch::Contains("not written: --out '" + (mounted / "run.h5").string()) &&
                 Catch::Contains("No space left on device") &&
                 Catch::Contains("written: --json '" + (mounted / "run.json").string()));
  CHECK(r.files == "run.json\n");  // the summary kept; no HDF5 file, no temporary file

  // A file system too small for the summary too (one 4 KiB page): nothing written, nothing left.
  r = disk.run(4, run);
  INFO(r.output);
  CHECK(r.code == 3);
  CHECK_THAT(r.output, Catch::Contains("not written: --json") &&
                           Catch::Contains("not written: --out") &&
                           Catch::Contains("written: none"));
  CHECK(r.files.empty());
}

TEST_CASE(
    "a restart file that does not fit on the disk is a warning: the previous one is kept, the run "
    "goes on and resumes from it bitwise",
    "[io][restart][cli][two_cores]") {
  const SmallDisk disk("beltlab_full_disk_restart");
  if (!disk.available()) {
    WARN(kNoNamespace);
    return;
  }
  const ScratchDir& dir = disk.dir;
  const ScratchDir& logs = disk.logs;
  // The small heap (kSmallHeapRun), a restart file every 2000 steps. Its files grow
  // with the time series, so a disk of 1.5 times the last one holds the first files but not
  // two of the later ones side by side: from one step on, every file fails.
  const std::string& heap = beltlab_test::kSmallHeapRun;
  REQUIRE(beltlab_test::shell(heap + " --out " + (dir / "full.h5").string() +
                                  " --checkpoint-every 2000 --checkpoint " +
                                  (dir / "sizing.restart").string(),
                              logs / "full.log") == 0);
  const auto last_size = fs::file_size(dir / "sizing.restart");
  const int kib = static_cast<int>(1.5 * static_cast<double>(last_size) / 1024);
  const fs::path ckpt = disk.mount_point / "run.restart", kept = dir / "kept.restart";
  const SmallDiskRun r = disk.run(kib,
                                  heap + " --out " + (dir / "ran_on.h5").string() +
                                      " --checkpoint-every 2000 --checkpoint " + ckpt.string(),
                                  ckpt, kept);
  INFO(r.output);
  CHECK(r.code == 0);  // the run went on to its end and wrote its results
  CHECK(fs::exists(dir / "ran_on.h5"));
  CHECK_THAT(r.output, Catch::Contains("warning: restart file not written at solver step") &&
                           Catch::Contains("No space left on device"));
  // The file kept is the last one written, as the last warning says.
  const std::string note = "still holds solver step ";
  const auto at = r.output.rfind(note);
  REQUIRE(at != std::string::npos);
  const long long kept_step = std::stoll(r.output.substr(at + note.size()));
  CHECK(kept_step >= 2000);
  CHECK(r.files == "run.restart\n");  // no temporary file
  REQUIRE(fs::exists(kept));
  CHECK(io::read_restart_file(kept).step_count == kept_step);

  // Resumed from the kept file (its restart files now go to the plain folder left by the
  // mount), the run ends as the unbroken one.
  REQUIRE(beltlab_test::shell(
              "run --resume " + kept.string() + " --quiet --out " + (dir / "resumed.h5").string(),
              logs / "resume.log") == 0);
  CHECK(beltlab_test::same_hdf5(dir / "full.h5", dir / "resumed.h5", logs.path));
}
