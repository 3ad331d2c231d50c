// Checked reading of YAML case files (see yaml_reader.hpp).
#include "yaml_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <set>
#include <string_view>
#include <system_error>

namespace granwave {

std::string join(const Names& names) {
  std::string out;
  for (const auto& n : names)
    out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::string child_key(const std::string& parent, const std::string& name) {
  return parent.empty() ? name : parent + "." + name;
}

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
  case YAML::NodeType::Null:
    return "null";
  case YAML::NodeType::Scalar:
    return "'" + n.Scalar() + "'";
  case YAML::NodeType::Sequence:
    return "a list";
  case YAML::NodeType::Map:
    return "a map";
  default:
    return "nothing";
  }
}

void YamlReader::fail(const std::string& key, const std::string& what) const {
  throw InputError(file_ + ": key '" + key + "': " + what);
}

void YamlReader::expect_map(const YAML::Node& n, const std::string& key) const {
  if (!n.IsMap()) fail(key, "expected a map, got " + describe(n));
}

void YamlReader::check_keys(const YAML::Node& n, const std::string& key, const Names& valid,
                            const std::string& context) const {
  expect_map(n, key);
  std::set<std::string> seen;
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) fail(key, "keys must be plain names, got " + describe(kv.first));
    const std::string name = kv.first.Scalar();
    if (std::find(valid.begin(), valid.end(), name) == valid.end())
      fail(child_key(key, name), "unknown key" + context + " (valid: " + join(valid) + ")");
    if (!seen.insert(name).second) fail(child_key(key, name), "duplicate key");
  }
}

YAML::Node YamlReader::required(const YAML::Node& map, const std::string& key,
                                const std::string& name, const std::string& context) const {
  const YAML::Node n = map[name];
  if (!n.IsDefined()) fail(child_key(key, name), "missing required key" + context);
  return n;
}

std::string YamlReader::string(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(key, "expected a string, got " + describe(n));
  return n.Scalar();
}

std::string YamlReader::choice(const YAML::Node& n, const std::string& key,
                               const Names& valid) const {
  const std::string v = string(n, key);
  if (std::find(valid.begin(), valid.end(), v) == valid.end())
    fail(key, "unknown value '" + v + "' (valid: " + join(valid) + ")");
  return v;
}

double YamlReader::number(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar() || n.Tag() == "!") fail(key, "expected a number, got " + describe(n));
  std::string_view t = n.Scalar();
  static const std::set<std::string_view> special = {".nan",  ".NaN",  ".NAN",  ".inf",
                                                     ".Inf",  ".INF",  "+.inf", "+.Inf",
                                                     "+.INF", "-.inf", "-.Inf", "-.INF"};
  if (special.count(t)) fail(key, "must be finite, got '" + n.Scalar() + "'");
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc{} || end != t.data() + t.size())
    fail(key, "expected a number, got '" + n.Scalar() + "'");
  if (!std::isfinite(v)) fail(key, "must be finite, got '" + n.Scalar() + "'");
  return v;
}

double YamlReader::positive(const YAML::Node& n, const std::string& key) const {
  const double v = number(n, key);
  if (!(v > 0.0)) fail(key, "must be > 0, got '" + n.Scalar() + "'");
  return v;
}
double YamlReader::non_negative(const YAML::Node& n, const std::string& key) const {
  const double v = number(n, key);
  if (!(v >= 0.0)) fail(key, "must be >= 0, got '" + n.Scalar() + "'");
  return v;
}

double YamlReader::in_range(const YAML::Node& n, const std::string& key, double lo, double hi,
                            bool lo_closed, const std::string& range_text) const {
  const double v = number(n, key);
  if (!((lo_closed ? v >= lo : v > lo) && v < hi))
    fail(key, "must lie in " + range_text + ", got '" + n.Scalar() + "'");
  return v;
}

std::int64_t YamlReader::integer(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar() || n.Tag() == "!") fail(key, "expected an integer, got " + describe(n));
  std::string_view t = n.Scalar();
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (!t.empty() && ec == std::errc{} && end == t.data() + t.size()) return v;
  // Also accept an exactly integral number such as 2e5.
  double d = 0.0;
  const auto [d_end, d_ec] = std::from_chars(t.data(), t.data() + t.size(), d);
  if (t.empty() || d_ec != std::errc{} || d_end != t.data() + t.size() || !std::isfinite(d) ||
      d != std::floor(d) || std::abs(d) > 9.0e15)
    fail(key, "expected an integer, got '" + n.Scalar() + "'");
  return static_cast<std::int64_t>(d);
}
std::int64_t YamlReader::positive_integer(const YAML::Node& n, const std::string& key) const {
  const std::int64_t v = integer(n, key);
  if (v <= 0) fail(key, "must be > 0, got '" + n.Scalar() + "'");
  return v;
}

std::uint64_t YamlReader::unsigned_integer(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar() || n.Tag() == "!") fail(key, "expected an integer, got " + describe(n));
  const std::string& t = n.Scalar();
  if (!t.empty() && t.front() == '-') fail(key, "must be >= 0, got '" + t + "'");
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc{} || end != t.data() + t.size())
    fail(key, "expected an unsigned 64-bit integer, got '" + t + "'");
  return v;
}

std::vector<double> YamlReader::numbers(const YAML::Node& n, const std::string& key) const {
  if (!n.IsSequence()) fail(key, "expected a list of numbers, got " + describe(n));
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i)
    out.push_back(number(n[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

Vec3 YamlReader::vec3(const YAML::Node& n, const std::string& key) const {
  if (!n.IsSequence() || n.size() != 3)
    fail(key, "expected a list of 3 numbers, got " + describe(n));
  const std::vector<double> v = numbers(n, key);
  return {v[0], v[1], v[2]};
}

Mat3 YamlReader::mat3_rows(const YAML::Node& n, const std::string& key) const {
  if (!n.IsSequence() || n.size() != 3)
    fail(key, "expected 3 rows of 3 numbers, got " + describe(n));
  Mat3 m;
  for (int i = 0; i < 3; ++i)
    m.row(i) = vec3(n[i], key + "[" + std::to_string(i) + "]").transpose();
  return m;
}

YAML::Node load_yaml_map(const std::string& file, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw InputError(file + ": cannot open " + what + " (no such file)");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw InputError(file + ": cannot open " + what);
  } catch (const YAML::Exception& e) {
    throw InputError(file + ": YAML error at line " + std::to_string(e.mark.line + 1) +
                     ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!root.IsMap())
    throw InputError(file + ": expected a map of keys at the top level, got " + describe(root));
  return root;
}

} // namespace granwave
