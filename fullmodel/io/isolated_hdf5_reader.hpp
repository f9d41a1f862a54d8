#pragma once
// An untrusted beltlab HDF5 file read without running libhdf5 on its bytes in this process
// (isolated_reader.hpp says why): a forked child reads the file, sends back the image of what it
// read (bytes beltlab wrote), and this process reads that image with the same reader. The two
// reads give the same content where the image's layout round-trips exactly, as beltlab's do.
#include <H5Cpp.h>

#include <filesystem>
#include <string>

#include "hdf5_datasets.hpp"
#include "isolated_reader.hpp"

namespace beltlab::io {

/// read(H5File&) on `file` through the child, which sends back image_of(content); every error an
/// InputError that starts with `what` (read_hdf5_named: `cannot` says what it is not).
template <class Read, class ImageOf>
auto read_hdf5_isolated(const std::filesystem::path& file, const std::string& what,
                        const std::string& cannot, const Read& read, const ImageOf& image_of) {
  const std::string image = run_isolated(what, kIsolatedReadTimeLimit_s, [&] {
    const auto open_file = [&] { return H5::H5File(file.string(), H5F_ACC_RDONLY); };
    return image_of(read_hdf5_named(what, cannot, open_file, read));
  });
  return read_hdf5_named(
      what, cannot, [&] { return open_hdf5_image(image); }, read);
}

}  // namespace beltlab::io
