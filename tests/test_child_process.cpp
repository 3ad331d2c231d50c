// run_child starts programs by argument vector: names with shell metacharacters reach the child
// byte for byte and are never interpreted (no shell in between).
#include "app/child_process.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;
using granwave::app::run_child;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("granwave_child_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Each of these would run a command, split a word or end a quote if it passed through sh -c.
const std::vector<std::string> hostile_names = {
    "it's",
    "a \"b\" c",
    "$(touch injected)",
    "`touch injected`",
    "x; touch injected",
    "new\nline",
    "tab\there",
    "ünïcødé-粒子",
    "' ; touch injected ; '",
    "-dash-first",
    "&& touch injected",
    "$HOME",
};

} // namespace

TEST(ChildProcess, HostileNamesReachTheChildUnchanged) {
  const fs::path base = scratch("names");
  for (const std::string& name : hostile_names) {
    // A folder and a file both carrying the hostile name: cp sees them as one argument each.
    const fs::path folder = base / ("dir " + name);
    fs::create_directories(folder);
    const fs::path source = folder / (name + ".src");
    const fs::path target = folder / (name + ".dst");
    { std::ofstream(source, std::ios::binary) << name; }
    ASSERT_EQ(run_child({"/bin/cp", "--", source.string(), target.string()}), 0) << name;
    EXPECT_EQ(read(target), name) << name;
  }
  // Nothing was run by a shell: no file named `injected` anywhere under the base or here.
  for (const auto& entry : fs::recursive_directory_iterator(base))
    EXPECT_NE(entry.path().filename(), "injected") << entry.path();
  EXPECT_FALSE(fs::exists("injected"));
  fs::remove_all(base.parent_path());
}

TEST(ChildProcess, ArgumentsArriveAsOneWordEach) {
  // printf '%s\0' prints each argument followed by a NUL: the child's own view of its argv.
  const fs::path base = scratch("argv");
  const fs::path log = base / "argv.bin";
  std::vector<std::string> argv{"/usr/bin/printf", "%s\\0"};
  argv.insert(argv.end(), hostile_names.begin(), hostile_names.end());
  ASSERT_EQ(run_child(argv, {log}), 0);
  std::string expected;
  for (const std::string& name : hostile_names)
    expected += name + '\0';
  EXPECT_EQ(read(log), expected);
  fs::remove_all(base.parent_path());
}

TEST(ChildProcess, ExitStatusSignalAndMissingProgram) {
  EXPECT_EQ(run_child({"/bin/sh", "-c", "exit 7"}), 7);
  EXPECT_EQ(run_child({"/bin/true"}), 0);
  EXPECT_EQ(run_child({"/bin/false"}), 1);
  EXPECT_EQ(run_child({"/bin/sh", "-c", "kill -TERM $$"}), 128 + 15);
  const int missing = run_child({"/no/such/program"});
  EXPECT_TRUE(missing == 127 || missing == -1) << missing; // glibc: 127 from the child
  EXPECT_EQ(run_child({}), -1);
}
