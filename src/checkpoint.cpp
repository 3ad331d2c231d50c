// HDF5 checkpoint of a full State and its XDMF sidecar (layout in checkpoint.hpp). Doubles are
// stored as IEEE little-endian binary64, so on x86/ARM the bytes are copied unchanged: the
// restart is bit-identical, subnormals, signed zeros and NaN payloads included.
#include "checkpoint.hpp"

#include "checkpoint_validation.hpp"
#include "hdf5_support.hpp"
#include "results_writer.hpp" // write_text_atomic
#include "scene.hpp"          // InputError

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace granwave {
namespace {

constexpr const char* format_name = "granwave-checkpoint";
constexpr std::int64_t format_version = 1;

// ---- HDF5 errors and handles (hdf5_support.hpp) ---------------------------------------------

// A failed HDF5 call; converted at the public boundary (runtime_error on write, InputError on
// read) with the file name prepended.
using Hdf5Error = hdf5::Error;
using hdf5::check;
using hdf5::Handle;
using hdf5::write_string_attribute;

// Element types: the in-memory type and the type stored in the file.
template <class T> struct H5Type;
template <> struct H5Type<double> {
  static hid_t memory() { return H5T_NATIVE_DOUBLE; }
  static hid_t file() { return H5T_IEEE_F64LE; }
  static constexpr H5T_class_t type_class = H5T_FLOAT;
};
template <> struct H5Type<std::int32_t> {
  static hid_t memory() { return H5T_NATIVE_INT32; }
  static hid_t file() { return H5T_STD_I32LE; }
  static constexpr H5T_class_t type_class = H5T_INTEGER;
};
template <> struct H5Type<std::int64_t> {
  static hid_t memory() { return H5T_NATIVE_INT64; }
  static hid_t file() { return H5T_STD_I64LE; }
  static constexpr H5T_class_t type_class = H5T_INTEGER;
};
template <> struct H5Type<std::uint8_t> {
  static hid_t memory() { return H5T_NATIVE_UINT8; }
  static hid_t file() { return H5T_STD_U8LE; }
  static constexpr H5T_class_t type_class = H5T_INTEGER;
};

// ---- writing --------------------------------------------------------------------------------

void write_int_attribute(hid_t object, const char* name, std::int64_t value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create scalar dataspace");
  const std::string what = std::string("attribute '") + name + "'";
  Handle attribute(H5Acreate2(object, name, H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose, "create " + what);
  check(H5Awrite(attribute, H5T_NATIVE_INT64, &value), "write " + what);
}

// Writes a dataset of shape `dims` (empty: scalar) from `data` (row-major) with a unit.
template <class T>
void write_dataset(hid_t file, const std::string& path, const T* data,
                   const std::vector<hsize_t>& dims, const char* unit) {
  hsize_t count = 1;
  for (const hsize_t d : dims)
    count *= d;
  Handle space(dims.empty() ? H5Screate(H5S_SCALAR)
                            : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
               H5Sclose, "create dataspace for " + path);
  Handle set(H5Dcreate2(file, path.c_str(), H5Type<T>::file(), space, H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT),
             H5Dclose, "create dataset " + path);
  if (count > 0) {
    check(H5Dwrite(set, H5Type<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
          "write dataset " + path);
  }
  write_string_attribute(set, "unit", unit);
}

template <class T>
void write_scalar(hid_t file, const std::string& path, T value, const char* unit) {
  write_dataset(file, path, &value, {}, unit);
}

template <class T>
void write_array(hid_t file, const std::string& path, const std::vector<T>& values,
                 const char* unit) {
  write_dataset(file, path, values.data(), {values.size()}, unit);
}

// N×3 from an array of fixed-size Eigen vectors (copied: no assumption on their padding).
template <class Vector>
void write_vectors(hid_t file, const std::string& path, const std::vector<Vector>& values,
                   const char* unit) {
  using Scalar = typename Vector::Scalar;
  std::vector<Scalar> flat;
  flat.reserve(3 * values.size());
  for (const Vector& v : values)
    flat.insert(flat.end(), {v[0], v[1], v[2]});
  write_dataset(file, path, flat.data(), {values.size(), 3}, unit);
}

// 3×3, row-major: element (r, c) of the file is m(r, c).
void write_matrix(hid_t file, const std::string& path, const Mat3& m, const char* unit) {
  double flat[9];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c)
      flat[3 * r + c] = m(r, c);
  }
  write_dataset(file, path, flat, {3, 3}, unit);
}

void create_group(hid_t file, const char* path) {
  Handle group(H5Gcreate2(file, path, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
               std::string("create group ") + path);
}

void write_state(hid_t file, const State& state, const CheckpointMeta& meta) {
  write_string_attribute(file, "format", format_name);
  write_int_attribute(file, "format_version", format_version);
  write_string_attribute(file, "scene_name", meta.scene_name);
  write_string_attribute(file, "scene_text", meta.scene_text);
  write_string_attribute(file, "git_hash", meta.git_hash);
  write_string_attribute(file, "created_by", meta.created_by);
  write_string_attribute(file, "scene_fingerprint", meta.scene_fingerprint);

  write_scalar(file, "/time", state.time, "s");
  write_scalar(file, "/step", state.step, "1");
  write_scalar(file, "/boundary_work", state.boundary_work, "J");

  const Particles& p = state.particles;
  create_group(file, "/particles");
  write_vectors(file, "/particles/position", p.position.to_vector(), "m");
  write_vectors(file, "/particles/velocity", p.velocity.to_vector(), "m/s");
  write_vectors(file, "/particles/angular_velocity", p.angular_velocity.to_vector(), "rad/s");
  write_vectors(file, "/particles/force", p.force.to_vector(), "N");
  write_vectors(file, "/particles/torque", p.torque.to_vector(), "N*m");
  write_array(file, "/particles/radius", p.radius.to_vector(), "m");
  write_array(file, "/particles/mass", p.mass, "kg");
  write_array(file, "/particles/inertia", p.inertia, "kg*m^2");
  std::vector<std::uint8_t> motion(p.motion.size());
  for (std::size_t k = 0; k < motion.size(); ++k) {
    motion[k] = static_cast<std::uint8_t>(p.motion[k]);
  }
  write_array(file, "/particles/motion", motion, "1");
  write_array(file, "/particles/id", p.id, "1");

  const ContactList& c = state.contacts;
  create_group(file, "/contacts");
  write_array(file, "/contacts/i", c.i, "1");
  write_array(file, "/contacts/j", c.j, "1");
  std::vector<IVec3> shift(c.size()); // int32 in the file
  for (std::size_t k = 0; k < c.size(); ++k)
    shift[k] = c.shift[k].cast<int>();
  write_vectors(file, "/contacts/shift", shift, "1");
  write_vectors(file, "/contacts/shear_force", c.shear_force.to_vectors(), "N");
  write_vectors(file, "/contacts/rolling_moment", c.rolling_moment.to_vectors(), "N*m");
  write_array(file, "/contacts/twisting_moment", c.twisting_moment, "N*m");
  write_vectors(file, "/contacts/normal", c.normal.to_vectors(), "1");
  write_array(file, "/contacts/overlap", c.overlap, "m");
  write_array(file, "/contacts/normal_force", c.normal_force, "N");
  // For readers of the file (Love–Weber stress, pictures): derived from the fields above and the
  // positions, as the step computes them; never read back.
  // A key naming no particle (a state the reader will refuse) gets NaN where particles enter.
  std::vector<Vec3> branch(c.size()), force(c.size()), torque_i(c.size()), torque_j(c.size());
  const auto names_particle = [&](std::int32_t index) {
    return index >= 0 && static_cast<std::size_t>(index) < p.size();
  };
  const Vec3 unknown = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  for (std::size_t k = 0; k < c.size(); ++k) {
    const bool keyed = names_particle(c.i[k]) && names_particle(c.j[k]);
    branch[k] = keyed ? contact_branch(state, k) : unknown;
    force[k] = c.force(k);
    torque_i[k] = keyed ? contact_torque_i(state, k) : unknown;
    torque_j[k] = keyed ? contact_torque_j(state, k) : unknown;
  }
  write_vectors(file, "/contacts/branch", branch, "m");
  write_vectors(file, "/contacts/force", force, "N");
  write_vectors(file, "/contacts/torque_i", torque_i, "N*m");
  write_vectors(file, "/contacts/torque_j", torque_j, "N*m");

  create_group(file, "/cell");
  write_matrix(file, "/cell/h", state.cell.h, "m");
  write_matrix(file, "/cell/velocity_gradient", state.cell.velocity_gradient, "1/s");

  const NeighborList& n = state.neighbors;
  create_group(file, "/neighbors");
  write_scalar(file, "/neighbors/skin", n.skin, "m");
  write_vectors(file, "/neighbors/reference_position", n.reference_position, "m");
  write_matrix(file, "/neighbors/reference_h", n.reference_h, "m");
  write_scalar(file, "/neighbors/max_radius", n.max_radius, "m");
  write_array(file, "/neighbors/offset", n.offset, "1");
  write_array(file, "/neighbors/contact_of", n.contact_of, "1");
  write_scalar(file, "/neighbors/builds", n.builds, "1");
  write_scalar(file, "/neighbors/fixed", static_cast<std::uint8_t>(n.fixed ? 1 : 0), "1");
  write_scalar(file, "/neighbors/spatial_order", static_cast<std::uint8_t>(n.spatial_order ? 1 : 0),
               "1");
}

// ---- reading --------------------------------------------------------------------------------

std::string read_string_attribute(hid_t object, const char* name) {
  const std::string what = std::string("attribute '") + name + "'";
  if (H5Aexists(object, name) <= 0) throw Hdf5Error("missing " + what);
  Handle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose, "open " + what);
  Handle stored(H5Aget_type(attribute), H5Tclose, "type of " + what);
  Handle space(H5Aget_space(attribute), H5Sclose, "dataspace of " + what);
  if (H5Tget_class(stored) != H5T_STRING || H5Sget_simple_extent_npoints(space) != 1) {
    throw Hdf5Error(what + " is not a single string");
  }
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
  check(H5Tset_cset(type, H5Tget_cset(stored)), "set string character set");
  if (H5Tis_variable_str(stored) > 0) {
    check(H5Tset_size(type, H5T_VARIABLE), "set string size");
    char* text = nullptr;
    check(H5Aread(attribute, type, &text), "read " + what);
    std::string value = text != nullptr ? text : "";
    H5Dvlen_reclaim(type, space, H5P_DEFAULT, &text);
    return value;
  }
  const std::size_t size = H5Tget_size(stored);
  std::vector<char> buffer(size + 1, '\0');
  check(H5Tset_size(type, size + 1), "set string size"); // room for the terminator
  check(H5Aread(attribute, type, buffer.data()), "read " + what);
  return std::string(buffer.data());
}

std::int64_t read_int_attribute(hid_t object, const char* name) {
  const std::string what = std::string("attribute '") + name + "'";
  if (H5Aexists(object, name) <= 0) throw Hdf5Error("missing " + what);
  Handle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose, "open " + what);
  Handle stored(H5Aget_type(attribute), H5Tclose, "type of " + what);
  Handle space(H5Aget_space(attribute), H5Sclose, "dataspace of " + what);
  if (H5Tget_class(stored) != H5T_INTEGER || H5Sget_simple_extent_npoints(space) != 1) {
    throw Hdf5Error(what + " is not a single integer");
  }
  std::int64_t value = 0;
  check(H5Aread(attribute, H5T_NATIVE_INT64, &value), "read " + what);
  return value;
}

// Reads a dataset whose rank is `dims.size()` and whose dimensions equal `dims` except the
// first when `dims[0]` is 0 (any length); returns the elements row-major and the length.
template <class T>
std::vector<T> read_dataset(hid_t file, const std::string& path, std::vector<hsize_t> dims,
                            std::size_t* length = nullptr) {
  Handle set(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose, "open dataset " + path);
  Handle stored(H5Dget_type(set), H5Tclose, "type of " + path);
  // Same class and width as written: only byte order may be converted (exactly).
  if (H5Tget_class(stored) != H5Type<T>::type_class || H5Tget_size(stored) != sizeof(T) ||
      (H5Type<T>::type_class == H5T_INTEGER &&
       H5Tget_sign(stored) != H5Tget_sign(H5Type<T>::memory()))) {
    throw Hdf5Error("dataset " + path + " has the wrong element type");
  }
  Handle space(H5Dget_space(set), H5Sclose, "dataspace of " + path);
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank != static_cast<int>(dims.size())) {
    throw Hdf5Error("dataset " + path + " has rank " + std::to_string(rank) + ", expected " +
                    std::to_string(dims.size()));
  }
  std::vector<hsize_t> actual(dims.size());
  if (rank > 0) check(H5Sget_simple_extent_dims(space, actual.data(), nullptr), "dims of " + path);
  hsize_t count = 1;
  for (std::size_t d = 0; d < dims.size(); ++d) {
    if ((d > 0 || dims[0] != 0) && actual[d] != dims[d]) {
      throw Hdf5Error("dataset " + path + " has the wrong shape");
    }
    count *= actual[d];
  }
  std::vector<T> values(count);
  if (count > 0) {
    check(H5Dread(set, H5Type<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
          "read dataset " + path);
  }
  if (length != nullptr) *length = dims.empty() ? 1 : actual[0];
  return values;
}

bool has_dataset(hid_t file, const std::string& path) {
  const htri_t exists = H5Lexists(file, path.c_str(), H5P_DEFAULT);
  if (exists < 0) throw Hdf5Error("cannot look up " + path);
  return exists > 0;
}

template <class T> T read_scalar(hid_t file, const std::string& path) {
  return read_dataset<T>(file, path, {}).front();
}

template <class T> std::vector<T> read_array(hid_t file, const std::string& path) {
  return read_dataset<T>(file, path, {0});
}

template <class Vector> std::vector<Vector> read_vectors(hid_t file, const std::string& path) {
  using Scalar = typename Vector::Scalar;
  std::size_t n = 0;
  const std::vector<Scalar> flat = read_dataset<Scalar>(file, path, {0, 3}, &n);
  std::vector<Vector> values(n);
  for (std::size_t k = 0; k < n; ++k) {
    values[k] = Vector(flat[3 * k], flat[3 * k + 1], flat[3 * k + 2]);
  }
  return values;
}

Mat3 read_matrix(hid_t file, const std::string& path) {
  const std::vector<double> flat = read_dataset<double>(file, path, {3, 3});
  Mat3 m;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c)
      m(r, c) = flat[3 * r + c];
  }
  return m;
}

State read_state(hid_t file) {
  State state;
  state.time = read_scalar<double>(file, "/time");
  state.step = read_scalar<std::int64_t>(file, "/step");
  state.boundary_work = read_scalar<double>(file, "/boundary_work");
  // Older checkpoints also hold /dissipated_energy (never accumulated, removed): not read.

  Particles& p = state.particles;
  // The record fields take one value per sphere: the position's length sets the count.
  const std::vector<Vec3> position = read_vectors<Vec3>(file, "/particles/position");
  p.resize(position.size());
  const auto read_field = [&](auto& field, const std::string& dataset, const auto& values) {
    if (values.size() != position.size())
      throw Hdf5Error("dataset '" + dataset + "': length " + std::to_string(values.size()) +
                      ": expected " + std::to_string(position.size()) + " (one per particle)");
    field = values;
  };
  read_field(p.position, "/particles/position", position);
  read_field(p.velocity, "/particles/velocity", read_vectors<Vec3>(file, "/particles/velocity"));
  read_field(p.angular_velocity, "/particles/angular_velocity",
             read_vectors<Vec3>(file, "/particles/angular_velocity"));
  read_field(p.force, "/particles/force", read_vectors<Vec3>(file, "/particles/force"));
  read_field(p.torque, "/particles/torque", read_vectors<Vec3>(file, "/particles/torque"));
  read_field(p.radius, "/particles/radius", read_array<double>(file, "/particles/radius"));
  p.mass = read_array<double>(file, "/particles/mass");
  p.inertia = read_array<double>(file, "/particles/inertia");
  const std::vector<std::uint8_t> motion = read_array<std::uint8_t>(file, "/particles/motion");
  p.motion.resize(motion.size());
  for (std::size_t k = 0; k < motion.size(); ++k) {
    if (motion[k] > static_cast<std::uint8_t>(Motion::kinematic)) {
      throw Hdf5Error("/particles/motion[" + std::to_string(k) + "] = " +
                      std::to_string(motion[k]) + " is not a Motion (0 free, 1 kinematic)");
    }
    p.motion[k] = static_cast<Motion>(motion[k]);
  }
  // Written since the spatial order; an older checkpoint's particles are in packing order.
  if (has_dataset(file, "/particles/id")) {
    p.id = read_array<std::int32_t>(file, "/particles/id");
  } else {
    p.id.resize(p.radius.size());
    std::iota(p.id.begin(), p.id.end(), 0);
  }

  ContactList& c = state.contacts;
  c.i = read_array<std::int32_t>(file, "/contacts/i");
  c.j = read_array<std::int32_t>(file, "/contacts/j");
  const std::vector<IVec3> shift = read_vectors<IVec3>(file, "/contacts/shift");
  c.shift.resize(shift.size());
  for (std::size_t k = 0; k < shift.size(); ++k) {
    try {
      c.shift[k] = narrow_shift(shift[k]);
    } catch (const std::out_of_range& e) {
      throw Hdf5Error("dataset '/contacts/shift' index " + std::to_string(k) + ": " + e.what());
    }
  }
  c.shear_force.assign(read_vectors<Vec3>(file, "/contacts/shear_force"));
  c.rolling_moment.assign(read_vectors<Vec3>(file, "/contacts/rolling_moment"));
  c.twisting_moment = read_array<double>(file, "/contacts/twisting_moment");
  c.normal.assign(read_vectors<Vec3>(file, "/contacts/normal"));
  c.overlap = read_array<double>(file, "/contacts/overlap");
  c.normal_force = read_array<double>(file, "/contacts/normal_force");

  state.cell.h = read_matrix(file, "/cell/h");
  state.cell.velocity_gradient = read_matrix(file, "/cell/velocity_gradient");

  NeighborList& n = state.neighbors;
  n.skin = read_scalar<double>(file, "/neighbors/skin");
  n.reference_position = read_vectors<Vec3>(file, "/neighbors/reference_position");
  n.reference_h = read_matrix(file, "/neighbors/reference_h");
  n.max_radius = read_scalar<double>(file, "/neighbors/max_radius");
  n.offset = read_array<std::int32_t>(file, "/neighbors/offset");
  n.contact_of = read_array<std::int32_t>(file, "/neighbors/contact_of");
  n.builds = read_scalar<std::int64_t>(file, "/neighbors/builds");
  n.fixed = read_scalar<std::uint8_t>(file, "/neighbors/fixed") != 0;
  n.spatial_order = has_dataset(file, "/neighbors/spatial_order") &&
                    read_scalar<std::uint8_t>(file, "/neighbors/spatial_order") != 0;
  index_contact_order(n, state.contacts);
  return state;
}

// Array lengths agree and contact keys name existing particles.
void check_consistent(const State& state) {
  const Particles& p = state.particles;
  const std::size_t n = p.size();
  for (const std::size_t size :
       {p.position.size(), p.velocity.size(), p.angular_velocity.size(), p.force.size(),
        p.torque.size(), p.mass.size(), p.inertia.size(), p.motion.size(), p.id.size()}) {
    if (size != n) throw Hdf5Error("particle arrays have different lengths");
  }

  const ContactList& c = state.contacts;
  const std::size_t m = c.size();
  for (const std::size_t size :
       {c.j.size(), c.shift.size(), c.shear_force.size(), c.rolling_moment.size(),
        c.twisting_moment.size(), c.normal.size(), c.overlap.size(), c.normal_force.size()}) {
    if (size != m) throw Hdf5Error("contact arrays have different lengths");
  }
  const auto valid = [n](std::int32_t index) {
    return index >= 0 && static_cast<std::size_t>(index) < n;
  };
  for (std::size_t k = 0; k < m; ++k) {
    for (const auto& [dataset, index] :
         {std::pair{"/contacts/i", c.i[k]}, std::pair{"/contacts/j", c.j[k]}}) {
      if (!valid(index)) {
        throw Hdf5Error(std::string("dataset '") + dataset + "' index " + std::to_string(k) +
                        ": value " + std::to_string(index) + ": not a particle index 0 <= i < " +
                        std::to_string(n));
      }
    }
  }
}

// ---- XDMF -----------------------------------------------------------------------------------

std::string exact(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

} // namespace

void write_checkpoint(const std::filesystem::path& file, const State& state,
                      const CheckpointMeta& meta) {
  // Walls (walls.hpp) are not part of the checkpoint format: refuse rather than drop them.
  if (!state.walls.empty())
    throw std::invalid_argument("write_checkpoint: a state with walls cannot be checkpointed");
  hdf5::silence();
  const auto write = [&](const std::filesystem::path& temporary) {
    Handle h5(H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
              "create " + temporary.string());
    write_state(h5, state, meta);
    h5.close("close " + temporary.string());
  };
  hdf5::replace_atomically(file, "cannot write checkpoint", write);
}

State read_checkpoint(const std::filesystem::path& file, CheckpointMeta* meta) {
  hdf5::silence();
  const std::string name = '\'' + file.string() + '\'';
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) {
    throw InputError("checkpoint file " + name + " not found");
  }
  if (H5Fis_hdf5(file.c_str()) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    throw InputError("checkpoint file " + name + " is not an HDF5 file");
  }
  try {
    Handle h5(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open file");
    if (H5Aexists(h5, "format") <= 0 || read_string_attribute(h5, "format") != format_name) {
      throw InputError("file " + name + " is not a granwave checkpoint (no attribute format = \"" +
                       format_name + "\")");
    }
    const std::int64_t version = read_int_attribute(h5, "format_version");
    if (version != format_version) {
      throw InputError("checkpoint " + name + " has format_version " + std::to_string(version) +
                       "; this build reads " + std::to_string(format_version));
    }
    State state = read_state(h5);
    check_consistent(state);
    if (meta != nullptr) {
      meta->scene_name = read_string_attribute(h5, "scene_name");
      meta->scene_text = read_string_attribute(h5, "scene_text");
      meta->git_hash = read_string_attribute(h5, "git_hash");
      meta->created_by = read_string_attribute(h5, "created_by");
      meta->scene_fingerprint = H5Aexists(h5, "scene_fingerprint") > 0
                                    ? read_string_attribute(h5, "scene_fingerprint")
                                    : "";
    }
    return state;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError("cannot read checkpoint " + name + ": " + e.what());
  }
}

State read_valid_checkpoint(const std::filesystem::path& file, CheckpointMeta* meta) {
  State state = read_checkpoint(file, meta);
  validate_state(state, "checkpoint '" + file.string() + "'");
  return state;
}

std::string scene_fingerprint(const std::string& scene_text) {
  std::uint64_t hash = 14695981039346656037ull; // FNV-1a 64 offset basis
  const auto feed = [&](char ch) {
    hash ^= static_cast<unsigned char>(ch);
    hash *= 1099511628211ull; // FNV prime
  };
  std::istringstream lines(scene_text);
  for (std::string line; std::getline(lines, line);) {
    while (!line.empty() && (line.back() == ' ' || line.back() == '\t' || line.back() == '\r'))
      line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    for (const char ch : line)
      feed(ch);
    feed('\n');
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

void write_xdmf_snapshot(const std::filesystem::path& h5file, const State& state) {
  const std::string n = std::to_string(state.particles.size());
  const std::string h5 = hdf5::xml_escape(h5file.filename().string());
  // One HDF5-backed data item: `dims` is "N" or "N 3".
  const auto item = [&](const std::string& dataset, const std::string& dims,
                        const char* number_type, int precision) {
    return "        <DataItem Dimensions=\"" + dims + "\" NumberType=\"" + number_type +
           "\" Precision=\"" + std::to_string(precision) + "\" Format=\"HDF\">" + h5 +
           ":/particles/" + dataset + "</DataItem>\n";
  };
  const auto attribute = [&](const std::string& dataset, bool vector, const char* number_type,
                             int precision) {
    return "      <Attribute Name=\"" + dataset + "\" AttributeType=\"" +
           (vector ? "Vector" : "Scalar") + "\" Center=\"Node\">\n" +
           item(dataset, vector ? n + " 3" : n, number_type, precision) + "      </Attribute>\n";
  };
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\" ?>\n"
      << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
      << "  <Domain>\n"
      << "    <Grid Name=\"particles\" GridType=\"Uniform\">\n"
      << "      <Time Value=\"" << exact(state.time) << "\"/>\n"
      << "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
      << "\" NodesPerElement=\"1\"/>\n"
      << "      <Geometry GeometryType=\"XYZ\">\n"
      << item("position", n + " 3", "Float", 8) << "      </Geometry>\n"
      << attribute("radius", false, "Float", 8) << attribute("velocity", true, "Float", 8)
      << attribute("angular_velocity", true, "Float", 8) << attribute("force", true, "Float", 8)
      << attribute("motion", false, "UChar", 1) << attribute("id", false, "Int", 4)
      << "    </Grid>\n"
      << "  </Domain>\n"
      << "</Xdmf>\n";
  std::filesystem::path xmf = h5file;
  xmf.replace_extension(".xmf");
  write_text_atomic(xmf, xml.str());
}

} // namespace granwave
