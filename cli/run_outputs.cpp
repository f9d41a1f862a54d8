#include "cli/run_outputs.hpp"

#include <filesystem>
#include <iostream>

#include "core/error.hpp"

namespace beltlab::cli {

namespace fs = std::filesystem;

RunOutputs::RunOutputs(RunOutputPaths paths) : paths_(std::move(paths)) {
  if (!paths_.out.empty()) io::check_output_path(paths_.out, paths_.overwrite, "--out");
  if (!paths_.json.empty()) io::check_output_path(paths_.json, paths_.overwrite, "--json");
  if (!paths_.vtk_dir.empty()) io::check_output_folder(paths_.vtk_dir, "--vtk");
  for (const auto& [path, what] : {std::pair{paths_.out, "--out"},
                                   {paths_.json, "--json"},
                                   {paths_.checkpoint, "--checkpoint"}})
    if (!path.empty()) locks_.emplace_back(path, what);
}

int RunOutputs::write(const io::RunRecord& record, const io::RunMeta& meta) const {
  std::vector<std::string> written, failed;
  const auto attempt = [&](const std::string& path, const char* what, const auto& write_it) {
    if (path.empty()) return;
    try {
      write_it();
      written.push_back(what + std::string(" '") + path + "'");
    } catch (const OutputError& e) {
      failed.push_back(what + std::string(" '") + path + "': " + e.what());
    }
  };
  // The summary first: it is small, and kept where the HDF5 file does not fit.
  attempt(paths_.json, "--json", [&] {
    io::write_text_atomically(paths_.json, io::to_json(io::summary_table(record, meta)));
  });
  attempt(paths_.out, "--out", [&] { io::write_hdf5(record, meta, paths_.out); });
  if (failed.empty()) return 0;
  std::cerr << "beltlab: output error: the run ended but not all its results were written:\n";
  for (const auto& f : failed) std::cerr << "  not written: " << f << "\n";
  for (const auto& w : written) std::cerr << "  written: " << w << "\n";
  if (written.empty()) std::cerr << "  written: none\n";
  if (!paths_.checkpoint.empty() && fs::exists(paths_.checkpoint))
    std::cerr << "  the restart file '" << paths_.checkpoint << "' is kept: `beltlab run --resume "
              << paths_.checkpoint
              << " --out FILE --json FILE` repeats the steps since it and writes them elsewhere\n";
  return 3;
}

}  // namespace beltlab::cli
