#include "hdf5_datasets.hpp"

namespace beltlab::io {

void write_string_attribute(H5::H5Object& object, const std::string& name,
                            const std::string& value) {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  H5::Attribute a = object.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  const char* c = value.c_str();
  a.write(type, &c);
}

void write_strings(H5::Group& group, const std::string& name,
                   const std::vector<std::string>& values) {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  hsize_t n = values.size();
  H5::DataSpace space(1, &n);
  H5::DataSet d = group.createDataSet(name, type, space);
  std::vector<const char*> ptrs;
  for (const auto& s : values) ptrs.push_back(s.c_str());
  if (n) d.write(ptrs.data(), type);
}

std::vector<std::string> read_strings(H5::Group& group, const std::string& name) {
  H5::DataSet d = group.openDataSet(name);
  hsize_t n = 0;
  d.getSpace().getSimpleExtentDims(&n);
  std::vector<std::string> out;
  if (!n) return out;
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  std::vector<char*> c(n);
  d.read(c.data(), type);
  for (auto* s : c) out.emplace_back(s ? s : "");
  H5::DataSet::vlenReclaim(c.data(), type, d.getSpace());
  return out;
}

}  // namespace beltlab::io
