#include "simulator.hpp"

#include "core/error.hpp"

namespace beltlab::calibration {

void Simulator::run_all(const std::vector<RunRequest>& runs, const RunDone& done) {
  for (size_t i = 0; i < runs.size(); ++i) {
    RunResult r;
    std::exception_ptr error;
    try {
      r = run(runs[i].target, runs[i].parameters, runs[i].seed);
    } catch (const RunStopped&) {
      throw;  // a stop request is no failed run: nothing of it is stored
    } catch (...) {
      error = std::current_exception();
    }
    done(i, r, error);
  }
}

}  // namespace beltlab::calibration
