#pragma once
// Small HDF5 helpers shared by every writer and reader of beltlab files (run results,
// calibration run stores): string and numeric datasets with a `unit` attribute.
#include <H5Cpp.h>

#include <functional>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.hpp"

namespace beltlab::io {

// Strings are fixed-length, NUL-padded (hdf5_datasets.cpp says why); the readers refuse
// variable-length strings with an InputError naming the object.
void write_string_attribute(H5::H5Object& object, const std::string& name,
                            const std::string& value);
std::string read_string_attribute(const H5::H5Object& object, const std::string& name);
/// A scalar string dataset.
void write_string_dataset(H5::Group& group, const std::string& name, const std::string& value);
/// A 1-D dataset of strings.
void write_strings(H5::Group& group, const std::string& name,
                   const std::vector<std::string>& values);
/// All strings of a string dataset (scalar: one); `what` names it in messages.
std::vector<std::string> read_strings(const H5::DataSet& d, const std::string& what);
std::vector<std::string> read_strings(H5::Group& group, const std::string& name);

/// The HDF5 memory type of the numbers beltlab files hold.
template <class T>
const H5::PredType& native_type() {
  if constexpr (std::is_same_v<T, double>)
    return H5::PredType::NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, int>)
    return H5::PredType::NATIVE_INT;
  else if constexpr (std::is_same_v<T, long long>)
    return H5::PredType::NATIVE_LLONG;
  else if constexpr (std::is_same_v<T, unsigned long long>)
    return H5::PredType::NATIVE_ULLONG;
  else
    static_assert(sizeof(T) == 0, "no HDF5 type for this number type");
}

/// A numeric dataset: 1-D where cols == 1, else (size/cols) x cols; a `unit` attribute unless
/// unit is empty.
template <class T>
H5::DataSet write_numbers(H5::Group& group, const std::string& name, const std::vector<T>& values,
                          size_t cols, const H5::PredType& type, const std::string& unit) {
  hsize_t dims[2] = {cols ? values.size() / cols : 0, cols};
  H5::DataSpace space(cols > 1 ? 2 : 1, dims);
  H5::DataSet d = group.createDataSet(name, type, space);
  if (!values.empty()) d.write(values.data(), type);
  if (!unit.empty()) write_string_attribute(d, "unit", unit);
  return d;
}
/// The same in T's own HDF5 type.
template <class T>
H5::DataSet write_numbers(H5::Group& group, const std::string& name, const std::vector<T>& values,
                          size_t cols, const std::string& unit) {
  return write_numbers(group, name, values, cols, native_type<T>(), unit);
}

/// A name for an in-memory HDF5 file (the core driver, without a backing store), unique in this
/// process. It is no file's path on purpose: given an image and the name of an existing file,
/// the core driver opens that file instead (a slice's belt file read back from its image
/// failed so).
std::string in_memory_file_name();

/// The bytes of an HDF5 file that `write` fills, made in memory (the core driver without a
/// backing store): what a writer sends between processes, or renames into place. `what` names
/// the content in an OutputError.
std::string hdf5_image(const std::string& what, const std::function<void(H5::H5File&)>& write);

/// Opens HDF5 file bytes (an image) read-only in memory; HDF5 copies them, so `image` may go.
/// Its InputError does not name the bytes: open it inside read_hdf5_named, which does.
H5::H5File open_hdf5_image(const std::string& image);

/// read(file) on the file that open() gives, every error an InputError that starts with `what`
/// (the file's name, quoted): HDF5's own as "<what> <cannot> (<detail>)", and the dataset
/// readers' InputErrors, which name the object, not the file, as "<what>: <message>".
template <class Open, class Read>
auto read_hdf5_named(const std::string& what, const std::string& cannot, const Open& open,
                     const Read& read) {
  try {
    H5::Exception::dontPrint();
    H5::H5File f = open();
    return read(f);
  } catch (const H5::Exception& e) {
    throw InputError(what + " " + cannot + " (" + e.getDetailMsg() + ")");
  } catch (const InputError& e) {
    const std::string message = e.what();
    if (message.rfind(what, 0) == 0) throw;
    throw InputError(what + ": " + message);
  }
}

/// The number of values of a dataset of rank 0 (scalar: 1), 1 or 2, after checking that the
/// file stores them: a damaged header's extent would otherwise size the reader's buffer (the
/// fuzzer's out-of-memory input, bench/fuzz_findings/run_reader_extent_beyond_storage.bin).
/// InputError naming `what` for another rank or an extent beyond the stored bytes.
size_t stored_values(const H5::DataSet& d, const std::string& what);

/// All values of a numeric dataset (row-major).
template <class T>
std::vector<T> read_numbers(const H5::DataSet& d, const H5::PredType& type,
                            const std::string& what) {
  std::vector<T> out(stored_values(d, what));
  if (!out.empty()) d.read(out.data(), type);
  return out;
}
template <class T>
std::vector<T> read_numbers(H5::Group& group, const std::string& name, const H5::PredType& type) {
  return read_numbers<T>(group.openDataSet(name), type, "dataset '" + name + "'");
}
/// The same in T's own HDF5 type.
template <class T>
std::vector<T> read_numbers(H5::Group& group, const std::string& name) {
  return read_numbers<T>(group, name, native_type<T>());
}

}  // namespace beltlab::io
