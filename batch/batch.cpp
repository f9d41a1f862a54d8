#include "batch.hpp"

#include <stdexcept>

#include "core/error.hpp"
#include "session.hpp"
#ifdef BELTLAB_HAVE_MPI
#include "mpi_world.hpp"
#endif

namespace beltlab::batch {

bool BatchOptions::IsValid(std::string* why) const {
  if (!(poll_interval_s > 0 && poll_interval_s <= 1)) {
    if (why)
      *why = "batch poll_interval_s = " + std::to_string(poll_interval_s) + " must be in (0, 1] s";
    return false;
  }
  return true;
}

void run_batch(const std::vector<Job>& jobs, const OnOutcome& on_outcome,
               const BatchOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  const Session* session = Session::active();
  if (session && session->distributed()) {
    if (!session->is_root())
      throw std::logic_error("run_batch called on MPI rank " + std::to_string(session->rank()) +
                             "; only rank 0 runs commands, the others serve");
#ifdef BELTLAB_HAVE_MPI
    mpi::dispatch(jobs, on_outcome, options, session->size());
    return;
#endif
  }
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    Outcome o;
    o.index = i;
    try {
      o.record = run_job(jobs[i]);
    } catch (const RunStopped&) {
      throw;  // a stop request ends the batch; the stopped job is no outcome
    } catch (...) {
      o.error = std::current_exception();
    }
    on_outcome(std::move(o));
  }
}

std::vector<Outcome> run_batch(const std::vector<Job>& jobs, const BatchOptions& options) {
  std::vector<Outcome> out(jobs.size());
  run_batch(
      jobs, [&](Outcome&& o) { out[o.index] = std::move(o); }, options);
  return out;
}

}  // namespace beltlab::batch
