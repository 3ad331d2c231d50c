// The XDMF picture writers without ParaView: the .xmf parsed as XML (balanced tags, every HDF
// data item's Dimensions equal to the shape of the dataset it names in the .h5) and the heavy
// data against the state they were written from (contact end points x_i and x_i + d, |F_n|, the
// cell's 12 edges, each frame's positions and velocities, the frame times).
#include "probes/xdmf_pictures.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace granwave::probes {
namespace {

namespace fs = std::filesystem;

struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;                // character data directly inside (data items)
  std::vector<std::size_t> parent; // index chain from the root: the element's ancestors
};

// A small XML reader for what the writers emit: declarations, a DOCTYPE, elements with quoted
// attributes and text. Fails the test on an unbalanced or unterminated tag.
std::vector<Element> parse_xml(const std::string& xml) {
  std::vector<Element> elements;
  std::vector<std::size_t> open;
  std::size_t at = 0;
  while (true) {
    const std::size_t lt = xml.find('<', at);
    if (!open.empty()) elements[open.back()].text += xml.substr(at, lt - at);
    if (lt == std::string::npos) break;
    const std::size_t gt = xml.find('>', lt);
    EXPECT_NE(gt, std::string::npos) << "unterminated tag at " << lt;
    if (gt == std::string::npos) break;
    const std::string tag = xml.substr(lt + 1, gt - lt - 1);
    at = gt + 1;
    if (tag.empty() || tag[0] == '?' || tag[0] == '!') continue;
    if (tag[0] == '/') {
      EXPECT_FALSE(open.empty()) << "closing </" << tag << "> without an open element";
      if (open.empty()) break;
      EXPECT_EQ(elements[open.back()].name, tag.substr(1)) << "mismatched closing tag";
      open.pop_back();
      continue;
    }
    Element e;
    e.parent = open;
    std::istringstream in(tag);
    in >> e.name;
    std::string rest = tag.substr(e.name.size());
    for (std::size_t eq; (eq = rest.find('=')) != std::string::npos;) {
      std::string key = rest.substr(0, eq);
      key.erase(0, key.find_first_not_of(" \t\n"));
      const std::size_t q1 = rest.find('"', eq), q2 = rest.find('"', q1 + 1);
      e.attributes[key] = rest.substr(q1 + 1, q2 - q1 - 1);
      rest = rest.substr(q2 + 1);
    }
    const bool self_closing = tag.back() == '/';
    elements.push_back(e);
    if (!self_closing) open.push_back(elements.size() - 1);
  }
  EXPECT_TRUE(open.empty()) << "unclosed elements";
  return elements;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<hsize_t> dataset_shape(const fs::path& h5, const std::string& path) {
  const hid_t file = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(file, 0) << h5;
  const hid_t set = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  EXPECT_GE(set, 0) << path;
  const hid_t space = H5Dget_space(set);
  std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  H5Sclose(space);
  H5Dclose(set);
  H5Fclose(file);
  return dims;
}

template <class T> std::vector<T> read_dataset(const fs::path& h5, const std::string& path) {
  std::size_t n = 1;
  for (hsize_t d : dataset_shape(h5, path))
    n *= d;
  std::vector<T> values(n);
  const hid_t file = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t set = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  hid_t type = H5T_NATIVE_DOUBLE;
  if constexpr (std::is_same_v<T, std::int64_t>) type = H5T_NATIVE_INT64;
  if constexpr (std::is_same_v<T, float>) type = H5T_NATIVE_FLOAT;
  EXPECT_GE(H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0) << path;
  H5Dclose(set);
  H5Fclose(file);
  return values;
}

std::vector<hsize_t> parse_dims(const std::string& text) {
  std::istringstream in(text);
  std::vector<hsize_t> dims;
  for (hsize_t d; in >> d;)
    dims.push_back(d);
  return dims;
}

// Every HDF data item "file.h5:/path" against the dataset's shape; returns how many were checked.
int check_data_items(const std::vector<Element>& xml, const fs::path& dir) {
  int checked = 0;
  for (const Element& e : xml) {
    if (e.name != "DataItem" || e.attributes.count("Format") == 0 ||
        e.attributes.at("Format") != "HDF")
      continue;
    const std::size_t colon = e.text.find(':');
    EXPECT_NE(colon, std::string::npos) << e.text;
    const fs::path h5 = dir / e.text.substr(0, colon);
    EXPECT_TRUE(fs::exists(h5)) << h5;
    EXPECT_EQ(parse_dims(e.attributes.at("Dimensions")),
              dataset_shape(h5, e.text.substr(colon + 1)))
        << e.text;
    ++checked;
  }
  return checked;
}

class XdmfPictures : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("granwave_test_xdmf_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// Four spheres in a sheared periodic cell; contacts 0 and 2 touch (2 through the +z image), 1 is
// a Verlet pair that is apart.
State small_state() {
  State s;
  s.cell.h << 1.0e-3, 0.0, 2.0e-4, 0.0, 1.2e-3, 0.0, 0.0, 0.0, 1.5e-3;
  s.time = 3.5e-6;
  Particles& p = s.particles;
  p.resize(4);
  const std::vector<Vec3> x{
      {1e-4, 2e-4, 3e-4}, {2e-4, 2e-4, 3e-4}, {5e-4, 6e-4, 7e-4}, {5e-4, 6e-4, 1.4e-3}};
  for (std::size_t k = 0; k < 4; ++k) {
    p.position[k] = x[k];
    p.radius[k] = 5.0e-5 + 1e-6 * static_cast<double>(k);
    p.velocity[k] = Vec3(0.1 * static_cast<double>(k), -0.2, 0.3 + static_cast<double>(k));
  }
  ContactList& c = s.contacts;
  c.push_back_key(0, 1, IVec3::Zero());
  c.push_back_key(1, 2, IVec3::Zero());
  c.push_back_key(0, 3, IVec3(0, 0, -1));
  c.normal.set(0, (x[1] - x[0]).normalized());
  c.normal_force[0] = 1.25;
  // apart: normal stays zero
  c.normal_force[1] = 0.0;
  const Vec3 d2 = x[3] - s.cell.h.col(2) - x[0];
  c.normal.set(2, d2.normalized());
  c.normal_force[2] = -0.5; // a bonded pair in tension: the magnitude is drawn
  return s;
}

TEST_F(XdmfPictures, ForceChainsMatchTheStateAndTheXml) {
  const State s = small_state();
  ASSERT_EQ(write_force_chains(dir_ / "chains", s), 2u);
  const std::vector<Element> xml = parse_xml(read_text(dir_ / "chains.xmf"));
  EXPECT_EQ(check_data_items(xml, dir_),
            5); // connectivity, points, force; box connectivity, points
  int grids = 0;
  for (const Element& e : xml)
    if (e.name == "Topology") {
      EXPECT_EQ(e.attributes.at("TopologyType"), "Polyline");
      EXPECT_EQ(e.attributes.at("NodesPerElement"), "2");
      ++grids;
    }
  EXPECT_EQ(grids, 2);
  const fs::path h5 = dir_ / "chains.h5";
  const auto points = read_dataset<double>(h5, "/contacts/points");
  const auto lines = read_dataset<std::int64_t>(h5, "/contacts/connectivity");
  const auto force = read_dataset<double>(h5, "/contacts/normal_force");
  ASSERT_EQ(points.size(), 12u);
  ASSERT_EQ(force.size(), 2u);
  EXPECT_EQ(force[0], 1.25);
  EXPECT_EQ(force[1], 0.5);
  // The line of contact 2 ends at sphere 3's image below the cell, x_3 − c.
  const Vec3 end = s.particles.position[3] - s.cell.h.col(2);
  for (int d = 0; d < 3; ++d) {
    EXPECT_EQ(points[static_cast<std::size_t>(6 + d)], s.particles.position[0][d]);
    // x_i + d rounds once more than x_3 − c: equal to 1e-15 relative.
    EXPECT_NEAR(points[static_cast<std::size_t>(9 + d)], end[d], 1e-15 * 1.5e-3);
  }
  EXPECT_EQ(lines, (std::vector<std::int64_t>{0, 1, 2, 3}));
  // The box: 12 edges, each a cell vector (± one column of h), 4 per column.
  const auto corners = read_dataset<double>(h5, "/cell/points");
  const auto edges = read_dataset<std::int64_t>(h5, "/cell/connectivity");
  ASSERT_EQ(edges.size(), 24u);
  std::array<int, 3> per_vector{0, 0, 0};
  for (std::size_t e = 0; e < 12; ++e) {
    const auto a = static_cast<std::size_t>(edges[2 * e]),
               b = static_cast<std::size_t>(edges[2 * e + 1]);
    const Vec3 v(corners[3 * b] - corners[3 * a], corners[3 * b + 1] - corners[3 * a + 1],
                 corners[3 * b + 2] - corners[3 * a + 2]);
    for (int col = 0; col < 3; ++col)
      if ((v - s.cell.h.col(col)).norm() < 1e-18) ++per_vector[static_cast<std::size_t>(col)];
  }
  EXPECT_EQ(per_vector, (std::array<int, 3>{4, 4, 4}));
}

TEST_F(XdmfPictures, SnapshotSeriesIsATemporalCollectionOfTheFrames) {
  State s = small_state();
  {
    SnapshotSeries movie(dir_ / "movie", 2);
    for (int k = 0; k < 3; ++k) {
      s.particles.velocity[1] = Vec3(0.0, 0.0, 1.0 + k);
      movie.append(1.0e-7 * k, s);
    }
    EXPECT_EQ(movie.frames(), 3u);
    EXPECT_FALSE(fs::exists(dir_ / "movie.h5")); // only the temporary until finish()
    movie.finish();
  }
  const std::vector<Element> xml = parse_xml(read_text(dir_ / "movie.xmf"));
  // Per frame: geometry, radius, id, velocity, and the velocity inside the z hyperslab.
  EXPECT_EQ(check_data_items(xml, dir_), 15);
  std::vector<double> times;
  int collections = 0;
  for (const Element& e : xml) {
    if (e.name == "Time") times.push_back(std::stod(e.attributes.at("Value")));
    if (e.name == "Grid" && e.attributes.count("CollectionType")) {
      EXPECT_EQ(e.attributes.at("CollectionType"), "Temporal");
      ++collections;
    }
    if (e.name == "Attribute" && e.attributes.at("Name") == "velocity_z") {
      EXPECT_EQ(e.attributes.at("Center"), "Node");
    }
  }
  EXPECT_EQ(collections, 1);
  EXPECT_EQ(times, (std::vector<double>{0.0, 1.0e-7, 2.0e-7}));
  // The hyperslab selects column 2 (z) of the N × 3 velocity: start "0 2", stride, count "4 1".
  EXPECT_NE(read_text(dir_ / "movie.xmf").find("0 2 1 1 4 1"), std::string::npos);
  const auto v2 = read_dataset<float>(dir_ / "movie.h5", "/frame_00002/velocity");
  ASSERT_EQ(v2.size(), 12u);
  EXPECT_EQ(v2[5], 3.0f);                           // sphere 1, v_z of frame 2
  EXPECT_EQ(v2[11], static_cast<float>(0.3 + 3.0)); // sphere 3 unchanged
  const auto x0 = read_dataset<float>(dir_ / "movie.h5", "/frame_00000/position");
  EXPECT_EQ(x0[4], static_cast<float>(2e-4)); // float32: the picture's precision
}

TEST_F(XdmfPictures, AnUnfinishedSeriesLeavesNothing) {
  const State s = small_state();
  {
    SnapshotSeries movie(dir_ / "movie", 0);
    movie.append(0.0, s);
  }
  EXPECT_TRUE(fs::is_empty(dir_));
}

} // namespace
} // namespace granwave::probes
