// Probe-case parsing: the values of a full case, and one-line errors naming file, key and value
// for bad input (unknown key, N = 0, a frequency above the Nyquist of Δt, ...).
#include "probes/probe_case.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <string>
#include <unistd.h>

namespace granwave::probes {
namespace {

namespace fs = std::filesystem;

class ProbeCaseFile : public ::testing::Test {
protected:
  fs::path dir = fs::temp_directory_path() / ("granwave_probe_case_" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }
  fs::path write(const std::string& text) {
    const fs::path f = dir / "probes.yaml";
    std::ofstream(f) << text;
    return f;
  }
  // The InputError message of loading `text`, "" when it loads.
  std::string error_of(const std::string& text) {
    try {
      load_probe_case(write(text));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
};

const std::string head =
    "name: t\nscene: cases/demo/oedometer_small.yaml\ncheckpoints: [a/state_b1_e0.0011.h5]\n";
const std::string one_probe = "dynamic:\n  - {name: p, copies: 11, signal: {shape: cosine, "
                              "frequency: 3.8e5}, analyses: [time_domain]}\n";

TEST_F(ProbeCaseFile, FullCase) {
  const ProbeCase c = load_probe_case(write(
      head +
      "threads: 2\n"
      "relax: {unbalanced_force: 1.0e-8, step_fraction: 0.5}\n"
      "static:\n"
      "  modes: [axial_zz, shear_yz]\n"
      "  magnitudes: {from: 1.0e-8, to: 1.0e-4, per_decade: 4}\n"
      "  relax: {unbalanced_force: 1.0e-7, damping: 0.5, max_steps: 1000}\n"
      "  plateau: {tolerance: 0.02, min_points: 4}\n"
      "dynamic:\n"
      "  - {name: s_imp, copies: 22, signal: {shape: impulse, polarisation: S, amplitude: "
      "2.0e-2},\n"
      "     analyses: [dispersion, vdos], duration: 1.0e-5, max_frequency: 5.0e6, max_mode: 12,\n"
      "     layer_width: 5.0e-5, spectral_boundary: held}\n"
      "  - {name: p_sine, copies: 11, signal: {shape: sine, frequency: 1.9e5}, analyses: "
      "[time_domain]}\n"));
  EXPECT_EQ(c.name, "t");
  EXPECT_EQ(c.checkpoints.size(), 1u);
  EXPECT_EQ(c.threads, 2);
  EXPECT_DOUBLE_EQ(c.base_relax.unbalanced_force, 1e-8);
  EXPECT_EQ(c.base_relax.step_fraction, 0.5);
  ASSERT_TRUE(c.static_probes.has_value());
  EXPECT_EQ(c.static_probes->relax.step_fraction, 0.0); // off unless asked
  EXPECT_EQ(c.static_probes->modes,
            (std::vector<StrainMode>{StrainMode::axial_zz, StrainMode::shear_yz}));
  EXPECT_EQ(c.static_probes->magnitudes.size(), 17u); // 4 decades × 4 + 1
  EXPECT_DOUBLE_EQ(c.static_probes->relax.damping, 0.5);
  EXPECT_EQ(c.static_probes->relax.max_steps, 1000);
  EXPECT_EQ(c.static_probes->plateau.min_points, 4);
  ASSERT_EQ(c.dynamic_probes.size(), 2u);
  const DynamicProbeCase& s = c.dynamic_probes[0];
  EXPECT_EQ(s.copies, 22);
  EXPECT_EQ(s.shape, SignalShape::impulse);
  EXPECT_EQ(s.polarisation, Polarisation::S);
  EXPECT_DOUBLE_EQ(s.amplitude, 2e-2);
  EXPECT_TRUE(s.wants(Analysis::dispersion) && s.wants(Analysis::vdos) &&
              !s.wants(Analysis::time_domain));
  EXPECT_DOUBLE_EQ(*s.duration, 1e-5);
  EXPECT_EQ(*s.max_mode, 12);
  EXPECT_EQ(s.spectral_boundary, ColumnBoundary::held);
  const DynamicProbeCase& p = c.dynamic_probes[1];
  EXPECT_EQ(p.shape, SignalShape::sine);
  EXPECT_DOUBLE_EQ(p.frequency, 1.9e5);
  EXPECT_EQ(p.polarisation, Polarisation::P); // default
  EXPECT_DOUBLE_EQ(p.amplitude, 1e-2);        // SCIENCE §6 default
  EXPECT_FALSE(p.duration.has_value());
  EXPECT_EQ(p.spectral_boundary, ColumnBoundary::periodic); // default (probes/README.md)
}

TEST_F(ProbeCaseFile, BadInputNamesFileKeyAndValue) {
  const std::string file = (dir / "probes.yaml").string();
  std::string e = error_of(head + "colour: red\n" + one_probe);
  EXPECT_NE(e.find(file + ": key 'colour': unknown key"), std::string::npos) << e;
  e = error_of(head + "relax: {step_fraction: 1.5}\n" + one_probe);
  EXPECT_NE(e.find("key 'relax.step_fraction'"), std::string::npos) << e;
  EXPECT_NE(e.find("'1.5'"), std::string::npos) << e;
  e = error_of(head +
               "dynamic:\n  - {name: p, copies: 0, signal: {shape: impulse}, analyses: [vdos]}\n");
  EXPECT_NE(e.find("key 'dynamic[0].copies': must be > 0, got '0'"), std::string::npos) << e;
  e = error_of(head + "dynamic:\n  - {name: p, copies: 11, signal: {shape: cosine, frequency: -1}, "
                      "analyses: [vdos]}\n");
  EXPECT_NE(e.find("key 'dynamic[0].signal.frequency': must be > 0, got '-1'"), std::string::npos)
      << e;
  e = error_of(head + "dynamic:\n  - {name: p, copies: 11, signal: {shape: cosine, frequency: "
                      ".nan}, analyses: [vdos]}\n");
  EXPECT_NE(e.find("dynamic[0].signal.frequency"), std::string::npos) << e;
  e = error_of(head +
               "dynamic:\n  - {name: p, copies: 11, signal: {shape: chirp}, analyses: [vdos]}\n");
  EXPECT_NE(e.find("unknown value 'chirp' (valid: impulse, cosine, sine)"), std::string::npos) << e;
  e = error_of(head + "dynamic:\n  - {name: p, copies: 11, signal: {shape: impulse, frequency: "
                      "1e5}, analyses: [vdos]}\n");
  EXPECT_NE(e.find("an impulse has no frequency"), std::string::npos) << e;
  e = error_of(
      head + "dynamic:\n  - {name: p, copies: 11, signal: {shape: impulse}, analyses: [movie]}\n");
  EXPECT_NE(e.find("key 'dynamic[0].analyses[0]': unknown value 'movie'"), std::string::npos) << e;
  e = error_of(head + "dynamic:\n  - {name: p, copies: 11, signal: {shape: impulse}, analyses: "
                      "[vdos], spectral_boundary: open}\n");
  EXPECT_NE(
      e.find("key 'dynamic[0].spectral_boundary': unknown value 'open' (valid: periodic, held)"),
      std::string::npos)
      << e;
  e = error_of(head + "dynamic:\n  - {name: p, copies: 11, signal: {shape: impulse, amplitude: "
                      "1.5}, analyses: [vdos]}\n");
  EXPECT_NE(e.find("dynamic[0].signal.amplitude"), std::string::npos) << e;
  e = error_of("name: t\nscene: s.yaml\ncheckpoints: [a/x.h5, b/x.h5]\n" + one_probe);
  EXPECT_NE(e.find("key 'checkpoints[1]': two checkpoints named 'x'"), std::string::npos) << e;
  e = error_of(head);
  EXPECT_NE(e.find("no static or dynamic probes"), std::string::npos) << e;
  e = error_of(
      head +
      "static:\n  modes: [axial_zz]\n  magnitudes: {from: 1.0e-4, to: 1.0e-8, per_decade: 4}\n");
  EXPECT_NE(e.find("key 'static.magnitudes.to': must be >= from"), std::string::npos) << e;
  e = error_of(head + "dynamic: [\n");
  EXPECT_NE(e.find(file + ": YAML error at line"), std::string::npos) << e;
  EXPECT_NE(std::string(error_of("")).size(), 0u);
  fs::remove(dir / "probes.yaml");
  try {
    load_probe_case(dir / "probes.yaml");
    ADD_FAILURE() << "a missing case loads";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("no such file"), std::string::npos) << err.what();
  }
}

TEST_F(ProbeCaseFile, FrequencyAboveNyquistOfTheTimeStep) {
  const ProbeCase c = load_probe_case(write(head + one_probe));
  const double dt = 1e-9; // Nyquist 5e8 Hz
  EXPECT_NO_THROW(check_frequencies(c, dt, "a/state.h5"));
  try {
    check_frequencies(c, 1.0 / (2.0 * 3.7e5), "a/state.h5"); // Nyquist 3.7e5 Hz < 3.8e5 Hz
    ADD_FAILURE() << "no error for 380 kHz above a 370 kHz Nyquist";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("key 'dynamic[0].signal.frequency'"), std::string::npos) << m;
    EXPECT_NE(m.find("above the Nyquist frequency"), std::string::npos) << m;
    EXPECT_NE(m.find("a/state.h5"), std::string::npos) << m;
  }
}

TEST_F(ProbeCaseFile, Pictures) {
  // Off by default; on: the parsed frames and flag, and bad values named by key and value.
  const ProbeCase off = load_probe_case(write(head + one_probe));
  EXPECT_FALSE(off.force_chains);
  EXPECT_EQ(off.dynamic_probes.front().snapshot_frames, 0);
  const ProbeCase on = load_probe_case(
      write(head + "pictures: {force_chains: true}\n"
                   "dynamic:\n  - {name: p, copies: 11, signal: {shape: impulse}, analyses: "
                   "[time_domain], snapshots: {frames: 40}}\n"));
  EXPECT_TRUE(on.force_chains);
  EXPECT_EQ(on.dynamic_probes.front().snapshot_frames, 40);
  const std::string zero =
      error_of(head + "dynamic:\n  - {name: p, copies: 11, signal: {shape: "
                      "impulse}, analyses: [dispersion], snapshots: {frames: 0}}\n");
  EXPECT_NE(zero.find("dynamic[0].snapshots.frames"), std::string::npos) << zero;
  const std::string flag = error_of(head + "pictures: {force_chains: maybe}\n" + one_probe);
  EXPECT_NE(flag.find("pictures.force_chains"), std::string::npos) << flag;
  EXPECT_NE(flag.find("maybe"), std::string::npos) << flag;
}

} // namespace
} // namespace granwave::probes
