#include "scene.hpp"

namespace beltlab::fullmodel {

RunContext::RunContext(const RunOptions& options)
    : options_(options), progress_(options.quiet), rng_(options.seed), checkpoints_(options) {
  if (!options_.vtk_dir.empty())
    vtk_ = std::make_unique<io::VtkSeriesWriter>(options_.vtk_dir, options_.overwrite);
}

double record_wall_time(io::RunRecord& rec, std::chrono::steady_clock::time_point start,
                        double earlier_wall_time_s) {
  const double wall_s =
      earlier_wall_time_s +
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rec.set("wall_time_s", wall_s, "s");
  return wall_s;
}

}  // namespace beltlab::fullmodel
