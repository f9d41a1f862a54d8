#include "wire.hpp"

#include <cstdint>
#include <cstring>
#include <sstream>

#include "core/error.hpp"
#include "fullmodel/io/output_files.hpp"
#include "fullmodel/io/run_reader.hpp"

namespace beltlab::batch::wire {

namespace {

// Both messages start with the job's index; ranks of one run share a binary and an architecture.
std::string header(std::size_t index) {
  const std::uint64_t i = index;
  return std::string(reinterpret_cast<const char*>(&i), sizeof i);
}

std::size_t read_index(const std::string& message) {
  std::uint64_t i = 0;
  if (message.size() < sizeof i) throw InputError("batch message shorter than its header");
  std::memcpy(&i, message.data(), sizeof i);
  return static_cast<std::size_t>(i);
}

// The kinds of error a job can raise; everything else arrives as a plain runtime_error.
enum class Kind : char {
  kRecord = 'R',
  kInput = 'I',
  kInstability = 'U',
  kOutput = 'O',
  kStopped = 'S',  // a stop request (SIGTERM) reached the job: never kept as a failed run
  kOther = 'E'
};

Kind classify(const std::exception_ptr& error, std::string& message) {
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    message = e.what();
    if (dynamic_cast<const InputError*>(&e)) return Kind::kInput;
    if (dynamic_cast<const InstabilityError*>(&e)) return Kind::kInstability;
    if (dynamic_cast<const OutputError*>(&e)) return Kind::kOutput;
    if (dynamic_cast<const RunStopped*>(&e)) return Kind::kStopped;
  } catch (...) {
    message = "unknown exception";
  }
  return Kind::kOther;
}

std::exception_ptr rebuild(Kind kind, const std::string& message) {
  switch (kind) {
    case Kind::kInput:
      return std::make_exception_ptr(InputError(message));
    case Kind::kInstability:
      return std::make_exception_ptr(InstabilityError(message));
    case Kind::kOutput:
      return std::make_exception_ptr(OutputError(message));
    case Kind::kStopped:
      return std::make_exception_ptr(RunStopped(message, false));
    default:
      return std::make_exception_ptr(std::runtime_error(message));
  }
}

}  // namespace

std::size_t job_index(const std::string& message) {
  return read_index(message);
}

std::string encode_job(std::size_t index, const Job& job) {
  const auto& o = job.options;
  toml::table options{{"threads", o.threads},
                      {"seed", static_cast<std::int64_t>(o.seed)},
                      {"quiet", o.quiet},
                      {"vtk_dir", o.vtk_dir},
                      {"vtk_every", static_cast<std::int64_t>(o.vtk_every)},
                      {"overwrite", o.overwrite}};
  toml::table t{{"source", job.source}, {"options", options}, {"scene", job.scene}};
  std::ostringstream os;
  os << t;
  return header(index) + os.str();
}

Job decode_job(const std::string& message) {
  read_index(message);
  toml::table t;
  try {
    t = toml::parse(std::string_view(message).substr(sizeof(std::uint64_t)));
  } catch (const toml::parse_error& e) {
    throw InputError("batch job message is not TOML: " + std::string(e.description()));
  }
  const auto* scene = t["scene"].as_table();
  const auto* options = t["options"].as_table();
  if (!scene || !options) throw InputError("batch job message without scene or options");
  Job job;
  job.scene = *scene;
  job.source = t["source"].value_or(std::string());
  const toml::table& o = *options;
  job.options.threads = static_cast<int>(o["threads"].value_or(std::int64_t{0}));
  job.options.seed = static_cast<unsigned long long>(o["seed"].value_or(std::int64_t{1}));
  job.options.quiet = o["quiet"].value_or(true);
  job.options.vtk_dir = o["vtk_dir"].value_or(std::string());
  job.options.vtk_every = o["vtk_every"].value_or(std::int64_t{0});
  job.options.overwrite = o["overwrite"].value_or(false);
  return job;
}

std::string encode_outcome(const Outcome& outcome) {
  Kind kind = Kind::kRecord;
  std::string payload;
  if (outcome.error) {
    kind = classify(outcome.error, payload);
  } else {
    try {
      payload = io::hdf5_image(outcome.record, {});
    } catch (...) {
      kind = classify(std::current_exception(), payload);
    }
  }
  return header(outcome.index) + static_cast<char>(kind) + payload;
}

Outcome decode_outcome(const std::string& message, int rank) {
  Outcome o;
  o.index = read_index(message);
  o.rank = rank;
  const std::size_t head = sizeof(std::uint64_t) + 1;
  if (message.size() < head) throw InputError("batch outcome message shorter than its header");
  const Kind kind = static_cast<Kind>(message[head - 1]);
  const std::string payload = message.substr(head);
  if (kind != Kind::kRecord) {
    o.error = rebuild(kind, payload);
    return o;
  }
  try {
    o.record = io::read_hdf5_image(
        payload, "record of job " + std::to_string(o.index) + " from rank " + std::to_string(rank));
  } catch (...) {
    o.error = std::current_exception();
  }
  return o;
}

}  // namespace beltlab::batch::wire
