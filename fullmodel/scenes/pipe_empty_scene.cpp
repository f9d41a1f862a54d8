#include "builtin_scenes.hpp"

#include "pipe_rig.hpp"

namespace beltlab::fullmodel::scenes {

namespace {

constexpr char kSummary[] =
    "A flat belt rolled into a pipe by closing moments on its long edges inside staggered "
    "hexagonal 6-roll panels, the moments released onto the rolls, then loaded by its weight "
    "(case VF0) or not (ZG); per-roll forces against the pipe rotation angle. Self-contact of "
    "the overlap's layers optional (pipe.self_contact, off by default).";

void declare_results(io::ResultSchema& r) {
  declare_pipe_results(r);
  r.add("equilibrium_error", "-",
        "|vertical roll reactions - belt weight| / belt weight (case VF0: with gravity)", true);
}

void declare_keys(io::SceneSchema& s) {
  declare_pipe_keys(s, {"VF0", "ZG"}, "ZG: zero gravity; VF0: belt weight");
}

void run(const io::SceneConfig& config, RunContext& ctx, io::RunRecord& rec) {
  run_pipe_without_bulk(config.root(), ctx, rec, "pipe_empty");
}

}  // namespace

SceneDefinition pipe_empty_scene() {
  // Its solver steps are the forming's converged load increments (StaticStages).
  return {"pipe_empty", kSummary, /*resumable=*/true, declare_keys, declare_results, run};
}

}  // namespace beltlab::fullmodel::scenes
