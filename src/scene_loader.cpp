// Case-file parsing (the only user of yaml-cpp): YAML → typed Scene, checked once at the edge.
// Every error is one line `<file>: key '<a.b.c>': <what>` listing the valid keys or values.
#include "measured_record.hpp"
#include "packing.hpp"
#include "scene.hpp"
#include "yaml_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <tuple>
#include <unistd.h> // sysconf: physical memory for the particle-count check
#include <utility>
#include <vector>
#include <yaml-cpp/yaml.h>

namespace granwave {
namespace {

// A model slot: `name` or `{model: name, parameters...}`.
struct Slot {
  std::string model;
  YAML::Node map; // the parameters (only when has_map)
  bool has_map = false;
  std::string key; // key of the slot, e.g. contact.tangential
};

// The scene's reader: the checked YAML reads plus the contact-law model slots.
class Parser : public YamlReader {
public:
  using YamlReader::YamlReader;

  // Reads a model slot; `valid` maps each model name to its allowed keys besides `model`.
  Slot slot(const YAML::Node& n, const std::string& key,
            const std::vector<std::pair<std::string, Names>>& valid) const {
    Names models;
    for (const auto& [m, keys] : valid)
      models.push_back(m);
    Slot s{"", YAML::Node(), false, key};
    if (n.IsScalar()) {
      s.model = choice(n, key, models);
    } else if (n.IsMap()) {
      s.model = choice(required(n, key, "model"), key + ".model", models);
      s.map = n;
      s.has_map = true;
    } else {
      fail(key, "expected a model name or a map with 'model', got " + describe(n) +
                    " (valid models: " + join(models) + ")");
    }
    for (const auto& [m, keys] : valid) {
      if (m != s.model) continue;
      Names allowed{"model"};
      allowed.insert(allowed.end(), keys.begin(), keys.end());
      if (s.has_map) check_keys(s.map, key, allowed, " for model '" + m + "'");
    }
    return s;
  }
  // A parameter of a slot's model (required or optional).
  YAML::Node param(const Slot& s, const std::string& name) const {
    if (!s.has_map) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& map = s.map;
    return map[name];
  }
  YAML::Node required_param(const Slot& s, const std::string& name) const {
    const YAML::Node n = param(s, name);
    if (!n.IsDefined())
      fail(child_key(s.key, name), "missing required key (model '" + s.model + "')");
    return n;
  }
};

constexpr double half_pi = 0.5 * std::numbers::pi;

double friction_angle(const Parser& p, const YAML::Node& n, const std::string& key) {
  return p.in_range(n, key, 0.0, half_pi, true, "[0, pi/2) rad");
}

double damping_coefficient(const Parser& p, const YAML::Node& n, const std::string& key) {
  return p.in_range(n, key, 0.0, 1.0, true, "[0, 1)");
}

DiameterDistribution parse_diameter(const Parser& p, const YAML::Node& n, const std::string& key) {
  p.expect_map(n, key);
  DiameterDistribution d;
  d.distribution = p.choice(p.required(n, key, "distribution"), key + ".distribution",
                            {"uniform", "lognormal", "list"});
  const std::string context = " for distribution '" + d.distribution + "'";
  if (d.distribution == "list") {
    p.check_keys(n, key, {"distribution", "values", "weights"}, context);
    const YAML::Node values = p.required(n, key, "values");
    d.values = p.numbers(values, key + ".values");
    if (d.values.empty()) p.fail(key + ".values", "must not be empty");
    for (std::size_t i = 0; i < d.values.size(); ++i)
      p.positive(values[i], key + ".values[" + std::to_string(i) + "]");
    if (const YAML::Node w = n["weights"]; w.IsDefined()) {
      d.weights = p.numbers(w, key + ".weights");
      if (d.weights.size() != d.values.size())
        p.fail(key + ".weights", std::to_string(d.weights.size()) + " weights for " +
                                     std::to_string(d.values.size()) + " values");
      double sum = 0.0;
      for (std::size_t i = 0; i < d.weights.size(); ++i)
        sum += p.non_negative(w[i], key + ".weights[" + std::to_string(i) + "]");
      if (!(sum > 0.0)) p.fail(key + ".weights", "must not all be zero");
    }
    d.min = *std::min_element(d.values.begin(), d.values.end());
    d.max = *std::max_element(d.values.begin(), d.values.end());
    return d;
  }
  const bool lognormal = d.distribution == "lognormal";
  p.check_keys(n, key,
               lognormal ? Names{"distribution", "min", "max", "number_mean"}
                         : Names{"distribution", "min", "max"},
               context);
  const YAML::Node max = p.required(n, key, "max");
  d.min = p.positive(p.required(n, key, "min"), key + ".min");
  d.max = p.positive(max, key + ".max");
  if (d.min > d.max) p.fail(key + ".max", "must be >= min, got '" + max.Scalar() + "'");
  if (lognormal) {
    if (!(d.min < d.max)) p.fail(key + ".max", "must be > min, got '" + max.Scalar() + "'");
    const YAML::Node mean = p.required(n, key, "number_mean");
    d.number_mean = p.number(mean, key + ".number_mean");
    if (!(d.number_mean > d.min && d.number_mean < d.max))
      p.fail(key + ".number_mean", "must lie in (min, max), got '" + mean.Scalar() + "'");
    try {
      lognormal_log_mean(d);
    } catch (const InputError&) {
      p.fail(key + ".number_mean", "too close to min or max for a log-normal of log-sd " +
                                       std::to_string(lognormal_log_sd) + ", got '" +
                                       mean.Scalar() + "'");
    }
  }
  return d;
}

std::filesystem::path existing_file(const Parser& p, const YAML::Node& n, const std::string& key,
                                    const std::string& what) {
  const std::string file = p.string(n, key);
  if (file.empty()) p.fail(key, "must not be empty");
  // Relative paths are taken from the working directory (the CLI runs from the repository root).
  std::error_code ec;
  std::filesystem::path abs = std::filesystem::absolute(file, ec);
  if (ec || !std::filesystem::is_regular_file(abs, ec))
    p.fail(key, "no such file '" + abs.string() + "' (from '" + file +
                    "', relative to the working directory)" + what);
  return abs;
}

// A generated packing must fit in memory and in the 32-bit particle indices of the contact
// list. The estimate is the measured state size (granwave bench: 1,132 bytes per particle on
// the dense 5 MPa packing, Z 5.5, Verlet pairs included) rounded up, twice over for the
// generator's and the checkpoint writer's copies.
void check_particle_count(const Parser& p, std::int64_t count, const std::string& key) {
  constexpr double bytes_per_particle = 2.0 * 1150.0;
  const double estimate = bytes_per_particle * static_cast<double>(count);
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page_size = ::sysconf(_SC_PAGESIZE);
  const double memory = pages > 0 && page_size > 0
                            ? static_cast<double>(pages) * static_cast<double>(page_size)
                            : 0.0;
  char text[160];
  std::snprintf(text, sizeof text, "%lld particles need about %.3g GB (%.0f bytes each)",
                static_cast<long long>(count), estimate / 1e9, bytes_per_particle);
  if (count > std::numeric_limits<std::int32_t>::max())
    p.fail(
        key,
        std::string(text) +
            ", and the contact list indexes particles with 32-bit integers (at most 2147483647)");
  if (memory > 0.0 && estimate > memory) {
    char more[96];
    std::snprintf(more, sizeof more, "; this machine has %.3g GB", memory / 1e9);
    p.fail(key, std::string(text) + more);
  }
}

LatticePacking parse_lattice(const Parser& p, const YAML::Node& n) {
  const std::string k = "packing.lattice";
  p.check_keys(n, k, {"type", "constant", "copies", "orientation", "radius", "bonded"});
  LatticePacking l;
  l.type = p.choice(p.required(n, k, "type"), k + ".type", {"sc", "bcc", "fcc"});
  l.constant = p.positive(p.required(n, k, "constant"), k + ".constant");
  if (const YAML::Node c = n["copies"]; c.IsDefined()) {
    // One integer repeats the cell equally along x, y and z.
    if (c.IsScalar()) {
      l.copies = IVec3::Constant(static_cast<int>(p.positive_integer(c, k + ".copies")));
    } else {
      if (!c.IsSequence() || c.size() != 3)
        p.fail(k + ".copies", "expected one integer or a list [n1, n2, n3], got " + describe(c));
      for (int a = 0; a < 3; ++a)
        l.copies[a] =
            static_cast<int>(p.positive_integer(c[a], k + ".copies[" + std::to_string(a) + "]"));
    }
    for (int a = 0; a < 3; ++a)
      if (l.copies[a] > 4096) p.fail(k + ".copies", "at most 4096 per direction");
  }
  if (const YAML::Node o = n["orientation"]; o.IsDefined())
    l.orientation = p.choice(o, k + ".orientation", {"[001]", "[110]", "[111]"});
  if (const YAML::Node r = n["radius"]; r.IsDefined()) l.radius = p.positive(r, k + ".radius");
  if (const YAML::Node b = n["bonded"]; b.IsDefined())
    l.bonded = p.choice(b, k + ".bonded", {"true", "false"}) == "true";
  try {
    lattice_radius(l); // against the nearest and second neighbours
  } catch (const InputError& e) {
    const std::string what = e.what();
    p.fail(k + ".radius", what.substr(what.find(": ") + 2));
  }
  return l;
}

std::variant<GeneratePacking, ImportPacking, CheckpointPacking, LatticePacking>
parse_packing(const Parser& p, const YAML::Node& n) {
  const std::string key = "packing";
  p.check_keys(n, key, {"generate", "import", "checkpoint", "lattice"});
  const YAML::Node gen = n["generate"];
  const YAML::Node imp = n["import"];
  const YAML::Node chk = n["checkpoint"];
  const YAML::Node lat = n["lattice"];
  if (int(gen.IsDefined()) + int(imp.IsDefined()) + int(chk.IsDefined()) + int(lat.IsDefined()) !=
      1)
    p.fail(key, "exactly one of generate, import, checkpoint, lattice is required");
  if (lat.IsDefined()) return parse_lattice(p, lat);
  if (chk.IsDefined()) {
    const std::string k = "packing.checkpoint";
    p.check_keys(chk, k, {"file"});
    return CheckpointPacking{existing_file(p, p.required(chk, k, "file"), k + ".file",
                                           "; run the case that writes it first")};
  }
  if (gen.IsDefined()) {
    const std::string k = "packing.generate";
    p.check_keys(gen, k, {"count", "solid_fraction", "diameter"});
    GeneratePacking g;
    g.count = p.positive_integer(p.required(gen, k, "count"), k + ".count");
    check_particle_count(p, g.count, k + ".count");
    if (const YAML::Node f = gen["solid_fraction"]; f.IsDefined())
      g.solid_fraction = p.in_range(f, k + ".solid_fraction", 0.0, 0.74, false, "(0, 0.74)");
    g.diameter = parse_diameter(p, p.required(gen, k, "diameter"), k + ".diameter");
    return g;
  }
  const std::string k = "packing.import";
  p.check_keys(imp, k, {"file", "cell", "max_overlap", "format"});
  ImportPacking im;
  if (const YAML::Node f = imp["format"]; f.IsDefined())
    im.cell_rows = p.choice(f, k + ".format", {"granwave", "yade"}) == "yade"
                       ? CellRows::matrix_rows
                       : CellRows::cell_vectors;
  if (const YAML::Node v = imp["max_overlap"]; v.IsDefined())
    im.max_overlap = p.in_range(v, k + ".max_overlap", 0.0, 1.0, true, "[0, 1)");
  if (const YAML::Node c = imp["cell"]; c.IsDefined()) {
    // Rows of the YAML are the cell vectors a, b, c: the columns of h.
    const Mat3 h = p.mat3_rows(c, k + ".cell").transpose();
    const double v = std::abs(h.determinant());
    if (!(v > 0.0) || !std::isfinite(v))
      p.fail(k + ".cell", "the cell vectors are degenerate (volume " + std::to_string(v) + ")");
    im.cell = h;
  }
  im.file = existing_file(p, p.required(imp, k, "file"), k + ".file", "");
  return im;
}

Material parse_material(const Parser& p, const YAML::Node& n) {
  const std::string k = "material";
  p.check_keys(n, k, {"density", "young_modulus", "poisson_ratio"});
  Material m;
  m.density = p.positive(p.required(n, k, "density"), k + ".density");
  m.young_modulus = p.positive(p.required(n, k, "young_modulus"), k + ".young_modulus");
  m.poisson_ratio = p.in_range(p.required(n, k, "poisson_ratio"), k + ".poisson_ratio", -1.0, 0.5,
                               false, "(-1, 0.5)");
  return m;
}

// Reads the keys of one contact-law part for its `parse` (src/contact_law.hpp): the keys are
// the part's field names, below the slot's key (`contact.tangential.friction_angle`).
class PartReader {
public:
  PartReader(const Parser& p, const Slot& s) : p_(p), s_(s) {}
  double positive(std::string_view key) const {
    return p_.positive(p_.required_param(s_, std::string(key)), full(key));
  }
  double non_negative(std::string_view key) const {
    return p_.non_negative(p_.required_param(s_, std::string(key)), full(key));
  }
  double angle(std::string_view key) const {
    return friction_angle(p_, p_.required_param(s_, std::string(key)), full(key));
  }
  std::optional<double> optional_angle(std::string_view key) const {
    const YAML::Node n = p_.param(s_, std::string(key));
    if (!n.IsDefined()) return std::nullopt;
    return friction_angle(p_, n, full(key));
  }
  double restitution(std::string_view key) const {
    // (0, 1]: the reader's ranges are open above, so the bound is the double after 1.
    return p_.in_range(p_.required_param(s_, std::string(key)), full(key), 0.0,
                       std::nextafter(1.0, 2.0), false, "(0, 1]");
  }

private:
  std::string full(std::string_view key) const { return child_key(s_.key, std::string(key)); }
  const Parser& p_;
  const Slot& s_;
};

// Collects the keys a part's `parse` reads (each value a dummy), to list the valid keys.
struct KeyCollector {
  mutable Names keys;
  double positive(std::string_view key) const { return add(key); }
  double non_negative(std::string_view key) const { return add(key); }
  double angle(std::string_view key) const { return add(key); }
  std::optional<double> optional_angle(std::string_view key) const { return add(key); }
  double restitution(std::string_view key) const { return add(key); }
  double add(std::string_view key) const {
    keys.emplace_back(key);
    return 0.0;
  }
};

// A contact-law slot: its model name among the parts of the slot's list, then that part's keys.
template <class... Parts>
void parse_part(const Parser& p, const YAML::Node& n, const std::string& key, PartList<Parts...>,
                std::variant<Parts...>& out) {
  std::vector<std::pair<std::string, Names>> valid;
  (
      [&valid] {
        KeyCollector keys;
        Parts::parse(keys);
        valid.emplace_back(std::string(Parts::name), keys.keys);
      }(),
      ...);
  const Slot s = p.slot(n, key, valid);
  (
      [&] {
        if (s.model == Parts::name) out = Parts::parse(PartReader(p, s));
      }(),
      ...);
}

void parse_contact(const Parser& p, const YAML::Node& n, Scene& s) {
  const std::string k = "contact";
  p.check_keys(
      n, k, {"normal", "tangential", "rolling", "twisting", "normal_damping", "shear_kinematics"});
  parse_part(p, p.required(n, k, "normal"), k + ".normal", NormalParts{}, s.normal);
  if (const YAML::Node t = n["tangential"]; t.IsDefined())
    parse_part(p, t, k + ".tangential", TangentialParts{}, s.tangential);
  if (const YAML::Node r = n["rolling"]; r.IsDefined())
    parse_part(p, r, k + ".rolling", RollingParts{}, s.rolling);
  if (const YAML::Node w = n["twisting"]; w.IsDefined())
    parse_part(p, w, k + ".twisting", TwistingParts{}, s.twisting);
  if (const YAML::Node sk = n["shear_kinematics"]; sk.IsDefined())
    s.shear_kinematics = p.choice(sk, k + ".shear_kinematics",
                                  {"contact_point", "ratcheting_free"}) == "ratcheting_free"
                             ? ShearKinematics::ratcheting_free
                             : ShearKinematics::contact_point;
  if (const YAML::Node d = n["normal_damping"]; d.IsDefined())
    parse_part(p, d, k + ".normal_damping", DampingParts{}, s.normal_damping);
}

TimeStepSettings parse_timestep(const Parser& p, const YAML::Node& n) {
  const std::string k = "timestep";
  p.expect_map(n, k);
  TimeStepSettings t;
  std::string estimate = "p_wave";
  if (const YAML::Node e = n["estimate"]; e.IsDefined())
    estimate = p.choice(e, k + ".estimate", {"p_wave", "stiffness", "fixed"});
  t.estimate = estimate == "fixed"       ? TimeStepEstimate::fixed
               : estimate == "stiffness" ? TimeStepEstimate::stiffness
                                         : TimeStepEstimate::p_wave;
  if (t.estimate == TimeStepEstimate::fixed) {
    p.check_keys(n, k, {"estimate", "value"}, " for estimate 'fixed'");
    t.value = p.positive(p.required(n, k, "value", " for estimate 'fixed'"), k + ".value");
  } else {
    p.check_keys(n, k, {"estimate", "fraction"}, " for estimate '" + estimate + "'");
    if (const YAML::Node f = n["fraction"]; f.IsDefined()) {
      t.fraction = p.positive(f, k + ".fraction");
      if (t.fraction > 1.0) p.fail(k + ".fraction", "must lie in (0, 1], got '" + f.Scalar() + "'");
    }
  }
  return t;
}

std::optional<double> stage_damping(const Parser& p, const YAML::Node& n, const std::string& k) {
  if (const YAML::Node d = n["damping"]; d.IsDefined())
    return damping_coefficient(p, d, k + ".damping");
  return std::nullopt;
}

// Keys relax_method and adaptive_below of the relax and strain_path stages (src/scene.hpp).
std::pair<RelaxMethod, double> relax_method(const Parser& p, const YAML::Node& n,
                                            const std::string& k) {
  RelaxMethod method = RelaxMethod::cundall;
  double below = 3.0e-4;
  if (const YAML::Node v = n["relax_method"]; v.IsDefined())
    method = p.choice(v, k + ".relax_method", {"cundall", "adaptive"}) == "adaptive"
                 ? RelaxMethod::adaptive
                 : RelaxMethod::cundall;
  if (const YAML::Node v = n["adaptive_below"]; v.IsDefined()) {
    if (method != RelaxMethod::adaptive)
      p.fail(k + ".adaptive_below", "only valid with relax_method: adaptive");
    below = p.in_range(v, k + ".adaptive_below", 0.0, 1.0, false, "(0, 1)");
  }
  return {method, below};
}

// Key relax_step_fraction of the relax and strain_path stages (src/scene.hpp).
double relax_step_fraction(const Parser& p, const YAML::Node& n, const std::string& k) {
  if (const YAML::Node v = n["relax_step_fraction"]; v.IsDefined())
    return p.in_range(v, k + ".relax_step_fraction", 0.0, 1.0, false, "(0, 1)");
  return 0.0;
}

// Equal sub-increments of at most `increment` between turning points (both ends included).
std::vector<double> path_from_turning_points(const std::vector<double>& turning, double increment) {
  std::vector<double> out{turning.front()};
  for (std::size_t s = 1; s < turning.size(); ++s) {
    const double a = turning[s - 1], b = turning[s];
    const auto count = static_cast<long>(std::ceil(std::abs(b - a) / increment - 1e-9));
    for (long k = 1; k <= count; ++k)
      out.push_back(k == count ? b
                               : a + (b - a) * static_cast<double>(k) / static_cast<double>(count));
  }
  return out;
}

std::string strain_label(double e) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", e);
  return buf;
}

StrainPathStage parse_strain_path(const Parser& p, const YAML::Node& n, const std::string& k,
                                  const std::string& context,
                                  std::set<std::string>& checkpoint_names) {
  p.check_keys(n, k,
               {"stage", "turning_points", "increment", "strain_file", "compare_file",
                "strain_rate", "straining_damping", "relaxing_damping", "unbalanced_force",
                "max_relax_steps", "checkpoints", "checkpoint_every", "check_every", "relax_method",
                "adaptive_below", "relax_step_fraction"},
               context);
  StrainPathStage st;
  const YAML::Node tp = n["turning_points"];
  const YAML::Node sf = n["strain_file"];
  if (tp.IsDefined() == sf.IsDefined())
    p.fail(k, "exactly one of turning_points, strain_file is required for stage 'strain_path'");
  const auto check_strain = [&](double e, const std::string& key, const std::string& text) {
    if (!(std::abs(e) <= 0.5))
      p.fail(key, "axial strain must lie in [-0.5, 0.5], got '" + text + "'");
  };
  if (tp.IsDefined()) {
    st.turning_points = p.numbers(tp, k + ".turning_points");
    if (st.turning_points.size() < 2) p.fail(k + ".turning_points", "needs at least 2 points");
    for (std::size_t i = 0; i < st.turning_points.size(); ++i)
      check_strain(st.turning_points[i], k + ".turning_points[" + std::to_string(i) + "]",
                   tp[i].Scalar());
    st.increment =
        p.positive(p.required(n, k, "increment", " with turning_points"), k + ".increment");
    st.points = path_from_turning_points(st.turning_points, st.increment);
  } else {
    if (n["increment"].IsDefined()) p.fail(k + ".increment", "only valid with turning_points");
    st.strain_file = existing_file(p, sf, k + ".strain_file",
                                   "; the measured record is needed for its strain points (or "
                                   "give turning_points instead)");
    std::vector<MeasuredPoint> record;
    try {
      record = read_measured_record(st.strain_file);
    } catch (const InputError& e) {
      p.fail(k + ".strain_file", e.what());
    }
    if (record.size() < 2) p.fail(k + ".strain_file", "needs at least 2 rows");
    // e_a is counted from the stage start: the first row is the starting state.
    for (const MeasuredPoint& m : record)
      st.points.push_back(m.axial_strain - record.front().axial_strain);
    st.points.front() = 0.0;
    st.compare_file = st.strain_file;
  }
  if (const YAML::Node v = n["compare_file"]; v.IsDefined()) {
    // Only overlaid on the plot: an absent record is skipped with a message by the CLI.
    const std::string file = p.string(v, k + ".compare_file");
    if (file.empty()) p.fail(k + ".compare_file", "must not be empty");
    std::error_code ec;
    st.compare_file = std::filesystem::absolute(file, ec);
    if (std::filesystem::is_regular_file(st.compare_file, ec)) {
      try {
        read_measured_record(st.compare_file);
      } catch (const InputError& e) {
        p.fail(k + ".compare_file", e.what());
      }
    }
  }
  if (const YAML::Node v = n["checkpoint_every"]; v.IsDefined())
    st.checkpoint_every = p.positive_integer(v, k + ".checkpoint_every");
  if (const YAML::Node v = n["strain_rate"]; v.IsDefined())
    st.strain_rate = p.non_negative(v, k + ".strain_rate");
  if (const YAML::Node v = n["straining_damping"]; v.IsDefined())
    st.straining_damping = damping_coefficient(p, v, k + ".straining_damping");
  if (const YAML::Node v = n["relaxing_damping"]; v.IsDefined())
    st.relaxing_damping = damping_coefficient(p, v, k + ".relaxing_damping");
  if (const YAML::Node v = n["unbalanced_force"]; v.IsDefined())
    st.unbalanced_force = p.positive(v, k + ".unbalanced_force");
  if (const YAML::Node v = n["max_relax_steps"]; v.IsDefined())
    st.max_relax_steps = p.positive_integer(v, k + ".max_relax_steps");
  std::tie(st.relax_method, st.adaptive_below) = relax_method(p, n, k);
  st.relax_step_fraction = relax_step_fraction(p, n, k);
  if (const YAML::Node v = n["check_every"]; v.IsDefined())
    st.check_every = p.positive_integer(v, k + ".check_every");

  if (const YAML::Node c = n["checkpoints"]; c.IsDefined()) {
    if (!c.IsSequence()) p.fail(k + ".checkpoints", "expected a list, got " + describe(c));
    // Insert each checkpoint strain as an exact point of its branch.
    for (std::size_t i = 0; i < c.size(); ++i) {
      const std::string ck = k + ".checkpoints[" + std::to_string(i) + "]";
      p.check_keys(c[i], ck, {"branch", "axial_strain", "name"});
      StrainCheckpoint cp;
      cp.branch =
          static_cast<int>(p.positive_integer(p.required(c[i], ck, "branch"), ck + ".branch"));
      const YAML::Node e = p.required(c[i], ck, "axial_strain");
      cp.axial_strain = p.number(e, ck + ".axial_strain");
      check_strain(cp.axial_strain, ck + ".axial_strain", e.Scalar());
      cp.name = "state_b" + std::to_string(cp.branch) + "_e" + strain_label(cp.axial_strain);
      if (const YAML::Node nm = c[i]["name"]; nm.IsDefined()) cp.name = p.string(nm, ck + ".name");
      if (cp.name.empty() || cp.name.find_first_of("/\\") != std::string::npos)
        p.fail(ck + ".name", "must be a plain file name, got '" + cp.name + "'");
      if (!checkpoint_names.insert(cp.name).second)
        p.fail(ck + ".name", "duplicate checkpoint name '" + cp.name + "'");
      if (!insert_strain_checkpoint(st, cp))
        p.fail(ck + ".axial_strain", "'" + e.Scalar() + "' is not on branch " +
                                         std::to_string(cp.branch) + " of the path (branches 1.." +
                                         std::to_string(strain_path_branches(st.points).back()) +
                                         ")");
    }
  }
  return st;
}

Stage parse_stage(const Parser& p, const YAML::Node& n, const std::string& k,
                  std::set<std::string>& checkpoint_names) {
  p.expect_map(n, k);
  const std::string type = p.choice(p.required(n, k, "stage"), k + ".stage",
                                    {"compress", "relax", "run", "checkpoint", "strain_path"});
  const std::string context = " for stage '" + type + "'";
  if (type == "compress") {
    p.check_keys(n, k,
                 {"stage", "target_stress", "strain_rate", "tolerance", "unbalanced_force",
                  "damping", "max_steps", "pre_stress", "target_shear_stress", "target_porosity",
                  "porosity_tolerance", "friction_angle", "max_trials"},
                 context);
    CompressStage c;
    // A single number is an isotropic target.
    const auto stress = [&](const YAML::Node& t, const std::string& key) {
      const Vec3 v = t.IsScalar() ? Vec3::Constant(p.number(t, key)) : p.vec3(t, key);
      for (int a = 0; a < 3; ++a)
        if (!(v[a] > 0.0))
          p.fail(key, "must be > 0 (compression positive), got " + std::to_string(v[a]));
      return v;
    };
    c.target_stress = stress(p.required(n, k, "target_stress", context), k + ".target_stress");
    if (const YAML::Node v = n["pre_stress"]; v.IsDefined()) {
      if (!v.IsSequence())
        p.fail(k + ".pre_stress", "expected a list of targets, got " + describe(v));
      for (std::size_t i = 0; i < v.size(); ++i)
        c.pre_stress.push_back(stress(v[i], k + ".pre_stress[" + std::to_string(i) + "]"));
    }
    // Shear targets may have either sign; a single number applies to all three.
    if (const YAML::Node v = n["target_shear_stress"]; v.IsDefined())
      c.target_shear_stress = v.IsScalar() ? Vec3::Constant(p.number(v, k + ".target_shear_stress"))
                                           : p.vec3(v, k + ".target_shear_stress");
    if (const YAML::Node v = n["target_porosity"]; v.IsDefined())
      c.target_porosity = p.in_range(v, k + ".target_porosity", 0.26, 1.0, false,
                                     "(0.26, 1) (no sphere packing is denser than n = 0.26)");
    if (const YAML::Node v = n["porosity_tolerance"]; v.IsDefined())
      c.porosity_tolerance = p.in_range(v, k + ".porosity_tolerance", 0.0, 0.1, false, "(0, 0.1)");
    if (const YAML::Node v = n["friction_angle"]; v.IsDefined())
      c.friction_angle = friction_angle(p, v, k + ".friction_angle");
    if (const YAML::Node v = n["max_trials"]; v.IsDefined())
      c.max_trials = p.positive_integer(v, k + ".max_trials");
    for (const char* name : {"porosity_tolerance", "friction_angle", "max_trials"})
      if (n[name].IsDefined() && !c.target_porosity)
        p.fail(child_key(k, name), "only valid with target_porosity");
    if (const YAML::Node v = n["strain_rate"]; v.IsDefined())
      c.strain_rate = p.non_negative(v, k + ".strain_rate");
    if (const YAML::Node v = n["tolerance"]; v.IsDefined())
      c.tolerance = p.in_range(v, k + ".tolerance", 0.0, 1.0, false, "(0, 1)");
    if (const YAML::Node v = n["unbalanced_force"]; v.IsDefined())
      c.unbalanced_force = p.positive(v, k + ".unbalanced_force");
    if (const YAML::Node v = n["max_steps"]; v.IsDefined())
      c.max_steps = p.positive_integer(v, k + ".max_steps");
    c.damping = stage_damping(p, n, k);
    return c;
  }
  if (type == "relax") {
    p.check_keys(n, k,
                 {"stage", "unbalanced_force", "damping", "max_steps", "check_every",
                  "relax_method", "adaptive_below", "relax_step_fraction"},
                 context);
    RelaxStage r;
    std::tie(r.method, r.adaptive_below) = relax_method(p, n, k);
    r.step_fraction = relax_step_fraction(p, n, k);
    if (const YAML::Node v = n["check_every"]; v.IsDefined())
      r.check_every = p.positive_integer(v, k + ".check_every");
    if (const YAML::Node v = n["unbalanced_force"]; v.IsDefined())
      r.unbalanced_force = p.positive(v, k + ".unbalanced_force");
    if (const YAML::Node v = n["max_steps"]; v.IsDefined())
      r.max_steps = p.positive_integer(v, k + ".max_steps");
    r.damping = stage_damping(p, n, k);
    return r;
  }
  if (type == "run") {
    p.check_keys(n, k, {"stage", "steps", "velocity_gradient", "damping"}, context);
    RunStage r;
    r.steps = p.positive_integer(p.required(n, k, "steps", context), k + ".steps");
    if (const YAML::Node v = n["velocity_gradient"]; v.IsDefined())
      r.velocity_gradient = p.mat3_rows(v, k + ".velocity_gradient"); // row i = (L_i1 L_i2 L_i3)
    r.damping = stage_damping(p, n, k);
    return r;
  }
  if (type == "strain_path") return parse_strain_path(p, n, k, context, checkpoint_names);
  p.check_keys(n, k, {"stage", "name"}, context);
  CheckpointStage c;
  c.name = p.string(p.required(n, k, "name", context), k + ".name");
  if (c.name.empty() || c.name.find_first_of("/\\") != std::string::npos || c.name == "." ||
      c.name == "..")
    p.fail(k + ".name", "must be a plain file name, got '" + c.name + "'");
  if (!checkpoint_names.insert(c.name).second)
    p.fail(k + ".name", "duplicate checkpoint name '" + c.name + "'");
  return c;
}

Scene parse_scene(const Parser& p, const YAML::Node& root, const std::filesystem::path& file) {
  const Names top = {"name",       "seed",     "packing",   "material", "contact", "damping",
                     "integrator", "timestep", "neighbors", "guard",    "stages",  "output"};
  Scene s;
  s.file = file;
  p.check_keys(root, "", top);

  s.name = p.string(p.required(root, "", "name"), "name");
  if (s.name.empty()) p.fail("name", "must not be empty");
  // The name is the default output folder out/<name> and a file name in it: a path would write
  // outside the output folder.
  if (s.name.find_first_of("/\\") != std::string::npos || s.name == "." || s.name == ".." ||
      s.name.find('\0') != std::string::npos || s.name.find('\n') != std::string::npos)
    p.fail("name", "must be a plain file name (no '/', '\\', line break, '.' or '..'), got '" +
                       s.name + "'");
  if (const YAML::Node v = root["seed"]; v.IsDefined()) s.seed = p.unsigned_integer(v, "seed");
  s.packing = parse_packing(p, p.required(root, "", "packing"));
  s.material = parse_material(p, p.required(root, "", "material"));
  parse_contact(p, p.required(root, "", "contact"), s);

  if (const YAML::Node d = root["damping"]; d.IsDefined()) {
    const Slot sl = p.slot(d, "damping", {{"cundall", {"coefficient"}}, {"none", {}}});
    s.damping = sl.model == "cundall" ? damping_coefficient(p, p.required_param(sl, "coefficient"),
                                                            "damping.coefficient")
                                      : 0.0;
  }
  if (const YAML::Node v = root["integrator"]; v.IsDefined())
    s.scheme = p.choice(v, "integrator", {"velocity_verlet", "leapfrog"}) == "leapfrog"
                   ? IntegratorScheme::leapfrog
                   : IntegratorScheme::velocity_verlet;
  if (const YAML::Node v = root["timestep"]; v.IsDefined()) s.time_step = parse_timestep(p, v);
  if (const YAML::Node v = root["neighbors"]; v.IsDefined()) {
    p.check_keys(v, "neighbors", {"skin", "spatial_order"});
    if (const YAML::Node skin = v["skin"]; skin.IsDefined())
      s.skin = p.positive(skin, "neighbors.skin");
    if (const YAML::Node order = v["spatial_order"]; order.IsDefined())
      s.spatial_order = p.choice(order, "neighbors.spatial_order", {"true", "false"}) == "true";
  }
  if (const YAML::Node v = root["guard"]; v.IsDefined()) {
    p.check_keys(v, "guard", {"check_every", "energy_growth"});
    if (const YAML::Node c = v["check_every"]; c.IsDefined())
      s.guard.check_every = p.positive_integer(c, "guard.check_every");
    if (const YAML::Node g = v["energy_growth"]; g.IsDefined())
      s.guard.energy_growth = p.positive(g, "guard.energy_growth");
  }
  if (const YAML::Node v = root["stages"]; v.IsDefined()) {
    if (!v.IsSequence()) p.fail("stages", "expected a list of stages, got " + describe(v));
    std::set<std::string> checkpoint_names;
    for (std::size_t i = 0; i < v.size(); ++i)
      s.stages.push_back(
          parse_stage(p, v[i], "stages[" + std::to_string(i) + "]", checkpoint_names));
  }
  if (const YAML::Node v = root["output"]; v.IsDefined()) {
    p.check_keys(v, "output", {"every", "snapshots"});
    if (const YAML::Node e = v["every"]; e.IsDefined()) {
      s.output.every = p.integer(e, "output.every");
      if (s.output.every < 0) p.fail("output.every", "must be >= 0, got '" + e.Scalar() + "'");
    }
    if (const YAML::Node sn = v["snapshots"]; sn.IsDefined())
      s.output.snapshots = p.choice(sn, "output.snapshots", {"none", "xdmf"}) == "xdmf"
                               ? SnapshotFormat::xdmf
                               : SnapshotFormat::none;
  }
  return s;
}

} // namespace

Scene load_scene(const std::filesystem::path& file) {
  const std::string name = file.string();
  const YAML::Node root = load_yaml_map(name, "case file");
  const Parser parser(name);
  try {
    return parse_scene(parser, root, file);
  } catch (const YAML::Exception& e) { // not expected: every access above is checked
    throw InputError(name + ": YAML error at line " + std::to_string(e.mark.line + 1) + ": " +
                     e.msg);
  }
}

} // namespace granwave
