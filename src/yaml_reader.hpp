// Checked reading of YAML case files: every error is one line `<file>: key '<a.b.c>': <what>`
// naming the valid keys or values. Shared by the scene, probe and calibration case loaders; its
// own library granwave_yaml (yaml-cpp and Eigen only, no DEM core).
#pragma once

#include "input_error.hpp"
#include "vec.hpp"

#include <cstdint>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

namespace granwave {

using Names = std::vector<std::string>;

std::string join(const Names& names);                                      // "a, b, c"
std::string child_key(const std::string& parent, const std::string& name); // "parent.name"
std::string describe(const YAML::Node& n); // 'value', a list, a map, null, nothing

// The top-level map of a case file; a missing file, a YAML syntax error or another top level is
// an InputError `<file>: ...` naming `what` (e.g. "case file") or the line and column.
YAML::Node load_yaml_map(const std::string& file, const std::string& what);

class YamlReader {
public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  void expect_map(const YAML::Node& n, const std::string& key) const;
  // n must be a map whose keys are all in `valid` (each once).
  void check_keys(const YAML::Node& n, const std::string& key, const Names& valid,
                  const std::string& context = "") const;
  YAML::Node required(const YAML::Node& map, const std::string& key, const std::string& name,
                      const std::string& context = "") const;
  std::string string(const YAML::Node& n, const std::string& key) const;
  std::string choice(const YAML::Node& n, const std::string& key, const Names& valid) const;
  // A plain (unquoted) finite number; YAML's .nan/.inf are recognised to be rejected clearly.
  double number(const YAML::Node& n, const std::string& key) const;
  double positive(const YAML::Node& n, const std::string& key) const;
  double non_negative(const YAML::Node& n, const std::string& key) const;
  // lo < v < hi, or lo <= v < hi when lo_closed.
  double in_range(const YAML::Node& n, const std::string& key, double lo, double hi, bool lo_closed,
                  const std::string& range_text) const;
  // An integer, also written as an exactly integral number such as 2e5.
  std::int64_t integer(const YAML::Node& n, const std::string& key) const;
  std::int64_t positive_integer(const YAML::Node& n, const std::string& key) const;
  std::uint64_t unsigned_integer(const YAML::Node& n, const std::string& key) const;
  std::vector<double> numbers(const YAML::Node& n, const std::string& key) const;
  Vec3 vec3(const YAML::Node& n, const std::string& key) const;
  // Three rows of three numbers; row i of the YAML is row i of the returned matrix.
  Mat3 mat3_rows(const YAML::Node& n, const std::string& key) const;
  const std::string& file() const { return file_; }

private:
  std::string file_;
};

} // namespace granwave
