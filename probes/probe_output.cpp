// Summary row and per-state tables of a probed state.
#include "probes/probe_output.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <regex>

namespace granwave::probes {

void SummaryRow::add(const std::string& name, const std::string& unit, double v) {
  columns.push_back({name, unit});
  values.push_back(v);
}

double SummaryRow::value(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i].name == name) return values[i];
  return std::numeric_limits<double>::quiet_NaN();
}

const char* const affine_modulus_meaning =
    "unrelaxed (affine) modulus of the same ±ξ increment: every particle held at the affine "
    "position, spinning with the increment's rigid rotation W = (L - L^T)/2, contacts evaluated "
    "once, no relaxation. The contacts see the symmetric strain only, so this is the modulus of "
    "verification/affine_moduli.md (Born term plus pre-force terms of the contact sums, as the "
    "verification rows check them) plus the turn of the pre-stress by W (G_xz: -(sigma_zz - "
    "sigma_xx)/2, G_yz: -(sigma_zz - sigma_yy)/2; M_z: none)";

StateLabel state_label(const std::filesystem::path& checkpoint, std::size_t index) {
  static const std::regex name(R"(state_b(\d+)_e([0-9.eE+-]+))");
  StateLabel l;
  l.index = index;
  l.name = checkpoint.stem().string();
  l.axial_strain = std::numeric_limits<double>::quiet_NaN();
  std::smatch m;
  if (std::regex_match(l.name, m, name)) {
    l.branch = std::stoi(m[1]);
    l.axial_strain = std::stod(m[2]);
  }
  return l;
}

SummaryRow summary_row(const StateProbeResult& r, const StateLabel& label) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SummaryRow sum;
  sum.add("state_index", "1", static_cast<double>(label.index));
  sum.add("branch", "1", label.branch);
  sum.add("axial_strain", "1", label.axial_strain);
  sum.add("p", "Pa", r.base.mean_stress);
  sum.add("q", "Pa", r.base.deviatoric_stress);
  sum.add("sigma_zz", "Pa", r.base.stress(2, 2));
  sum.add("porosity", "1", r.base.porosity);
  sum.add("bulk_density", "kg/m3", r.bulk_density);
  sum.add("mean_overlap", "m", r.base.mean_overlap);
  sum.add("mean_diameter", "m", r.mean_diameter);
  sum.add("rv_height", "m", r.rv_height);
  sum.add("particles", "1", static_cast<double>(r.particles));
  sum.add("time_step", "s", r.time_step);
  sum.add("base_unbalanced_force", "1", r.base_relax.unbalanced_force_ratio);
  sum.add("base_unbalanced_torque", "1", r.base_relax.unbalanced_torque_ratio);
  sum.add("base_relax_steps", "1", static_cast<double>(r.base_relax.steps));
  sum.add("base_relax_s", "s", r.base_relax_s);
  sum.add("estimated_p_speed", "m/s", r.speed_p);
  sum.add("estimated_s_speed", "m/s", r.speed_s);
  for (const StaticModeOutcome& s : r.statics) {
    const DegradationCurve& d = s.curve;
    const std::string m = to_string(d.mode);
    sum.add(m + "_modulus", "Pa", d.plateau.found ? d.plateau.modulus : nan);
    sum.add(m + "_affine_modulus", "Pa", d.affine_modulus.front());
    sum.add(m + "_plateau_from", "1", d.plateau.found ? d.plateau.from : nan);
    sum.add(m + "_plateau_to", "1", d.plateau.found ? d.plateau.to : nan);
    sum.add(m + "_noise_floor", "Pa", d.noise_floor);
    // The skew part's modulus at the smallest ξ (relaxed and affine): ~1 % of G in the affine
    // state (SCIENCE §5), 0 for the axial probe.
    sum.add(m + "_skew_modulus", "Pa", d.skew_modulus.front());
    sum.add(m + "_affine_skew_modulus", "Pa", d.affine_skew_modulus.front());
    sum.add(m + "_velocity", "m/s", d.plateau.found ? d.velocity : nan);
    sum.add(m + "_affine_velocity", "m/s", std::sqrt(d.affine_modulus.front() / d.bulk_density));
    sum.add(m + "_wall_s", "s", s.wall_s);
  }
  sum.add("control_s", "s", r.controls_s);
  for (const DynamicProbeOutcome& o : r.dynamics) {
    const std::string& p = o.name;
    sum.add(p + "_particles", "1", static_cast<double>(o.particles));
    sum.add(p + "_shear", "1", o.axis == 0 ? 1.0 : 0.0); // 1: S wave (x), 0: P wave (z)
    sum.add(p + "_v0", "m/s",
            o.frequency_domain ? o.frequency_domain->long_wavelength_velocity : nan);
    sum.add(p + "_v_far", "m/s", o.time_domain ? o.time_domain->far_velocity : nan);
    sum.add(p + "_v_slope", "m/s", o.time_domain ? o.time_domain->slope_velocity : nan);
    sum.add(p + "_contacts", "1", static_cast<double>(o.contacts));
    sum.add(p + "_contacts_changed", "1", static_cast<double>(o.contacts_changed));
    sum.add(p + "_rest_contacts_changed", "1", static_cast<double>(o.rest_contacts_changed));
    sum.add(p + "_rest_speed", "m/s", o.rest_speed);
    sum.add(p + "_rest_ratio", "1", o.rest_ratio);
    sum.add(p + "_dem_s", "s", o.dem_s);
    sum.add(p + "_recording_s", "s", o.recording_s);
    sum.add(p + "_analysis_s", "s", o.analysis_s);
    sum.add(p + "_cost_fraction", "1", (o.recording_s + o.analysis_s) / o.dem_s);
    sum.add(p + "_wall_s", "s", o.wall_s);
  }
  sum.add("wall_s", "s", r.wall_s);
  return sum;
}

bool is_physical_quantity(const std::string& name) {
  static const std::vector<std::string> names{
      "p", "q", "sigma_zz", "porosity", "bulk_density", "mean_overlap"};
  static const std::vector<std::string> suffixes{"_modulus", "_velocity", "_v0", "_v_far",
                                                 "_v_slope"};
  if (std::find(names.begin(), names.end(), name) != names.end()) return true;
  for (const std::string& s : suffixes)
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0)
      return true;
  return false;
}

void write_state_tables(const std::filesystem::path& dir, const ProbeCase& pc,
                        const StateProbeResult& r, const SummaryRow& summary,
                        const std::map<std::string, std::string>& attributes) {
  std::map<std::string, std::string> static_attributes = attributes;
  static_attributes["affine_modulus"] = affine_modulus_meaning;
  for (const StaticModeOutcome& s : r.statics) {
    const DegradationCurve& d = s.curve;
    ResultsTable t(dir, "static_" + to_string(d.mode),
                   {{"xi", "1"},
                    {"modulus", "Pa"},
                    {"affine_modulus", "Pa"},
                    {"modulus_plus", "Pa"},
                    {"modulus_minus", "Pa"},
                    {"degradation", "1"},
                    {"skew_modulus", "Pa"},
                    {"affine_skew_modulus", "Pa"}},
                   static_attributes);
    for (std::size_t i = 0; i < d.magnitude.size(); ++i)
      t.append({d.magnitude[i], d.modulus[i], d.affine_modulus[i], d.modulus_plus[i],
                d.modulus_minus[i],
                d.degradation.empty() ? std::numeric_limits<double>::quiet_NaN() : d.degradation[i],
                d.skew_modulus[i], d.affine_skew_modulus[i]});
    t.close();
  }
  for (std::size_t i = 0; i < r.dynamics.size(); ++i) {
    const DynamicProbeOutcome& o = r.dynamics[i];
    const DynamicProbeCase& dp = pc.dynamic_probes[i];
    if (o.time_domain) {
      ResultsTable t(dir, o.name + "_travel",
                     {{"distance", "m"}, {"travel_time", "s"}, {"velocity", "m/s"}}, attributes);
      for (const TravelPoint& p : o.time_domain->points)
        t.append({p.distance, p.travel_time, p.velocity});
      t.close();
    }
    if (!o.frequency_domain) continue;
    const FrequencyDomainResult& f = *o.frequency_domain;
    const Spectrum& sl = f.longitudinal;
    const Spectrum& st = f.transverse;
    if (dp.wants(Analysis::dispersion)) {
      // Branch 0 is the acoustic branch (when found), 1, 2, … the optical ones; `mode` is n of
      // k_n = 2πn/L. Phase and group velocity are those of each branch's own points.
      std::map<std::string, std::string> a = attributes;
      a["branch"] =
          "0: acoustic branch, followed from the long-wavelength limit; 1, 2, ...: optical "
          "branches (probes/branches.hpp)";
      ResultsTable t(dir, o.name + "_dispersion",
                     {{"mode", "1"},
                      {"branch", "1"},
                      {"k", "1/m"},
                      {"omega", "rad/s"},
                      {"gamma", "rad/s"},
                      {"phase_velocity", "m/s"},
                      {"group_velocity", "m/s"},
                      {"r_squared", "1"},
                      {"polarisation_share", "1"}},
                     a);
      double top_frequency = 0.0;
      for (std::size_t b = 0; b < f.branches.size(); ++b) {
        const Branch& br = f.branches[b];
        const double id = static_cast<double>(b) + (f.branches.front().acoustic ? 0.0 : 1.0);
        std::vector<double> k, w;
        for (const BranchPoint& p : br.points)
          k.push_back(p.wavenumber), w.push_back(p.fit.center);
        const std::vector<double> phase = phase_velocity(k, w), group = group_velocity(k, w);
        for (std::size_t i = 0; i < br.points.size(); ++i) {
          const BranchPoint& p = br.points[i];
          t.append({static_cast<double>(p.mode + 1), id, p.wavenumber, p.fit.center, p.fit.width,
                    phase[i], group[i], p.fit.r_squared, p.share});
          top_frequency = std::max(top_frequency, p.fit.center);
        }
      }
      t.close();
      // S(k, ω) up to 1.5 × the highest fitted ω, at most ~400 ω bins: enough for the heat map.
      const double top = 1.5 * top_frequency;
      std::size_t bins = 0;
      while (bins < sl.frequency.size() && sl.frequency[bins] <= top)
        ++bins;
      const std::size_t stride = std::max<std::size_t>(1, bins / 400);
      ResultsTable s(dir, o.name + "_spectrum",
                     {{"k", "1/m"}, {"omega", "rad/s"}, {"S_l", "m2/s"}, {"S_t", "m2/s"}},
                     attributes);
      for (std::size_t n = 0; n < sl.wavenumber.size(); ++n)
        for (std::size_t m = 0; m < bins; m += stride)
          s.append({sl.wavenumber[n], sl.frequency[m], sl.power[n][m], st.power[n][m]});
      s.close();
    }
    if (dp.wants(Analysis::vdos)) {
      const std::vector<double>& dos = f.density_of_states;
      const std::size_t stride = std::max<std::size_t>(1, dos.size() / 2000);
      ResultsTable t(dir, o.name + "_vdos", {{"omega", "rad/s"}, {"D", "s/rad"}}, attributes);
      for (std::size_t m = 0; m < dos.size(); m += stride)
        t.append({sl.frequency[m], dos[m]});
      t.close();
    }
  }
  ResultsTable t(dir, "summary", summary.columns, static_attributes);
  t.append(summary.values);
  t.close();
}

} // namespace granwave::probes
