#include "vtk_writer.hpp"

#include <fstream>
#include <iomanip>
#include <sstream>

#include "core/error.hpp"
#include "output_files.hpp"

namespace beltlab::io {

namespace fs = std::filesystem;

void PolyData::add_scalar(const std::string& name, std::vector<double> values) {
  point_arrays.push_back({name, 1, std::move(values)});
}

void PolyData::add_vectors(const std::string& name, const std::vector<Vec3>& values) {
  Array a{name, 3, {}};
  a.values.reserve(values.size() * 3);
  for (const auto& v : values) a.values.insert(a.values.end(), {v.x(), v.y(), v.z()});
  point_arrays.push_back(std::move(a));
}

VtkSeriesWriter::VtkSeriesWriter(fs::path dir, bool overwrite) : dir_(std::move(dir)) {
  if (fs::exists(dir_)) {
    if (!fs::is_directory(dir_)) throw OutputError("--vtk '" + dir_.string() + "' is a file");
    bool has_vtk = false;
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().extension() == ".vtp" || e.path().extension() == ".pvd") has_vtk = true;
    if (has_vtk && !overwrite)
      throw OutputError("--vtk folder '" + dir_.string() +
                        "' already holds VTK output; refusing to overwrite it (pass --overwrite)");
  } else {
    fs::create_directories(dir_);
  }
}

void VtkSeriesWriter::write(const std::string& stream, double time_s, const PolyData& d) {
  auto& frames = frames_[stream];
  char name[64];
  std::snprintf(name, sizeof name, "%s_%06zu.vtp", stream.c_str(), frames.size());
  // Built in memory and written atomically: a full disk leaves no truncated frame.
  std::ostringstream os;
  os << std::setprecision(9);
  const size_t np = d.points.size();
  const size_t nverts = d.points_as_vertices ? np : 0;
  os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" "
        "byte_order=\"LittleEndian\">\n<PolyData>\n<Piece NumberOfPoints=\""
     << np << "\" NumberOfVerts=\"" << nverts << "\" NumberOfPolys=\"" << d.polygons.size()
     << "\">\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& p : d.points) os << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  os << "</DataArray></Points>\n<PointData>\n";
  for (const auto& a : d.point_arrays) {
    os << "<DataArray type=\"Float64\" Name=\"" << a.name << "\" NumberOfComponents=\""
       << a.components << "\" format=\"ascii\">\n";
    for (size_t i = 0; i < a.values.size(); ++i)
      os << a.values[i] << ((i + 1) % a.components ? ' ' : '\n');
    os << "</DataArray>\n";
  }
  os << "</PointData>\n";
  auto cells = [&](const char* tag, size_t count, auto conn, auto offs) {
    os << "<" << tag << ">\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    conn();
    os << "\n</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    offs();
    os << "\n</DataArray>\n</" << tag << ">\n";
    (void)count;
  };
  if (nverts)
    cells(
        "Verts", nverts,
        [&] {
          for (size_t i = 0; i < np; ++i) os << i << ' ';
        },
        [&] {
          for (size_t i = 0; i < np; ++i) os << i + 1 << ' ';
        });
  if (!d.polygons.empty())
    cells(
        "Polys", d.polygons.size(),
        [&] {
          for (const auto& poly : d.polygons)
            for (int i : poly) os << i << ' ';
        },
        [&] {
          size_t off = 0;
          for (const auto& poly : d.polygons) os << (off += poly.size()) << ' ';
        });
  os << "</Piece>\n</PolyData>\n</VTKFile>\n";
  write_text_atomically(dir_ / name, os.str());
  frames.emplace_back(time_s, name);
  write_pvd(stream);
}

void VtkSeriesWriter::write_pvd(const std::string& stream) {
  std::ostringstream os;
  os << std::setprecision(10)
     << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [t, f] : frames_[stream])
    os << "<DataSet timestep=\"" << t << "\" file=\"" << f << "\"/>\n";
  os << "</Collection>\n</VTKFile>\n";
  write_text_atomically(dir_ / (stream + ".pvd"), os.str());
}

}  // namespace beltlab::io
