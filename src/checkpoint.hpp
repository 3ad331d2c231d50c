// HDF5 checkpoint of a full State for a bit-identical restart, and an XDMF sidecar so that
// ParaView opens a checkpoint as points with radii (Glyph filter).
#pragma once

#include "state.hpp"

#include <filesystem>
#include <string>

namespace granwave {

// Provenance stored as string attributes on the root group of the checkpoint.
struct CheckpointMeta {
  std::string scene_name;
  std::string scene_text; // the case file, verbatim
  std::string git_hash;
  std::string created_by; // program and version, e.g. "granwave 0.1.0"
  // scene_fingerprint(scene_text): `--resume` refuses a state whose fingerprint differs from the
  // scene's. Empty when read from a checkpoint written before fingerprints existed.
  std::string scene_fingerprint;
};

// Fingerprint of a case file's text: FNV-1a 64 (16 hex digits) over its lines with trailing
// blanks cut and blank and whole-line `#` comment lines dropped, so editing a comment keeps it
// and changing any key or value changes it.
std::string scene_fingerprint(const std::string& scene_text);

// Layout (all datasets carry a "unit" attribute; counts are the dataset dimensions, 0 allowed):
//   /time, /step, /boundary_work                                         scalars
//   /particles/{position,velocity,angular_velocity,force,torque}        N×3 double
//   /particles/{radius,mass,inertia}                                     N double
//   /particles/motion                                                    N uint8 (Motion)
//   /contacts/{i,j}                                                      C int32
//   /contacts/shift                                                      C×3 int32 (|s| ≤ 32767)
//   /contacts/{shear_force,rolling_moment,normal}                        C×3 double
//   /contacts/{twisting_moment,overlap,normal_force}                     C double
//   /contacts/{branch,force,torque_i,torque_j}                           C×3 double, derived
//     from the above and the positions for readers of the file; not read back (older files
//     also hold normal_stiffness, tangential_stiffness, potential_energy: not read either)
//   /cell/{h,velocity_gradient}                                          3×3 double, row-major
//   /neighbors/{skin,max_radius} double, /neighbors/{builds} int64, /neighbors/fixed uint8,
//   /neighbors/reference_position M×3, /neighbors/reference_h 3×3, /neighbors/{offset,contact_of}
//   int32.
// Root attributes: format = "granwave-checkpoint", format_version = 1, and CheckpointMeta
// (scene_fingerprint optional on reading: older checkpoints have none).

// Writes `file` atomically (via `<file>.tmp` and a rename). Throws std::runtime_error naming the
// file on failure; the temporary file is removed.
void write_checkpoint(const std::filesystem::path& file, const State& state,
                      const CheckpointMeta& meta);

// Reads a checkpoint written by write_checkpoint. Throws InputError naming the file when it is
// missing, not HDF5, not a granwave checkpoint, or inconsistent. Fills `meta` when given.
// The arrays are returned as stored (any bits, for an exact round trip): a state that is to be
// run goes through read_valid_checkpoint.
State read_checkpoint(const std::filesystem::path& file, CheckpointMeta* meta = nullptr);

// read_checkpoint, then validate_state (checkpoint_validation.hpp): every index, offset, float,
// radius, mass, the cell and the velocities; InputError naming the file, dataset, index and
// value. What `run`, `probe`, `--resume` and calibration read.
State read_valid_checkpoint(const std::filesystem::path& file, CheckpointMeta* meta = nullptr);

// Writes `<stem>.xmf` next to `h5file` (atomically), describing the particles of a checkpoint
// already written to `h5file` with `state`: Polyvertex topology, XYZ geometry from
// /particles/position, and attributes radius, velocity, angular_velocity, force, motion.
void write_xdmf_snapshot(const std::filesystem::path& h5file, const State& state);

} // namespace granwave
