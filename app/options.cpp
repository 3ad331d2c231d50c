// Command-line option parsing shared by the subcommands.
#include "app/commands.hpp"
#include "src/scene.hpp"

#include <algorithm>
#include <charconv>

namespace granwave::app {

bool Options::has(const std::string& flag) const {
  return std::find(flags.begin(), flags.end(), flag) != flags.end();
}

std::string Options::value(const std::string& key, const std::string& fallback) const {
  for (const auto& [k, v] : values)
    if (k == key) return v;
  return fallback;
}

std::int64_t Options::integer(const std::string& key, std::int64_t fallback,
                              std::int64_t minimum) const {
  const std::string text = value(key);
  if (text.empty()) return fallback;
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size() || v < minimum)
    throw InputError("granwave " + command + ": option '" + key + "': expected an integer >= " +
                     std::to_string(minimum) + ", got '" + text + "'");
  return v;
}

Options parse_options(const std::string& command, const std::vector<std::string>& args,
                      const std::vector<std::string>& value_keys,
                      const std::vector<std::string>& flag_keys) {
  Options o;
  o.command = command;
  auto valid = [&] {
    std::string s;
    for (const auto& k : value_keys)
      s += (s.empty() ? "" : ", ") + k + " VALUE";
    for (const auto& k : flag_keys)
      s += (s.empty() ? "" : ", ") + k;
    return s.empty() ? std::string("none") : s;
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0) {
      o.positional.push_back(a);
      continue;
    }
    if (std::find(flag_keys.begin(), flag_keys.end(), a) != flag_keys.end()) {
      o.flags.push_back(a);
    } else if (std::find(value_keys.begin(), value_keys.end(), a) != value_keys.end()) {
      if (i + 1 >= args.size())
        throw InputError("granwave " + command + ": option '" + a + "' needs a value");
      o.values.emplace_back(a, args[++i]);
    } else {
      throw InputError("granwave " + command + ": unknown option '" + a + "' (valid: " + valid() +
                       ")");
    }
  }
  return o;
}

} // namespace granwave::app
