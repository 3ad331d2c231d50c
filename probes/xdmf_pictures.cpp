// XDMF pictures (layout in xdmf_pictures.hpp): snapshot series and force chains, HDF5 heavy data.
#include "probes/xdmf_pictures.hpp"

#include "src/hdf5_support.hpp"
#include "src/results_writer.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <type_traits>
#include <vector>

namespace granwave::probes {
namespace {

namespace fs = std::filesystem;
using hdf5::Handle;

std::string exact(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

// A rows × columns (columns 0: 1-D) dataset of `file_type` from doubles or floats in memory.
template <class T>
void write_dataset(hid_t location, const std::string& name, const std::vector<T>& data,
                   std::size_t rows, std::size_t columns, hid_t file_type) {
  const std::array<hsize_t, 2> dims{rows, columns};
  Handle space(H5Screate_simple(columns == 0 ? 1 : 2, dims.data(), nullptr), H5Sclose,
               "dataspace " + name);
  Handle set(
      H5Dcreate2(location, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose, "create dataset " + name);
  hid_t memory_type = H5T_NATIVE_DOUBLE;
  if constexpr (std::is_same_v<T, float>) memory_type = H5T_NATIVE_FLOAT;
  if constexpr (std::is_same_v<T, std::int64_t>) memory_type = H5T_NATIVE_INT64;
  if constexpr (std::is_same_v<T, std::int32_t>) memory_type = H5T_NATIVE_INT32;
  hdf5::check(H5Dwrite(set, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
              "write dataset " + name);
}

template <class Vectors> std::vector<float> flat(const Vectors& values) {
  std::vector<float> out;
  out.reserve(3 * values.size());
  for (const Vec3& v : values)
    for (int d = 0; d < 3; ++d)
      out.push_back(static_cast<float>(v[d]));
  return out;
}

std::string frame_name(std::size_t k) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05zu", k);
  return name;
}

std::string data_item(const std::string& h5, const std::string& dataset, const std::string& dims,
                      const char* number_type, int precision) {
  return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + number_type + "\" Precision=\"" +
         std::to_string(precision) + "\" Format=\"HDF\">" + h5 + ":" + dataset + "</DataItem>";
}

const char* xdmf_head = "<?xml version=\"1.0\" ?>\n"
                        "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
                        "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
                        "  <Domain>\n";
const char* xdmf_tail = "  </Domain>\n</Xdmf>\n";

fs::path with_suffix(const fs::path& stem, const char* suffix) {
  return fs::path(stem.string() + suffix);
}

} // namespace

// ---- snapshot series --------------------------------------------------------------------------

struct SnapshotSeries::Impl {
  fs::path stem;
  fs::path temporary;
  int axis = 2;
  std::size_t particles = 0;
  std::vector<double> times;
  std::unique_ptr<Handle> file;
  bool finished = false;
};

SnapshotSeries::SnapshotSeries(fs::path stem, int axis) : impl_(std::make_unique<Impl>()) {
  if (axis < 0 || axis > 2) throw std::invalid_argument("SnapshotSeries: axis must be 0, 1 or 2");
  hdf5::silence();
  impl_->stem = std::move(stem);
  impl_->axis = axis;
  const fs::path h5 = with_suffix(impl_->stem, ".h5");
  impl_->temporary = hdf5::temporary_for(h5);
  impl_->file = std::make_unique<Handle>(
      H5Fcreate(impl_->temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
      "create " + impl_->temporary.string());
}

SnapshotSeries::~SnapshotSeries() {
  if (impl_ && !impl_->finished) {
    impl_->file.reset();
    std::error_code ec;
    fs::remove(impl_->temporary, ec); // unfinished: nothing is left behind
  }
}

std::size_t SnapshotSeries::frames() const {
  return impl_->times.size();
}

void SnapshotSeries::append(double time, const State& state) {
  if (impl_->finished) throw std::logic_error("SnapshotSeries: append after finish");
  const Particles& p = state.particles;
  const hid_t file = *impl_->file;
  if (impl_->times.empty()) {
    impl_->particles = p.size();
  } else if (p.size() != impl_->particles) {
    throw std::invalid_argument("SnapshotSeries: particle count changed between frames");
  }
  const std::string group_name = frame_name(impl_->times.size());
  Handle group(H5Gcreate2(file, group_name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
               H5Gclose, "create group " + group_name);
  write_dataset(group, "position", flat(p.position), p.size(), 3, H5T_IEEE_F32LE);
  write_dataset(group, "velocity", flat(p.velocity), p.size(), 3, H5T_IEEE_F32LE);
  // Per frame: a run's neighbour-list builds may renew the particles' spatial order between
  // frames; the id follows a particle (Particles::id).
  const std::vector<float> radius(p.radius.begin(), p.radius.end());
  write_dataset(group, "radius", radius, p.size(), 0, H5T_IEEE_F32LE);
  write_dataset(group, "id", p.id, p.size(), 0, H5T_STD_I32LE);
  impl_->times.push_back(time);
}

void SnapshotSeries::finish() {
  if (impl_->finished) return;
  const fs::path h5 = with_suffix(impl_->stem, ".h5");
  impl_->file->close("close " + impl_->temporary.string());
  impl_->file.reset();
  hdf5::sync_file(impl_->temporary);
  fs::rename(impl_->temporary, h5);
  impl_->finished = true;

  const std::string name = hdf5::xml_escape(h5.filename().string());
  const std::string n = std::to_string(impl_->particles);
  const char component = "xyz"[impl_->axis];
  std::ostringstream xml;
  xml << xdmf_head
      << "    <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < impl_->times.size(); ++k) {
    std::string frame(1, '/'); // (not "/" + …: GCC 12 -Wrestrict false positive)
    frame += frame_name(k);
    xml << "      <Grid Name=\"" << frame_name(k) << "\" GridType=\"Uniform\">\n"
        << "        <Time Value=\"" << exact(impl_->times[k]) << "\"/>\n"
        << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
        << "\" NodesPerElement=\"1\"/>\n"
        << "        <Geometry GeometryType=\"XYZ\">"
        << data_item(name, frame + "/position", n + " 3", "Float", 4) << "</Geometry>\n"
        << "        <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">"
        << data_item(name, frame + "/radius", n, "Float", 4) << "</Attribute>\n"
        << "        <Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\">"
        << data_item(name, frame + "/id", n, "Int", 4) << "</Attribute>\n"
        << "        <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">"
        << data_item(name, frame + "/velocity", n + " 3", "Float", 4)
        << "</Attribute>\n"
        // The polarisation's component as a scalar: a hyperslab (start, stride, count) of the
        // velocity, so the movie colours by it without a calculator filter.
        << "        <Attribute Name=\"velocity_" << component
        << "\" AttributeType=\"Scalar\" Center=\"Node\">"
        << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" << n << " 1\" Type=\"HyperSlab\">"
        << "<DataItem Dimensions=\"3 2\" Format=\"XML\">0 " << impl_->axis << " 1 1 " << n
        << " 1</DataItem>" << data_item(name, frame + "/velocity", n + " 3", "Float", 4)
        << "</DataItem></Attribute>\n"
        << "      </Grid>\n";
  }
  xml << "    </Grid>\n" << xdmf_tail;
  write_text_atomic(with_suffix(impl_->stem, ".xmf"), xml.str());
}

// ---- force chains -----------------------------------------------------------------------------

std::size_t write_force_chains(const fs::path& stem, const State& state) {
  hdf5::silence();
  const ContactList& c = state.contacts;
  const Particles& p = state.particles;
  std::vector<double> points, force;
  std::vector<std::int64_t> lines;
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (!c.touching(k)) continue;
    const Vec3 a = p.position[static_cast<std::size_t>(c.i[k])];
    const Vec3 b = a + contact_branch(state, k);
    for (const Vec3& x : {a, b})
      for (int d = 0; d < 3; ++d)
        points.push_back(x[d]);
    const auto first = static_cast<std::int64_t>(2 * force.size());
    lines.push_back(first);
    lines.push_back(first + 1);
    force.push_back(std::abs(c.normal_force[k]));
  }
  const std::size_t m = force.size();
  std::vector<double> corners;
  for (int k = 0; k < 8; ++k) {
    const Vec3 s(k & 1, (k >> 1) & 1, (k >> 2) & 1);
    const Vec3 x = state.cell.h * s;
    for (int d = 0; d < 3; ++d)
      corners.push_back(x[d]);
  }
  // Corners differing in one bit share an edge: 12 edges of the parallelepiped.
  std::vector<std::int64_t> edges;
  for (int k = 0; k < 8; ++k)
    for (int bit = 1; bit < 8; bit <<= 1)
      if ((k & bit) == 0) {
        edges.push_back(k);
        edges.push_back(k | bit);
      }
  const fs::path h5 = with_suffix(stem, ".h5");
  hdf5::replace_atomically(h5, "cannot write force chains", [&](const fs::path& temporary) {
    Handle file(H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                "create " + temporary.string());
    Handle contacts(H5Gcreate2(file, "contacts", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                    "create group contacts");
    write_dataset(contacts, "points", points, 2 * m, 3, H5T_IEEE_F64LE);
    write_dataset(contacts, "connectivity", lines, m, 2, H5T_STD_I64LE);
    write_dataset(contacts, "normal_force", force, m, 0, H5T_IEEE_F64LE);
    Handle cell(H5Gcreate2(file, "cell", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                "create group cell");
    write_dataset(cell, "points", corners, 8, 3, H5T_IEEE_F64LE);
    write_dataset(cell, "connectivity", edges, 12, 2, H5T_STD_I64LE);
    cell.close("close group cell");
    contacts.close("close group contacts");
    file.close("close " + temporary.string());
  });
  const std::string name = hdf5::xml_escape(h5.filename().string());
  const std::string ms = std::to_string(m);
  std::ostringstream xml;
  xml << xdmf_head << "    <Grid Name=\"force_chains\" GridType=\"Uniform\">\n"
      << "      <Time Value=\"" << exact(state.time) << "\"/>\n"
      << "      <Topology TopologyType=\"Polyline\" NumberOfElements=\"" << ms
      << "\" NodesPerElement=\"2\">"
      << data_item(name, "/contacts/connectivity", ms + " 2", "Int", 8) << "</Topology>\n"
      << "      <Geometry GeometryType=\"XYZ\">"
      << data_item(name, "/contacts/points", std::to_string(2 * m) + " 3", "Float", 8)
      << "</Geometry>\n"
      << "      <Attribute Name=\"normal_force\" AttributeType=\"Scalar\" Center=\"Cell\">"
      << data_item(name, "/contacts/normal_force", ms, "Float", 8) << "</Attribute>\n"
      << "    </Grid>\n"
      << "    <Grid Name=\"cell_box\" GridType=\"Uniform\">\n"
      << "      <Topology TopologyType=\"Polyline\" NumberOfElements=\"12\" NodesPerElement=\"2\">"
      << data_item(name, "/cell/connectivity", "12 2", "Int", 8) << "</Topology>\n"
      << "      <Geometry GeometryType=\"XYZ\">"
      << data_item(name, "/cell/points", "8 3", "Float", 8) << "</Geometry>\n"
      << "    </Grid>\n"
      << xdmf_tail;
  write_text_atomic(with_suffix(stem, ".xmf"), xml.str());
  return m;
}

} // namespace granwave::probes
