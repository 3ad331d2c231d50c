// `granwave verify`: runs the verification checks, prints one row per check and a summary, and
// writes report.json, report.md, convergence.csv and convergence.png into the output folder.
#include "app/child_process.hpp"
#include "app/commands.hpp"
#include "src/scene.hpp"
#include "verification/check_report.hpp"

#include <iostream>

namespace granwave::app {
int verify_command(const std::vector<std::string>& args) {
  const Options o =
      parse_options("verify", args, {"--only", "--json", "--out"}, {"--quick", "--help", "--list"});
  if (o.has("--help")) {
    std::cout
        << "usage: granwave verify [--quick] [--only NAME] [--json FILE] [--out DIR] [--list]\n\n"
           "Runs the verification checks against analytical references and prints, per row:\n"
           "quantity, simulated, reference, relative error, tolerance, wall time, pass/fail;\n"
           "then a summary per check and the convergence studies (observed order next to\n"
           "the expected one). Writes DIR/report.json, DIR/report.md, DIR/convergence.csv\n"
           "(error and wall time per level) and DIR/convergence.png (default DIR out/verify);\n"
           "--json FILE writes the JSON report there too. Exit 1 when any row fails.\n";
    return 0;
  }
  if (o.has("--list")) {
    for (const auto& c : verification::all_checks())
      std::cout << c.name << "  " << c.description << "\n";
    return 0;
  }
  verification::CheckOptions options;
  options.quick = o.has("--quick");
  options.output_dir = o.value("--out", "out/verify");
  options.run_command = run_command; // the lattice case files run as a user runs them
  options.probe_command = probe_command;
  const std::string only = o.value("--only");
  if (!only.empty()) {
    bool known = false;
    std::string names;
    for (const auto& c : verification::all_checks()) {
      known = known || c.name == only;
      names += (names.empty() ? "" : ", ") + c.name;
    }
    if (!known)
      throw InputError("granwave verify: unknown check '" + only + "' (valid: " + names + ")");
  }
  std::filesystem::create_directories(options.output_dir);
  const verification::Report report = verification::run_checks(options, only);
  verification::print_summary(report);
  const std::filesystem::path& out = options.output_dir;
  verification::write_report_json(out / "report.json", report);
  verification::write_report_markdown(out / "report.md", report);
  if (!o.value("--json").empty()) verification::write_report_json(o.value("--json"), report);
  if (!report.studies.empty()) {
    verification::write_convergence_csv(out / "convergence.csv", report);
    // The plot is a convenience: Debian's python3 with matplotlib; a missing one only warns.
    if (run_child(
            {"/usr/bin/python3",
             (std::filesystem::path(GRANWAVE_SOURCE_DIR) / "verification" / "plot_convergence.py")
                 .string(),
             (out / "convergence.csv").string(), (out / "convergence.png").string()}) != 0)
      std::cerr
          << "granwave verify: warning: could not plot convergence.png (needs /usr/bin/python3 "
             "with matplotlib)\n";
  }
  std::cout << "report: " << (out / "report.md").string() << ", " << (out / "report.json").string()
            << "\n";
  return report.all_pass() ? 0 : 1;
}

} // namespace granwave::app
