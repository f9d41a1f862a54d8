#include "mpi_world.hpp"

// The C API only: Open MPI's and MPICH's C++ bindings are deprecated.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <atomic>
#include <chrono>
#include <climits>
#include <thread>

#include "core/error.hpp"
#include "core/stop_request.hpp"
#include "wire.hpp"

namespace beltlab::batch::mpi {

namespace {

enum Tag : int { kJob = 1, kStop = 2, kOutcome = 3 };

void send(const std::string& bytes, int to, int tag) {
  if (bytes.size() > static_cast<size_t>(INT_MAX))
    throw OutputError("a batch message of " + std::to_string(bytes.size()) +
                      " bytes exceeds MPI's 2 GiB message size");
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

// A waiting message from `from` with `tag` (MPI_ANY_* allowed), without blocking.
bool waiting(int from, int tag, MPI_Status& status) {
  int flag = 0;
  MPI_Iprobe(from, tag, MPI_COMM_WORLD, &flag, &status);
  return flag != 0;
}

std::string receive(const MPI_Status& status) {
  int n = 0;
  MPI_Get_count(&status, MPI_BYTE, &n);
  std::string bytes(static_cast<size_t>(n), '\0');
  MPI_Recv(bytes.data(), n, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return bytes;
}

bool is_stop(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const RunStopped&) {
    return true;
  } catch (...) {
    return false;
  }
}

void nap(const BatchOptions& options) {
  std::this_thread::sleep_for(std::chrono::duration<double>(options.poll_interval_s));
}

// Progress lines of several ranks would interleave on one terminal: jobs run quiet.
Outcome run_quietly(std::size_t index, Job job) {
  Outcome o;
  o.index = index;
  job.options.quiet = true;
  try {
    o.record = run_job(job);
  } catch (...) {
    o.error = std::current_exception();
  }
  return o;
}

// Rank 0's own jobs, one at a time in a thread of their own (no MPI calls there).
class LocalRunner {
 public:
  bool busy() const { return busy_; }
  bool finished() const { return done_.load(); }
  void start(std::size_t index, const Job& job) {
    busy_ = true;
    done_ = false;
    thread_ = std::thread([this, index, &job] {
      outcome_ = run_quietly(index, job);
      done_ = true;
    });
  }
  Outcome collect() {
    thread_.join();
    busy_ = false;
    return std::move(outcome_);
  }
  ~LocalRunner() {
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::thread thread_;
  std::atomic<bool> done_{false};
  bool busy_ = false;
  Outcome outcome_;
};

}  // namespace

void init(int& argc, char**& argv, int& rank, int& size) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
}

void finish(int rank, int size) {
  if (rank == 0)
    for (int r = 1; r < size; ++r) send(std::string(), r, kStop);
  MPI_Finalize();
}

void serve(const BatchOptions& options) {
  for (;;) {
    MPI_Status status;
    if (!waiting(0, MPI_ANY_TAG, status)) {
      nap(options);
      continue;
    }
    const std::string message = receive(status);
    if (status.MPI_TAG == kStop) return;
    Outcome o;
    o.index = wire::job_index(message);
    try {
      o = run_quietly(o.index, wire::decode_job(message));
    } catch (...) {
      o.error = std::current_exception();
    }
    std::string reply = wire::encode_outcome(o);
    if (reply.size() > static_cast<size_t>(INT_MAX)) {
      o.record = {};
      o.error = std::make_exception_ptr(OutputError(
          "the record of job " + std::to_string(o.index) + " (" + std::to_string(reply.size()) +
          " bytes as HDF5) is too large for one MPI message (2 GiB)"));
      reply = wire::encode_outcome(o);
    }
    send(reply, 0, kOutcome);
  }
}

void dispatch(const std::vector<Job>& jobs, const OnOutcome& on_outcome,
              const BatchOptions& options, int size) {
  std::size_t next = 0;
  int remote_running = 0;
  std::exception_ptr failure;  // from on_outcome or sending: start nothing more, then rethrow
  auto pass_on = [&](Outcome&& o) {
    if (failure) return;
    if (o.error && is_stop(o.error)) {
      // A job stopped by a stop request (mpirun passes SIGTERM on to every rank): no outcome;
      // nothing more is started, the running jobs stop at their next safe point.
      failure = o.error;
      return;
    }
    try {
      on_outcome(std::move(o));
    } catch (...) {
      failure = std::current_exception();
    }
  };
  auto hand_out = [&](int rank) {
    if (failure || next >= jobs.size()) return;
    try {
      send(wire::encode_job(next, jobs[next]), rank, kJob);
      ++next;
      ++remote_running;
    } catch (...) {
      failure = std::current_exception();
    }
  };
  LocalRunner local;
  auto start_local = [&] {
    if (options.root_runs_jobs && !failure && next < jobs.size()) {
      local.start(next, jobs[next]);
      ++next;
    }
  };
  for (int r = 1; r < size; ++r) hand_out(r);
  start_local();
  while (remote_running > 0 || local.busy()) {
    if (!failure && stop_requested())
      failure = std::make_exception_ptr(RunStopped(
          std::string("batch stopped by ") + stop_signal_name() + " before its end", false));
    bool progressed = false;
    if (local.busy() && local.finished()) {
      // Through the same HDF5 image as a remote record, so that a record does not depend on
      // the rank that ran it.
      pass_on(wire::decode_outcome(wire::encode_outcome(local.collect()), 0));
      start_local();
      progressed = true;
    }
    MPI_Status status;
    if (remote_running > 0 && waiting(MPI_ANY_SOURCE, kOutcome, status)) {
      const int rank = status.MPI_SOURCE;
      --remote_running;
      pass_on(wire::decode_outcome(receive(status), rank));
      hand_out(rank);
      progressed = true;
    }
    if (!progressed) nap(options);
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace beltlab::batch::mpi
