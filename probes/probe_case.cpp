// Probe-case parsing: YAML → typed ProbeCase, checked once at the edge.
#include "probes/probe_case.hpp"

#include "src/yaml_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>
#include <string_view>
#include <yaml-cpp/yaml.h>

namespace granwave::probes {

std::string to_string(Polarisation polarisation) {
  return polarisation == Polarisation::P ? "P" : "S";
}

std::string to_string(Analysis analysis) {
  switch (analysis) {
  case Analysis::time_domain:
    return "time_domain";
  case Analysis::dispersion:
    return "dispersion";
  case Analysis::vdos:
    return "vdos";
  }
  return "?";
}

bool DynamicProbeCase::wants(Analysis a) const {
  return std::find(analyses.begin(), analyses.end(), a) != analyses.end();
}

namespace {

bool plain_name(const std::string& s) {
  return !s.empty() && s != "." && s != ".." && s.find_first_of("/\\ ") == std::string::npos;
}

RelaxSettings parse_relax(const YamlReader& r, const YAML::Node& n, const std::string& key,
                          RelaxSettings out) {
  r.check_keys(n, key,
               {"unbalanced_force", "damping", "max_steps", "check_every", "step_fraction"});
  if (const YAML::Node v = n["unbalanced_force"]; v.IsDefined())
    out.unbalanced_force = r.positive(v, key + ".unbalanced_force");
  if (const YAML::Node v = n["damping"]; v.IsDefined()) {
    out.damping = r.number(v, key + ".damping");
    if (!(out.damping >= 0.0 && out.damping < 1.0))
      r.fail(key + ".damping", "must lie in [0, 1), got '" + v.Scalar() + "'");
  }
  if (const YAML::Node v = n["max_steps"]; v.IsDefined())
    out.max_steps = r.positive_integer(v, key + ".max_steps");
  if (const YAML::Node v = n["check_every"]; v.IsDefined())
    out.check_every = r.positive_integer(v, key + ".check_every");
  if (const YAML::Node v = n["step_fraction"]; v.IsDefined())
    out.step_fraction = r.in_range(v, key + ".step_fraction", 0.0, 1.0, false, "(0, 1)");
  return out;
}

StaticProbeCase parse_static(const YamlReader& r, const YAML::Node& n) {
  r.check_keys(n, "static", {"modes", "magnitudes", "relax", "plateau", "strain_steps"});
  StaticProbeCase s;
  const YAML::Node modes = r.required(n, "static", "modes");
  if (!modes.IsSequence() || modes.size() == 0) r.fail("static.modes", "expected a non-empty list");
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const std::string m = r.choice(modes[i], "static.modes[" + std::to_string(i) + "]",
                                   {"axial_zz", "shear_xz", "shear_yz"});
    s.modes.push_back(m == "axial_zz"
                          ? StrainMode::axial_zz
                          : (m == "shear_xz" ? StrainMode::shear_xz : StrainMode::shear_yz));
  }
  const YAML::Node mag = r.required(n, "static", "magnitudes");
  r.check_keys(mag, "static.magnitudes", {"from", "to", "per_decade"});
  const double from =
      r.positive(r.required(mag, "static.magnitudes", "from"), "static.magnitudes.from");
  const double to = r.positive(r.required(mag, "static.magnitudes", "to"), "static.magnitudes.to");
  if (!(to >= from))
    r.fail("static.magnitudes.to", "must be >= from, got '" + mag["to"].Scalar() + "'");
  if (!(to <= 1e-2))
    r.fail("static.magnitudes.to",
           "a probe must be small (<= 1e-2), got '" + mag["to"].Scalar() + "'");
  const auto per_decade = r.positive_integer(r.required(mag, "static.magnitudes", "per_decade"),
                                             "static.magnitudes.per_decade");
  s.magnitudes = log_spaced(from, to, static_cast<int>(per_decade));
  if (const YAML::Node v = n["relax"]; v.IsDefined())
    s.relax = parse_relax(r, v, "static.relax", s.relax);
  if (const YAML::Node v = n["strain_steps"]; v.IsDefined())
    s.relax.strain_steps = r.positive_integer(v, "static.strain_steps");
  if (const YAML::Node v = n["plateau"]; v.IsDefined()) {
    r.check_keys(v, "static.plateau", {"tolerance", "min_points"});
    if (const YAML::Node t = v["tolerance"]; t.IsDefined())
      s.plateau.tolerance = r.positive(t, "static.plateau.tolerance");
    if (const YAML::Node m = v["min_points"]; m.IsDefined())
      s.plateau.min_points = static_cast<int>(r.positive_integer(m, "static.plateau.min_points"));
  }
  return s;
}

DynamicProbeCase parse_dynamic(const YamlReader& r, const YAML::Node& n, const std::string& key) {
  r.check_keys(n, key,
               {"name", "copies", "signal", "analyses", "duration", "max_frequency", "max_mode",
                "layer_width", "spectral_boundary", "snapshots"});
  DynamicProbeCase d;
  d.name = r.string(r.required(n, key, "name"), key + ".name");
  if (!plain_name(d.name)) r.fail(key + ".name", "must be a plain file name, got '" + d.name + "'");
  d.copies = static_cast<int>(r.positive_integer(r.required(n, key, "copies"), key + ".copies"));
  const std::string sk = key + ".signal";
  const YAML::Node sig = r.required(n, key, "signal");
  r.check_keys(sig, sk, {"shape", "frequency", "polarisation", "amplitude"});
  const std::string shape =
      r.choice(r.required(sig, sk, "shape"), sk + ".shape", {"impulse", "cosine", "sine"});
  d.shape = shape == "impulse" ? SignalShape::impulse
                               : (shape == "cosine" ? SignalShape::cosine : SignalShape::sine);
  if (d.shape != SignalShape::impulse)
    d.frequency = r.positive(r.required(sig, sk, "frequency"), sk + ".frequency");
  else if (sig["frequency"].IsDefined())
    r.fail(sk + ".frequency", "an impulse has no frequency");
  if (const YAML::Node v = sig["polarisation"]; v.IsDefined())
    d.polarisation =
        r.choice(v, sk + ".polarisation", {"P", "S"}) == "P" ? Polarisation::P : Polarisation::S;
  if (const YAML::Node v = sig["amplitude"]; v.IsDefined()) {
    d.amplitude = r.positive(v, sk + ".amplitude");
    if (!(d.amplitude < 1.0))
      r.fail(sk + ".amplitude",
             "must be < 1 (a fraction of the mean overlap), got '" + v.Scalar() + "'");
  }
  const YAML::Node an = r.required(n, key, "analyses");
  if (!an.IsSequence() || an.size() == 0) r.fail(key + ".analyses", "expected a non-empty list");
  for (std::size_t i = 0; i < an.size(); ++i) {
    const std::string a = r.choice(an[i], key + ".analyses[" + std::to_string(i) + "]",
                                   {"time_domain", "dispersion", "vdos"});
    d.analyses.push_back(a == "time_domain"
                             ? Analysis::time_domain
                             : (a == "dispersion" ? Analysis::dispersion : Analysis::vdos));
  }
  if (const YAML::Node v = n["duration"]; v.IsDefined())
    d.duration = r.positive(v, key + ".duration");
  if (const YAML::Node v = n["max_frequency"]; v.IsDefined())
    d.max_frequency = r.positive(v, key + ".max_frequency");
  if (const YAML::Node v = n["max_mode"]; v.IsDefined())
    d.max_mode = static_cast<int>(r.positive_integer(v, key + ".max_mode"));
  if (const YAML::Node v = n["layer_width"]; v.IsDefined())
    d.layer_width = r.positive(v, key + ".layer_width");
  if (const YAML::Node v = n["spectral_boundary"]; v.IsDefined())
    d.spectral_boundary =
        r.choice(v, key + ".spectral_boundary", {"periodic", "held"}) == "periodic"
            ? ColumnBoundary::periodic
            : ColumnBoundary::held;
  if (const YAML::Node v = n["snapshots"]; v.IsDefined()) {
    r.check_keys(v, key + ".snapshots", {"frames"});
    d.snapshot_frames = static_cast<int>(
        r.positive_integer(r.required(v, key + ".snapshots", "frames"), key + ".snapshots.frames"));
    if (d.snapshot_frames > 10000)
      r.fail(key + ".snapshots.frames", "at most 10000 frames, got '" + v["frames"].Scalar() + "'");
  }
  return d;
}

} // namespace

ProbeCase load_probe_case(const std::filesystem::path& file) {
  const std::string name = file.string();
  const YAML::Node root = load_yaml_map(name, "probe case");
  const YamlReader r(name);
  try {
    r.check_keys(
        root, "",
        {"name", "scene", "checkpoints", "threads", "relax", "static", "dynamic", "pictures"});
    ProbeCase c;
    c.file = file;
    c.name = r.string(r.required(root, "", "name"), "name");
    if (!plain_name(c.name)) r.fail("name", "must be a plain folder name, got '" + c.name + "'");
    c.scene = r.string(r.required(root, "", "scene"), "scene");
    const YAML::Node cps = r.required(root, "", "checkpoints");
    if (!cps.IsSequence() || cps.size() == 0)
      r.fail("checkpoints", "expected a non-empty list of checkpoint files");
    std::set<std::string> stems;
    for (std::size_t i = 0; i < cps.size(); ++i) {
      const std::string k = "checkpoints[" + std::to_string(i) + "]";
      c.checkpoints.emplace_back(r.string(cps[i], k));
      if (!stems.insert(c.checkpoints.back().stem().string()).second)
        r.fail(k, "two checkpoints named '" + c.checkpoints.back().stem().string() +
                      "' (their results would share a folder)");
    }
    if (const YAML::Node v = root["threads"]; v.IsDefined())
      c.threads = static_cast<int>(r.positive_integer(v, "threads"));
    c.base_relax.unbalanced_force = 1.0e-7; // SCIENCE §6: the RV relaxed to ≤ 1e-7 before stacking
    c.base_relax.max_steps = 1000000;
    if (const YAML::Node v = root["relax"]; v.IsDefined())
      c.base_relax = parse_relax(r, v, "relax", c.base_relax);
    if (const YAML::Node v = root["static"]; v.IsDefined()) c.static_probes = parse_static(r, v);
    if (const YAML::Node v = root["pictures"]; v.IsDefined()) {
      r.check_keys(v, "pictures", {"force_chains"});
      if (const YAML::Node f = v["force_chains"]; f.IsDefined())
        c.force_chains = r.choice(f, "pictures.force_chains", {"true", "false"}) == "true";
    }
    if (const YAML::Node v = root["dynamic"]; v.IsDefined()) {
      if (!v.IsSequence())
        r.fail("dynamic", "expected a list of dynamic probes, got " + describe(v));
      std::set<std::string> names;
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string k = "dynamic[" + std::to_string(i) + "]";
        c.dynamic_probes.push_back(parse_dynamic(r, v[i], k));
        if (!names.insert(c.dynamic_probes.back().name).second)
          r.fail(k + ".name", "duplicate probe name '" + c.dynamic_probes.back().name + "'");
      }
    }
    if (!c.static_probes && c.dynamic_probes.empty())
      r.fail("static", "no static or dynamic probes requested");
    return c;
  } catch (const YAML::Exception& e) {
    throw InputError(name + ": YAML error at line " + std::to_string(e.mark.line + 1) + ": " +
                     e.msg);
  }
}

void check_frequencies(const ProbeCase& probe_case, double time_step,
                       const std::filesystem::path& checkpoint) {
  const double nyquist = 0.5 / time_step;
  for (std::size_t i = 0; i < probe_case.dynamic_probes.size(); ++i) {
    const DynamicProbeCase& d = probe_case.dynamic_probes[i];
    const std::string k = "dynamic[" + std::to_string(i) + "]";
    auto fail = [&](const std::string& key, double f) {
      std::ostringstream m;
      m.precision(4);
      m << probe_case.file.string() << ": key '" << k << key << "': " << f
        << " Hz is above the Nyquist frequency " << nyquist << " Hz of the time step " << time_step
        << " s of " << checkpoint.string();
      throw InputError(m.str());
    };
    if (d.frequency > nyquist) fail(".signal.frequency", d.frequency);
    if (d.max_frequency && *d.max_frequency > nyquist) fail(".max_frequency", *d.max_frequency);
  }
}

} // namespace granwave::probes
