#pragma once
// Reads a beltlab results file (kRunFormat) (write_hdf5, hdf5_image) back into a RunRecord. It is
// the inverse of the writer up to what the file keeps: every numeric result comes back as a real
// (the file stores integers and booleans as reals), lists of mixed values as strings, and the
// columns of a time series in name order. Writing the record read back gives the same datasets,
// attributes and values as the file it came from; that is what lets MPI ranks ship records to
// rank 0 as HDF5 images (batch/) with rank 0's files identical to a serial run's.
#include <filesystem>
#include <string>

#include "run_record.hpp"

namespace beltlab::io {

/// Throws InputError for a file that is not a beltlab results file. The file is parsed in a
/// child process (isolated_reader.hpp): a damaged file that crashes or hangs libhdf5 gives an
/// InputError naming it, within kIsolatedReadTimeLimit_s.
RunRecord read_hdf5(const std::filesystem::path& file);
/// The same from the bytes of such a file (hdf5_image), in this process; `what` names it in
/// messages. For images beltlab wrote (MPI ranks' records): damaged bytes from elsewhere go
/// through read_hdf5, which does not trust libhdf5 with them.
RunRecord read_hdf5_image(const std::string& image, const std::string& what);

}  // namespace beltlab::io
