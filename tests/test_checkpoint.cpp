// Checkpoint round trip: every State field must come back bit for bit (subnormals, signed zeros,
// infinities and NaN payloads included); bad files are InputError; no temporary file survives.
#include "src/checkpoint.hpp"
#include "src/results_writer.hpp"
#include "src/scene.hpp"
#include "tests/temporary_files.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <unistd.h>

namespace granwave {
namespace {

namespace fs = std::filesystem;

// Doubles that a text or float conversion would lose or alter.
std::vector<double> special_values() {
  using L = std::numeric_limits<double>;
  return {0.0,
          -0.0,
          L::denorm_min(),
          -L::denorm_min(),
          L::min() / 3.0, // subnormal
          -L::min(),
          L::max(),
          -L::max(),
          L::infinity(),
          -L::infinity(),
          std::bit_cast<double>(std::uint64_t{0x7ff8000000000123}), // quiet NaN with payload
          std::bit_cast<double>(std::uint64_t{0xfff4000000000001}), // negative signalling NaN
          0.1,
          -1.0 / 3.0};
}

// Random doubles over many magnitudes and signs, interleaved with the special values.
class Doubles {
public:
  explicit Doubles(std::uint64_t seed) : engine_(seed) {}
  double operator()() {
    const std::vector<double> special = special_values();
    if (count_++ % 3 == 0) return special[(count_ / 3) % special.size()];
    std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
    std::uniform_int_distribution<int> exponent(-300, 300);
    return std::ldexp(mantissa(engine_), exponent(engine_));
  }
  Vec3 vec() {
    const double x = (*this)(), y = (*this)(), z = (*this)();
    return {x, y, z};
  }
  std::int32_t index(std::int32_t n) {
    return std::uniform_int_distribution<std::int32_t>(0, n - 1)(engine_);
  }

private:
  std::mt19937_64 engine_;
  std::size_t count_ = 0;
};

State make_state(std::size_t particles, std::size_t contacts, std::uint64_t seed) {
  Doubles random(seed);
  State s;
  Particles& p = s.particles;
  for (std::size_t k = 0; k < particles; ++k) {
    SphereRecord sphere;
    sphere.position = random.vec();
    sphere.velocity = random.vec();
    sphere.angular_velocity = random.vec();
    sphere.force = random.vec();
    sphere.torque = random.vec();
    sphere.radius = random();
    p.spheres.push_back(sphere);
    p.mass.push_back(random());
    p.inertia.push_back(random());
    p.motion.push_back(k % 3 == 1 ? Motion::kinematic : Motion::free);
    p.id.push_back(static_cast<std::int32_t>(particles - 1 - k)); // not the identity
  }
  ContactList& c = s.contacts;
  const auto n = static_cast<std::int32_t>(particles);
  for (std::size_t k = 0; k < contacts; ++k) {
    c.i.push_back(random.index(n));
    c.j.push_back(random.index(n));
    c.shift.push_back(
        narrow_shift(IVec3(static_cast<int>(k % 3) - 1, -2 * static_cast<int>(k), 32767)));
    c.shear_force.push_back(random.vec());
    c.rolling_moment.push_back(random.vec());
    c.twisting_moment.push_back(random());
    c.normal.push_back(random.vec());
    c.overlap.push_back(random());
    c.normal_force.push_back(random());
  }
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col) {
      s.cell.h(r, col) = 1.0 + r + 0.1 * col + 1e-17 * (3 * r + col); // not symmetric
      s.cell.velocity_gradient(r, col) = random();
      s.neighbors.reference_h(r, col) = random();
    }
  }
  s.neighbors.skin = random();
  for (std::size_t k = 0; k < particles; ++k)
    s.neighbors.reference_position.push_back(random.vec());
  s.neighbors.max_radius = random();
  for (std::size_t k = 0; k <= particles; ++k) {
    s.neighbors.offset.push_back(static_cast<std::int32_t>(2 * k));
  }
  for (std::size_t k = 0; k < 2 * contacts; ++k) {
    s.neighbors.contact_of.push_back(static_cast<std::int32_t>(k ^ 1));
  }
  s.neighbors.builds = std::int64_t{1} << 40;
  s.neighbors.fixed = true;
  s.neighbors.spatial_order = true;
  s.time = random();
  s.step = -(std::int64_t{1} << 53) - 7;
  s.boundary_work = std::numeric_limits<double>::denorm_min();
  return s;
}

template <class T> bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}
bool same_bits(const Mat3& a, const Mat3& b) {
  return std::memcmp(a.data(), b.data(), 9 * sizeof(double)) == 0;
}
template <class Vector>
bool same_vectors(const std::vector<Vector>& a, const std::vector<Vector>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (std::memcmp(a[k].data(), b[k].data(), 3 * sizeof(typename Vector::Scalar)) != 0) {
      return false;
    }
  }
  return true;
}

bool same_vectors(const Vec3Array& a, const Vec3Array& b) {
  return same_vectors(a.to_vectors(), b.to_vectors());
}
template <class T> bool same_array(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void expect_bit_identical(const State& a, const State& b) {
  const Particles &p = a.particles, &q = b.particles;
  EXPECT_TRUE(same_vectors(p.position.to_vector(), q.position.to_vector()));
  EXPECT_TRUE(same_vectors(p.velocity.to_vector(), q.velocity.to_vector()));
  EXPECT_TRUE(same_vectors(p.angular_velocity.to_vector(), q.angular_velocity.to_vector()));
  EXPECT_TRUE(same_vectors(p.force.to_vector(), q.force.to_vector()));
  EXPECT_TRUE(same_vectors(p.torque.to_vector(), q.torque.to_vector()));
  EXPECT_TRUE(same_array(p.radius.to_vector(), q.radius.to_vector()));
  EXPECT_TRUE(same_array(p.mass, q.mass));
  EXPECT_TRUE(same_array(p.inertia, q.inertia));
  EXPECT_TRUE(same_array(p.motion, q.motion));
  EXPECT_TRUE(same_array(p.id, q.id));

  const ContactList &c = a.contacts, &d = b.contacts;
  EXPECT_TRUE(same_array(c.i, d.i));
  EXPECT_TRUE(same_array(c.j, d.j));
  EXPECT_TRUE(same_vectors(c.shift, d.shift));
  EXPECT_TRUE(same_vectors(c.shear_force, d.shear_force));
  EXPECT_TRUE(same_vectors(c.rolling_moment, d.rolling_moment));
  EXPECT_TRUE(same_array(c.twisting_moment, d.twisting_moment));
  EXPECT_TRUE(same_vectors(c.normal, d.normal));
  EXPECT_TRUE(same_array(c.overlap, d.overlap));
  EXPECT_TRUE(same_array(c.normal_force, d.normal_force));

  EXPECT_TRUE(same_bits(a.cell.h, b.cell.h));
  EXPECT_TRUE(same_bits(a.cell.velocity_gradient, b.cell.velocity_gradient));

  const NeighborList &n = a.neighbors, &m = b.neighbors;
  EXPECT_TRUE(same_bits(n.skin, m.skin));
  EXPECT_TRUE(same_vectors(n.reference_position, m.reference_position));
  EXPECT_TRUE(same_bits(n.reference_h, m.reference_h));
  EXPECT_TRUE(same_bits(n.max_radius, m.max_radius));
  EXPECT_TRUE(same_array(n.offset, m.offset));
  EXPECT_TRUE(same_array(n.contact_of, m.contact_of));
  EXPECT_EQ(n.builds, m.builds);
  EXPECT_EQ(n.fixed, m.fixed);
  EXPECT_EQ(n.spatial_order, m.spatial_order);

  EXPECT_TRUE(same_bits(a.time, b.time));
  EXPECT_EQ(a.step, b.step);
  EXPECT_TRUE(same_bits(a.boundary_work, b.boundary_work));
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class CheckpointTest : public ::testing::Test {
protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("granwave_test_checkpoint_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // A checkpoint of `state` edited by `edit` (the open file) into what an older build wrote.
  fs::path write_old_checkpoint(const State& state, const std::function<void(hid_t)>& edit) {
    const fs::path file = dir_ / "old.h5";
    write_checkpoint(file, state, {"old", "name: old\n", "0123", "granwave 0.1.0", ""});
    const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    EXPECT_GE(h5, 0);
    edit(h5);
    H5Fclose(h5);
    return file;
  }
  fs::path dir_;
};

TEST_F(CheckpointTest, RoundTripIsBitExact) {
  const State state = make_state(7, 5, 42);
  CheckpointMeta meta{"triaxial δ-test", "name: x\nmaterial: {density: 2650}\n\"quoted\"\n",
                      "0123456789ab", "granwave 0.1.0", "00112233445566ff"};
  const fs::path file = dir_ / "state.h5";
  write_checkpoint(file, state, meta);
  EXPECT_FALSE(has_temporary(dir_, "state.h5"));

  CheckpointMeta back;
  const State restored = read_checkpoint(file, &back);
  expect_bit_identical(state, restored);
  EXPECT_EQ(back.scene_name, meta.scene_name);
  EXPECT_EQ(back.scene_text, meta.scene_text);
  EXPECT_EQ(back.git_hash, meta.git_hash);
  EXPECT_EQ(back.created_by, meta.created_by);
  EXPECT_EQ(back.scene_fingerprint, meta.scene_fingerprint);

  // Reading without meta also works, and a second write replaces the first.
  const State other = make_state(3, 2, 7);
  write_checkpoint(file, other, {});
  expect_bit_identical(other, read_checkpoint(file));
}

TEST_F(CheckpointTest, SpecialValuesAreInTheTestState) {
  const State state = make_state(7, 5, 42);
  bool nan = false, subnormal = false, negative_zero = false;
  for (const Vec3& v : state.particles.velocity) {
    for (const double x : {v[0], v[1], v[2]}) {
      nan |= std::isnan(x);
      subnormal |= std::fpclassify(x) == FP_SUBNORMAL;
      negative_zero |= x == 0.0 && std::signbit(x);
    }
  }
  for (const Vec3& v : state.particles.position) {
    for (const double x : {v[0], v[1], v[2]}) {
      nan |= std::isnan(x);
      subnormal |= std::fpclassify(x) == FP_SUBNORMAL;
      negative_zero |= x == 0.0 && std::signbit(x);
    }
  }
  EXPECT_TRUE(nan);
  EXPECT_TRUE(subnormal);
  EXPECT_TRUE(negative_zero);
}

TEST_F(CheckpointTest, NoContactsRoundTrip) {
  State state = make_state(4, 0, 3);
  state.neighbors.contact_of.clear();
  const fs::path file = dir_ / "empty_contacts.h5";
  write_checkpoint(file, state, {});
  const State restored = read_checkpoint(file);
  EXPECT_EQ(restored.contacts.size(), 0u);
  EXPECT_EQ(restored.particles.size(), 4u);
  expect_bit_identical(state, restored);
}

TEST_F(CheckpointTest, EmptyStateRoundTrip) {
  const State state; // defaults: no particles, identity cell, empty neighbour list
  const fs::path file = dir_ / "empty.h5";
  write_checkpoint(file, state, {});
  expect_bit_identical(state, read_checkpoint(file));
}

TEST_F(CheckpointTest, LongSceneTextIsKept) {
  CheckpointMeta meta;
  meta.scene_text = std::string(200000, 'x') + "\nend"; // beyond the 64 KiB header limit
  const fs::path file = dir_ / "long.h5";
  write_checkpoint(file, make_state(2, 1, 1), meta);
  CheckpointMeta back;
  read_checkpoint(file, &back);
  EXPECT_EQ(back.scene_text, meta.scene_text);
}

TEST_F(CheckpointTest, MissingFileIsInputErrorNamingTheFile) {
  const fs::path file = dir_ / "does_not_exist.h5";
  try {
    read_checkpoint(file);
    FAIL() << "no exception";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(file.string()), std::string::npos) << error.what();
  }
}

TEST_F(CheckpointTest, GarbageFileIsInputError) {
  const fs::path file = dir_ / "garbage.h5";
  std::ofstream(file) << "this is not an HDF5 file\n";
  EXPECT_THROW(read_checkpoint(file), InputError);
  EXPECT_THROW(read_checkpoint(dir_), InputError); // a directory
}

TEST_F(CheckpointTest, TruncatedCheckpointIsInputError) {
  const fs::path file = dir_ / "truncated.h5";
  write_checkpoint(file, make_state(50, 40, 9), {});
  fs::resize_file(file, fs::file_size(file) / 2);
  EXPECT_THROW(read_checkpoint(file), InputError);
}

TEST_F(CheckpointTest, CheckpointWithTheRemovedDissipatedEnergyStillLoads) {
  // Older checkpoints carry a scalar /dissipated_energy (never accumulated, since removed from
  // State): such a file must still load, bit-identical in everything else.
  const State state = make_state(3, 2, 5);
  const fs::path file = write_old_checkpoint(state, [](hid_t h5) {
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t set = H5Dcreate2(h5, "/dissipated_energy", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT,
                                 H5P_DEFAULT, H5P_DEFAULT);
    const double value = 1.5;
    EXPECT_GE(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value), 0);
    H5Dclose(set);
    H5Sclose(space);
  });
  expect_bit_identical(state, read_checkpoint(file));
}

TEST_F(CheckpointTest, CheckpointWithStoredContactOutputsStillLoads) {
  // Checkpoints written before the contact list stopped storing k_n, k_t and U hold them as
  // datasets: they are not read (the values follow from the stored state) and the file loads.
  const State state = make_state(3, 2, 5);
  const fs::path file = write_old_checkpoint(state, [](hid_t h5) {
    for (const char* name : {"/contacts/normal_stiffness", "/contacts/tangential_stiffness",
                             "/contacts/potential_energy"}) {
      const hsize_t size = 2;
      const hid_t space = H5Screate_simple(1, &size, nullptr);
      const hid_t set =
          H5Dcreate2(h5, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      const double values[2] = {1.0, 2.0};
      EXPECT_GE(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values), 0);
      H5Dclose(set);
      H5Sclose(space);
    }
  });
  expect_bit_identical(state, read_checkpoint(file));
}

TEST_F(CheckpointTest, ImageShiftBeyondWhatAContactStoresIsInputError) {
  // The file holds shifts as int32, a contact as int16: a component beyond ±32767 is refused
  // by name, never wrapped.
  const fs::path file = write_old_checkpoint(make_state(4, 2, 9), [](hid_t h5) {
    const hid_t set = H5Dopen2(h5, "/contacts/shift", H5P_DEFAULT);
    const std::int32_t values[6] = {0, 0, 1, 0, 40000, 0};
    EXPECT_GE(H5Dwrite(set, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, values), 0);
    H5Dclose(set);
  });
  try {
    read_checkpoint(file);
    FAIL() << "no exception";
  } catch (const InputError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("'/contacts/shift' index 1"), std::string::npos) << what;
    EXPECT_NE(what.find("40000"), std::string::npos) << what;
  }
}

TEST_F(CheckpointTest, CheckpointWithoutIdsLoadsInPackingOrder) {
  // Checkpoints written before the spatial order hold neither /particles/id nor
  // /neighbors/spatial_order: the particles are then in packing order and stay there.
  const fs::path file = write_old_checkpoint(make_state(4, 2, 9), [](hid_t h5) {
    EXPECT_GE(H5Ldelete(h5, "/particles/id", H5P_DEFAULT), 0);
    EXPECT_GE(H5Ldelete(h5, "/neighbors/spatial_order", H5P_DEFAULT), 0);
  });
  const State back = read_checkpoint(file);
  EXPECT_EQ(back.particles.id, (std::vector<std::int32_t>{0, 1, 2, 3}));
  EXPECT_FALSE(back.neighbors.spatial_order);
}

TEST_F(CheckpointTest, OtherHdf5FileIsInputError) {
  // A results table is a valid HDF5 file but not a checkpoint.
  {
    ResultsTable table(dir_, "results", {{"time", "s"}}, {});
    table.append({1.0});
  }
  const fs::path file = dir_ / "results.h5";
  ASSERT_TRUE(fs::exists(file));
  try {
    read_checkpoint(file);
    FAIL() << "no exception";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("not a granwave checkpoint"), std::string::npos)
        << error.what();
  }
}

TEST_F(CheckpointTest, InconsistentContactsAreInputError) {
  State state = make_state(1, 0, 1);
  state.contacts.push_back_key(0, 5, IVec3::Zero()); // particle 5 of 1
  const fs::path file = dir_ / "inconsistent.h5";
  write_checkpoint(file, state, {});
  try {
    read_checkpoint(file);
    FAIL() << "no exception";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(file.string()), std::string::npos) << error.what();
  }
}

TEST_F(CheckpointTest, MismatchedParticleArraysAreInputError) {
  State state = make_state(3, 0, 1);
  state.particles.mass.pop_back();
  const fs::path file = dir_ / "mismatch.h5";
  write_checkpoint(file, state, {});
  EXPECT_THROW(read_checkpoint(file), InputError);
}

TEST_F(CheckpointTest, FailedWriteThrowsRuntimeErrorAndLeavesNoTemporary) {
  const State state = make_state(3, 2, 1);
  // Into a directory that does not exist: H5Fcreate fails.
  const fs::path missing = dir_ / "no" / "such" / "dir" / "c.h5";
  try {
    write_checkpoint(missing, state, {});
    FAIL() << "no exception";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(missing.string()), std::string::npos) << error.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "no"));
  // Onto a non-empty directory: the temporary is written, the rename fails, the temporary goes.
  const fs::path blocked = dir_ / "blocked.h5";
  fs::create_directories(blocked / "inside");
  EXPECT_THROW(write_checkpoint(blocked, state, {}), std::runtime_error);
  EXPECT_FALSE(has_temporary(dir_, "blocked.h5"));
  EXPECT_TRUE(fs::is_directory(blocked));
}

TEST_F(CheckpointTest, XdmfSidecarDescribesTheParticles) {
  const State state = make_state(7, 5, 42);
  const fs::path file = dir_ / "snap_0001.h5";
  write_checkpoint(file, state, {});
  write_xdmf_snapshot(file, state);
  const fs::path xmf = dir_ / "snap_0001.xmf";
  ASSERT_TRUE(fs::exists(xmf));
  EXPECT_FALSE(has_temporary(dir_, "snap_0001.xmf"));
  const std::string text = read_text(xmf);
  EXPECT_EQ(text.rfind("<?xml", 0), 0u);
  EXPECT_NE(text.find("</Xdmf>"), std::string::npos);
  EXPECT_NE(text.find("TopologyType=\"Polyvertex\""), std::string::npos);
  EXPECT_NE(text.find("NumberOfElements=\"7\""), std::string::npos);
  EXPECT_NE(text.find("GeometryType=\"XYZ\""), std::string::npos);
  EXPECT_NE(text.find("Dimensions=\"7 3\""), std::string::npos);
  for (const char* path :
       {"snap_0001.h5:/particles/position", "snap_0001.h5:/particles/radius",
        "snap_0001.h5:/particles/velocity", "snap_0001.h5:/particles/angular_velocity"}) {
    EXPECT_NE(text.find(path), std::string::npos) << path;
  }
  EXPECT_NE(text.find("Name=\"radius\" AttributeType=\"Scalar\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"velocity\" AttributeType=\"Vector\""), std::string::npos);
  // Balanced elements: every opened tag is closed (DataItem: one per dataset).
  const auto count = [&text](const std::string& needle) {
    std::size_t n = 0;
    for (std::size_t at = text.find(needle); at != std::string::npos;
         at = text.find(needle, at + 1)) {
      ++n;
    }
    return n;
  };
  for (const std::string tag : {"Xdmf", "Domain", "Grid", "Geometry", "Attribute", "DataItem"}) {
    const std::size_t open = count("<" + tag + " ") + count("<" + tag + ">");
    EXPECT_EQ(open, count("</" + tag + ">")) << tag;
    EXPECT_GT(open, 0u) << tag;
  }
  EXPECT_EQ(count("<DataItem "), 7u); // position, radius, v, ω, F, motion, id
  EXPECT_NE(text.find("Name=\"id\" AttributeType=\"Scalar\""), std::string::npos);
}

} // namespace
} // namespace granwave
