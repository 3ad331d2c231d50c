// `granwave verify`: runs the verification checks, prints one row per check, writes report.json.
#include <iostream>

#include "app/commands.hpp"
#include "src/scene.hpp"
#include "verification/check_report.hpp"

namespace granwave::app {

int verify_command(const std::vector<std::string>& args) {
  const Options o = parse_options("verify", args, {"--only", "--json", "--out"}, {"--quick", "--help", "--list"});
  if (o.has("--help")) {
    std::cout << "usage: granwave verify [--quick] [--only NAME] [--json FILE] [--out DIR] [--list]\n\n"
                 "Runs the verification checks against analytical references and prints, per row:\n"
                 "quantity, simulated, reference, relative error, tolerance, wall time, pass/fail.\n"
                 "Writes DIR/report.json (default out/verify) and convergence data; --json FILE\n"
                 "writes the report there too. Exit 1 when any row fails.\n";
    return 0;
  }
  if (o.has("--list")) {
    for (const auto& c : verification::all_checks()) std::cout << c.name << "  " << c.description << "\n";
    return 0;
  }
  verification::CheckOptions options;
  options.quick = o.has("--quick");
  options.output_dir = o.value("--out", "out/verify");
  const std::string only = o.value("--only");
  if (!only.empty()) {
    bool known = false;
    std::string names;
    for (const auto& c : verification::all_checks()) {
      known = known || c.name == only;
      names += (names.empty() ? "" : ", ") + c.name;
    }
    if (!known) throw InputError("granwave verify: unknown check '" + only + "' (valid: " + names + ")");
  }
  std::filesystem::create_directories(options.output_dir);
  const verification::Report report = verification::run_checks(options, only);
  verification::print_summary(report);
  verification::write_report_json(options.output_dir / "report.json", report);
  if (!o.value("--json").empty()) verification::write_report_json(o.value("--json"), report);
  return report.all_pass() ? 0 : 1;
}

}  // namespace granwave::app
