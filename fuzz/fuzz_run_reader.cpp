// Fuzz target: arbitrary bytes as a beltlab run file (HDF5, the `beltlab-run-2` layout) given to
// the run reader (io::read_hdf5_image, the reader of io::read_hdf5: the slice's belt_file, a
// study's point files, the MPI ranks' records). It must give a RunRecord or throw InputError;
// nothing else.
#include <cstdint>
#include <string>

#include "fullmodel/io/run_reader.hpp"
#include "fuzz/fuzz_image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return beltlab::fuzz::read_image(data, size, [](const std::string& image) {
    (void)beltlab::io::read_hdf5_image(image, "fuzz input");
  });
}
