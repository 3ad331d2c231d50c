// Reader of measured records (measured_record.hpp).
#include "measured_record.hpp"

#include "input_error.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>

namespace granwave {

std::vector<MeasuredPoint> read_measured_record(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::ifstream in(file);
  if (!in) throw InputError(name + ": cannot open measured record (no such file)");
  std::vector<MeasuredPoint> out;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    const std::string where = name + ":" + std::to_string(line_no) + ": ";
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream ss(line);
    std::vector<std::string> tokens;
    for (std::string t; ss >> t;)
      tokens.push_back(t);
    if (tokens.empty()) continue;
    if (tokens.size() != 4) {
      std::string row;
      for (const std::string& t : tokens)
        row += (row.empty() ? "" : " ") + t;
      throw InputError(where + "expected 4 columns (e_a p q n), got " +
                       std::to_string(tokens.size()) + ": '" + row + "'");
    }
    double v[4];
    for (int c = 0; c < 4; ++c) {
      std::string_view t = tokens[static_cast<std::size_t>(c)];
      if (!t.empty() && t.front() == '+') t.remove_prefix(1);
      const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v[c]);
      if (t.empty() || ec != std::errc{} || end != t.data() + t.size() || !std::isfinite(v[c]))
        throw InputError(where + "column " + std::to_string(c + 1) + ": not a finite number: '" +
                         tokens[static_cast<std::size_t>(c)] + "'");
    }
    if (!(std::abs(v[0]) <= 0.5))
      throw InputError(where + "axial strain |e_a| above 50 %: '" + tokens[0] + "'");
    out.push_back({v[0], v[1] * 1e6, v[2] * 1e6, v[3]}); // MPa → Pa
  }
  if (out.empty()) throw InputError(name + ": no data rows");
  return out;
}

} // namespace granwave
