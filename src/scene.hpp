// A scene (case file) parsed once into typed, validated structs. Key names equal the YAML keys
// of cases/*.yaml; all values SI. Nothing downstream reads YAML.
#pragma once

#include "contact_law.hpp"
#include "input_error.hpp"
#include "physics.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace granwave {

struct DiameterDistribution {
  // `uniform`: uniform in [min, max]; `lognormal`: log-normal truncated to [min, max] whose
  // truncated number mean equals number_mean; `list`: values with weights (number fractions).
  std::string distribution = "uniform";
  double min = 0.0;            // [m]
  double max = 0.0;            // [m]
  double number_mean = 0.0;    // [m], lognormal only
  std::vector<double> values;  // [m], list only
  std::vector<double> weights; // [-], list only
};

struct GeneratePacking {
  std::int64_t count = 0; // number of spheres
  DiameterDistribution diameter;
  double solid_fraction = 0.3; // initial (loose) solid fraction [-]
};

// What the three cell rows of a packing file hold (key packing.import.format).
enum class CellRows {
  cell_vectors, // `granwave`: one cell vector a, b, c per row (what write_packing_text writes)
  matrix_rows,  // `yade`: the rows of the matrix h whose columns are the cell vectors, as
                // YADE's Cell.hSize reads row by row (a sheared cell is not symmetric)
};

struct ImportPacking {
  std::filesystem::path file; // text rows `x y z r` [m], optional 3 rows of cell vectors first
  std::optional<Mat3> cell;   // cell vectors (columns) [m] when not in the file
  // Largest overlap R_i + R_j − |d| allowed between two imported spheres, as a fraction of the
  // smaller radius [-] (key max_overlap). A DEM packing under stress overlaps by δ/R ~ 1e-3;
  // 5 % is well above any pressure the code models and far below the 40 % of a broken file.
  double max_overlap = 0.05;
  // Key format: `granwave` (the file's cell rows are the cell vectors) | `yade` (they are the
  // rows of YADE's Cell.hSize, whose columns are the cell vectors).
  CellRows cell_rows = CellRows::cell_vectors;
};

// Start from a checkpoint written by `granwave run` (HDF5, read by the I/O layer): positions,
// velocities, contacts with their history and the cell are kept.
struct CheckpointPacking {
  std::filesystem::path file; // checkpoint .h5
};

// A perfect crystal of identical spheres on exact lattice sites (the Bloch references of
// verification/lattice.hpp): the smallest orthogonal periodic cell of the lattice whose third
// vector (z, the axis a dynamic probe stacks its column along) is the crystal direction
// `orientation`, repeated `copies` times. Cell axes in crystal coordinates (cases/README.md):
// [001]: x = [100], y = [010] (SC, BCC) or x = [110], y = [-110] (FCC); [110]: x = [1-10],
// y = [001]; [111]: x = [1-10], y = [11-2].
struct LatticePacking {
  std::string type = "fcc";          // sc | bcc | fcc
  double constant = 0.0;             // a: edge of the conventional cubic cell [m]
  IVec3 copies = IVec3::Ones();      // repeats of the orthogonal cell along x, y, z [-]
  std::string orientation = "[001]"; // crystal direction along z: [001] | [110] | [111]
  // R [m]; default half the nearest-neighbour distance (touching, zero pre-force). A larger
  // radius closes every nearest pair by the pre-overlap δ₀ = 2R − r_nn.
  std::optional<double> radius;
  // The nearest pairs become a fixed contact list (never rebuilt) whose linear springs carry
  // tension and never open; needs linear normal and tangential springs.
  bool bonded = false;
};

// What Δt is a fraction of (SCIENCE §2); `fixed`: Δt given in seconds.
enum class TimeStepEstimate { p_wave, stiffness, fixed };

struct TimeStepSettings {
  TimeStepEstimate estimate = TimeStepEstimate::p_wave; // p_wave | stiffness | fixed
  double fraction = 0.1;                                // Δt = fraction × estimate [-]
  double value = 0.0;                                   // Δt [s] when estimate = fixed
};

struct GuardSettings {
  std::int64_t check_every = 100; // steps between checks
  double energy_growth = 1.0e3;   // stop when E_kin exceeds this × (energy budget) [-]
};

struct CompressStage {
  Vec3 target_stress = Vec3::Zero(); // σ_xx, σ_yy, σ_zz targets [Pa], compression positive
  double strain_rate = 0.0;          // max |ε̇| of the servo [1/s]; 0 picks one from Δt
  double tolerance = 0.01;           // relative stress error to stop [-]
  double unbalanced_force = 1.0e-3;  // ratio to stop [-]
  std::optional<double> damping;     // λ during the stage [-]
  std::int64_t max_steps = 1000000;  // per servo pass [-]
  // Servo targets reached first, in order (e.g. isotropic 5 MPa before the anisotropic state).
  std::vector<Vec3> pre_stress; // [Pa]
  // When set, every servo pass of the stage also drives the shear stresses σ_yz, σ_xz, σ_xy (in
  // that order) to these values by the symmetric shear rates of the cell, stopping when each is
  // within tolerance × the mean of the diagonal target; unset, the shear stresses are free [Pa].
  std::optional<Vec3> target_shear_stress;
  // Friction tuning (published workflow): when set, the compression from the state at the stage
  // start is repeated with a lowered friction angle, chosen by bisection/secant so that the final
  // porosity (after restoring the scene's friction and re-servoing to target_stress) is within
  // porosity_tolerance of target_porosity.
  std::optional<double> target_porosity; // n [-]
  double porosity_tolerance = 0.002;     // |n − target| to stop [-]
  std::optional<double> friction_angle;  // first trial μ_c [rad]; default half the scene's
  std::int64_t max_trials = 10;          // compressions before giving up [-]
};

// How a relaxation takes the kinetic energy out (key `relax_method` of the relax and strain_path
// stages; cases/README.md).
//  cundall:  Cundall local damping λ throughout.
//  adaptive: Cundall λ while the unbalanced force or torque ratio is at or above
//            `adaptive_below`; below it, no local damping but a viscous one proportional to mass
//            and inertia at the critical rate 2ω of the motion, ω² its Rayleigh quotient
//            (adaptive dynamic relaxation, Underwood 1983). Local damping acts in proportion to
//            |F|, so the slowest mode, the cell's fundamental, decays with an e-folding time of
//            about 4/ω; critical viscous damping takes about 1/ω. Force-free particles (rattlers)
//            keep coasting, as local damping leaves them.
enum class RelaxMethod { cundall, adaptive };

// Key `relax_step_fraction` of the relax and strain_path stages: the relaxation steps at this
// fraction of the stiffness-based critical time step 2/ω_max (timestep.hpp, Lanczos stopped
// after 30 iterations), taken anew from the state at every check of the criterion and used
// where it exceeds the scene's time step; 0: the scene's time step throughout. A relaxation's
// trajectory is not what is recorded, only its end state: the slowest mode, which sets the
// relaxing steps, takes a number of steps inversely proportional to Δt, and the p_wave step of
// the glass-bead cases is ~13× below 2/ω_max (cases/README.md).

struct RelaxStage {
  double unbalanced_force = 1.0e-5;          // stop when the ratio falls below [-]
  RelaxMethod method = RelaxMethod::cundall; // key relax_method
  double adaptive_below = 3.0e-4;            // adaptive: the ratio where it switches [-]
  double step_fraction = 0.0;                // key relax_step_fraction (0: off) [-]
  std::optional<double> damping;             // λ during the stage [-]
  std::int64_t max_steps = 1000000;
  std::int64_t check_every = 100; // steps between checks of the criterion [-]
};

struct RunStage {
  std::int64_t steps = 0;
  Mat3 velocity_gradient = Mat3::Zero(); // L of the cell during the stage [1/s]
  std::optional<double> damping;
};

struct CheckpointStage {
  std::string name; // file name (in the output folder) without extension
};

// A checkpoint on a strain path, keyed by (branch, e_a): branch counts the load/unload
// segments from 1; e_a is inserted into the path as an exact strain point.
struct StrainCheckpoint {
  int branch = 1;            // [-]
  double axial_strain = 0.0; // e_a [-]
  std::string name;          // file name; default state_b<branch>_e<e_a>
};

// Oedometric strain path (SCIENCE §4): ε_xx = ε_yy = 0 (L_xx = L_yy = 0), h_zz = h0 (1 − e_a)
// reached exactly at the end of each increment, each increment followed by relaxation.
struct StrainPathStage {
  std::vector<double> points;         // e_a after each increment, first = start [-] (resolved)
  std::vector<double> turning_points; // as written in the case (empty when from a file) [-]
  double increment = 0.0;             // max |Δe_a| per increment for turning points [-]
  std::filesystem::path strain_file;  // record with columns e_a p q n (empty: none)
  std::filesystem::path compare_file; // record overlaid on the plot (strain_file by default);
                                      // may be absent (the plot then says so and skips it)
  double strain_rate = 0.0;           // |ε̇_zz| while straining [1/s]; 0: 1e-6 per step
  double straining_damping = 0.2;     // λ while straining [-]
  double relaxing_damping = 0.9;      // λ while relaxing [-]
  RelaxMethod relax_method = RelaxMethod::cundall; // how each increment relaxes
  double adaptive_below = 3.0e-4;         // relax_method adaptive: the ratio where it switches [-]
  double relax_step_fraction = 0.0;       // relaxing Δt / 2/ω_max (0: the scene's Δt) [-]
  double unbalanced_force = 1.0e-5;       // relax each increment below this ratio [-]
  std::int64_t max_relax_steps = 1000000; // per increment [-]
  std::int64_t check_every = 100;         // steps between relaxation checks [-]
  std::vector<StrainCheckpoint> checkpoints;
  std::int64_t checkpoint_every = 0; // also a checkpoint every N increments (0: none) [-]
};

// Branch of each point of a strain path: 1 for the start, +1 at every reversal of direction.
std::vector<int> strain_path_branches(const std::vector<double>& points);

// Adds `checkpoint` to the stage, its e_a inserted into the path as an exact point of its
// branch (kept when already a point). Returns false, changing nothing, when e_a is not on that
// branch.
bool insert_strain_checkpoint(StrainPathStage& stage, const StrainCheckpoint& checkpoint);

using Stage = std::variant<CompressStage, RelaxStage, RunStage, CheckpointStage, StrainPathStage>;

enum class SnapshotFormat { none, xdmf };

struct OutputSettings {
  std::int64_t every = 0; // steps between rows of the time series; 0: end of stages
  // xdmf: `granwave run` also writes the force chains (XDMF line cells, |F_n|, the cell box) of
  // every checkpoint and of the end state (app/run.cpp, probes/xdmf_pictures.*).
  SnapshotFormat snapshots = SnapshotFormat::none;
};

struct Scene {
  std::filesystem::path file; // the case file it came from
  std::string name;
  std::uint64_t seed = 0;
  std::variant<GeneratePacking, ImportPacking, CheckpointPacking, LatticePacking> packing;
  Material material;
  // The contact-law parts as read (their keys); E*, G*, tan μ are derived by physics_of.
  NormalPart normal = HertzNormal{};
  TangentialPart tangential = NoTangential{};
  RollingPart rolling = NoRolling{};
  TwistingPart twisting = NoTwisting{};
  // contact.shear_kinematics: contact_point (default) | ratcheting_free (physics.hpp).
  ShearKinematics shear_kinematics = ShearKinematics::contact_point;
  DampingPart normal_damping = NoDamping{}; // viscous normal damping of the contacts
  double damping = 0.0;                     // Cundall λ of the scene [-]; stages may override
  IntegratorScheme scheme = IntegratorScheme::velocity_verlet;
  TimeStepSettings time_step;
  double skin = 0.0; // Verlet skin [m]; 0: 0.1 × smallest diameter... set by loader
  // Particles in a spatial order renewed at each neighbour-list build (NeighborList::
  // spatial_order); not for crystal packings, whose site order the verification reads.
  bool spatial_order = true;
  GuardSettings guard;
  std::vector<Stage> stages;
  OutputSettings output;
};

// Parses and validates a case file. Throws InputError naming file, key and value.
Scene load_scene(const std::filesystem::path& file);

} // namespace granwave
