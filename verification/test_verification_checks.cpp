// Every registered verification check passes in quick mode (label verification): one test per
// check, each row reported on failure with its numbers.
#include "verification/check_report.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iterator>
#include <omp.h>
#include <stdexcept>

namespace granwave::verification {
namespace {

void expect_check_passes(const std::string& name) {
  // One thread: the checks are small (≤ 32 particles) and their results do not depend on the
  // thread count (bit-identical, test_torque_identity), while OpenMP barriers on an
  // oversubscribed machine (ctest -j) make them up to 100× slower.
  omp_set_num_threads(1);
  CheckOptions options;
  options.quick = true;
  const Report report = run_checks(options, name);
  ASSERT_FALSE(report.rows.empty()) << name << " produced no rows";
  for (const CheckRow& r : report.rows)
    EXPECT_TRUE(r.pass) << r.name << " " << r.quantity << ": simulated " << r.simulated
                        << ", reference " << r.reference << " [" << r.lower << ", " << r.upper
                        << "], rel_error " << r.rel_error << ", tolerance " << r.tolerance << " "
                        << r.note;
}

TEST(VerificationChecks, RegistryHasTheCollisionChecks) {
  std::vector<std::string> names;
  for (const Check& c : all_checks())
    names.push_back(c.name);
  for (const char* expected :
       {"hertz_collision", "oblique_gross_sliding", "energy_conservation", "stability_guard"})
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  EXPECT_THROW(run_checks(CheckOptions{}, "no_such_check"), std::invalid_argument);
}

TEST(VerificationChecks, HertzCollision) {
  expect_check_passes("hertz_collision");
}
TEST(VerificationChecks, ObliqueGrossSliding) {
  expect_check_passes("oblique_gross_sliding");
}
TEST(VerificationChecks, EnergyConservation) {
  expect_check_passes("energy_conservation");
}
TEST(VerificationChecks, StabilityGuard) {
  expect_check_passes("stability_guard");
}
TEST(VerificationChecks, LatticeSpectrum) {
  expect_check_passes("lattice_spectrum");
}
// The wave rows check the shipped probe analysis: broken on purpose (no window: the Hann
// window's leakage suppression gone; no zero padding: the fit has a quarter of the bins), the
// lattice spectrum check must fail. Without this a verification that ran its own pipeline
// would pass whatever the probes ship.
std::size_t failing_rows(const probes::SpectralAnalysisSettings& spectral) {
  omp_set_num_threads(1);
  CheckOptions options;
  options.quick = true;
  options.spectral = spectral;
  const Report report = run_checks(options, "lattice_spectrum");
  return static_cast<std::size_t>(std::count_if(report.rows.begin(), report.rows.end(),
                                                [](const CheckRow& r) { return !r.pass; }));
}
TEST(VerificationChecks, LatticeSpectrumFailsWithoutTheWindow) {
  probes::SpectralAnalysisSettings broken;
  broken.window = probes::Window::none;
  EXPECT_GT(failing_rows(broken), 0u);
}
TEST(VerificationChecks, LatticeSpectrumFailsWithoutPadding) {
  probes::SpectralAnalysisSettings broken;
  broken.padding = 1;
  EXPECT_GT(failing_rows(broken), 0u);
}
TEST(VerificationChecks, FccElasticConstants) {
  expect_check_passes("fcc_elastic_constants");
}
TEST(VerificationChecks, TimeOfFlight) {
  expect_check_passes("time_of_flight");
}
TEST(VerificationChecks, ScaleInvariance) {
  expect_check_passes("scale_invariance");
}
TEST(VerificationChecks, ExtremeContacts) {
  expect_check_passes("extreme_contacts");
}
TEST(VerificationChecks, UnstableLattice) {
  expect_check_passes("unstable_lattice");
}
TEST(VerificationChecks, EmtPackings) {
  expect_check_passes("emt_packings");
}

// The report files: JSON and Markdown carry every row and the convergence studies, and
// convergence.csv has one line per level.
TEST(VerificationChecks, Restitution) {
  expect_check_passes("restitution");
}
TEST(VerificationChecks, SphereWall) {
  expect_check_passes("sphere_wall");
}
TEST(VerificationChecks, ChainModeProjection) {
  expect_check_passes("chain_mode_projection");
}
TEST(VerificationChecks, PartialSlip) {
  expect_check_passes("partial_slip");
}

TEST(VerificationChecks, ReportFilesCarryRowsAndStudies) {
  omp_set_num_threads(1);
  CheckOptions options;
  options.quick = true;
  const Report report = run_checks(options, "hertz_collision");
  ASSERT_FALSE(report.studies.empty());
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "granwave_test_verification_report";
  std::filesystem::create_directories(dir);
  write_report_json(dir / "report.json", report);
  write_report_markdown(dir / "report.md", report);
  write_convergence_csv(dir / "convergence.csv", report);
  const auto read = [](const std::filesystem::path& f) {
    std::ifstream in(f);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string json = read(dir / "report.json");
  const std::string markdown = read(dir / "report.md");
  const std::string csv = read(dir / "convergence.csv");
  for (const CheckRow& r : report.rows) {
    EXPECT_NE(json.find("\"" + r.quantity + "\""), std::string::npos) << r.quantity;
    EXPECT_NE(markdown.find("| " + r.quantity + " |"), std::string::npos) << r.quantity;
  }
  std::size_t levels = 0;
  for (const ConvergenceStudy& c : report.studies) {
    levels += c.points.size();
    EXPECT_NE(json.find("\"" + c.name + "\""), std::string::npos) << c.name;
  }
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), levels + 1);
  EXPECT_FALSE(std::filesystem::exists(dir / "report.json.tmp"));
  std::filesystem::remove_all(dir);
}

// The work–precision bookkeeping on synthetic levels: error ∝ Δt², CPU ∝ 1/Δt gives cost order
// −1 and work–precision order −2 (exact power laws: rounding only); swapping two costs folds
// the line back, which cost_monotone reports. time_level repeats a run that takes < 0.1 s CPU
// five times (no timing is asserted).
TEST(VerificationChecks, WorkPrecisionOrders) {
  ConvergenceStudy study{"synthetic", "dt_s", 2.0, {}};
  for (const double dt : {1e-3, 5e-4, 2.5e-4, 1.25e-4})
    study.points.push_back({dt, 3.0 * dt * dt, 0.0, 1e-6 / dt, 5});
  EXPECT_NEAR(study.observed_order(), 2.0, 1e-12);
  EXPECT_NEAR(study.cost_order(), -1.0, 1e-12);
  EXPECT_NEAR(study.work_precision_order(), -2.0, 1e-12);
  EXPECT_TRUE(study.cost_monotone());
  std::swap(study.points[1].cpu_s, study.points[2].cpu_s);
  EXPECT_FALSE(study.cost_monotone());
  int calls = 0;
  const LevelCost cost = time_level([&] { ++calls; });
  EXPECT_EQ(cost.repetitions, 5);
  EXPECT_EQ(calls, 5);
  EXPECT_GE(cost.cpu_s, 0.0);
}

} // namespace
} // namespace granwave::verification
