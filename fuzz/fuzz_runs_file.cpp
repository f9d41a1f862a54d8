// Fuzz target: arbitrary bytes as a calibration runs file (HDF5, docs/calibration.md "Restart")
// given to its reader (calibration::read_runs_file_image, what RunStore reads a restarted
// calibration's file with, in a child process). It must give the runs or throw InputError;
// nothing else.
#include <cstdint>
#include <string>

#include "calibration/run_store.hpp"
#include "fuzz/fuzz_image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return beltlab::fuzz::read_image(data, size, [](const std::string& image) {
    (void)beltlab::calibration::read_runs_file_image(image, "fuzz input");
  });
}
