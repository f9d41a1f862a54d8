#pragma once
// Small HDF5 helpers shared by every writer and reader of beltlab files (run results,
// calibration run stores): string and numeric datasets with a `unit` attribute.
#include <H5Cpp.h>

#include <string>
#include <vector>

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

/// All values of a numeric dataset (row-major).
template <class T>
std::vector<T> read_numbers(H5::Group& group, const std::string& name, const H5::PredType& type) {
  H5::DataSet d = group.openDataSet(name);
  hsize_t dims[2] = {0, 0};
  const int rank = d.getSpace().getSimpleExtentDims(dims);
  const size_t n = rank == 2 ? dims[0] * dims[1] : dims[0];
  std::vector<T> out(n);
  if (n) d.read(out.data(), type);
  return out;
}

}  // namespace beltlab::io
