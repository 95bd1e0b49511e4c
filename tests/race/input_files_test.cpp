// Every file the race reads is a regular file of bounded size (docs/inputs.md): scenario,
// parameter, forbidden, configurations and instances files, each through its public reader.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "race/error.hpp"
#include "race/parameters.hpp"
#include "race/scenario.hpp"
#include "tests/support/temp_dir.hpp"

namespace automode::race {
namespace {

namespace fs = std::filesystem;
using automode::testing::test_dir;

struct Kind {
  std::string what;  // as the messages name it
  std::size_t cap;
  std::function<void(const std::string&)> read;
};

const ParameterSpace& space() {
  static const ParameterSpace s = parse_parameters("x \"--x \" r (0, 1)\n", "p.txt");
  return s;
}

std::vector<Kind> kinds() {
  return {
      {"scenario file", kMaxTextFileBytes, [](const std::string& p) { read_scenario(p); }},
      {"parameter file", kMaxTextFileBytes, [](const std::string& p) { read_parameters(p); }},
      {"forbidden file", kMaxTextFileBytes,
       [](const std::string& p) { read_forbidden(p, space()); }},
      {"configurations file", kMaxTextFileBytes,
       [](const std::string& p) { read_configurations(p, space()); }},
      {"list of instances", kMaxInstancesFileBytes,
       [](const std::string& p) {
         Scenario s;
         s.train_instances_dir = "";
         s.train_instances_file = p;
         train_instances(s);
       }},
  };
}

std::string message_of(const Kind& kind, const std::string& path) {
  try {
    kind.read(path);
  } catch (const RaceError& e) {
    return e.what();
  }
  return "";
}

TEST(InputFiles, OnlyRegularFilesOfBoundedSizeTable) {
  const std::string dir = test_dir().path();
  const std::string fifo = dir + "/fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string folder = dir + "/folder";
  fs::create_directory(folder);
  const std::string missing = dir + "/missing.txt";
  for (const Kind& kind : kinds()) {
    SCOPED_TRACE(kind.what);
    const std::string big = dir + "/big-" + std::to_string(kind.cap);
    std::ofstream(big).put('#');
    fs::resize_file(big, kind.cap + 1);  // sparse: refused by its size, never read
    const std::string mib = std::to_string(kind.cap >> 20);
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"/dev/zero", "/dev/zero: not a regular file (a character device), not a " + kind.what},
        {"/dev/urandom",
         "/dev/urandom: not a regular file (a character device), not a " + kind.what},
        {"/dev/full", "/dev/full: not a regular file (a character device), not a " + kind.what},
        {folder, folder + ": is a directory, not a " + kind.what},
        {fifo, fifo + ": not a regular file (a fifo), not a " + kind.what},
        {big, big + ": larger than " + mib + " MiB, the most a " + kind.what + " may be"},
        {missing, missing + ": cannot open the " + kind.what + " (no such file)"},
    };
    for (const auto& [path, expected] : cases) EXPECT_EQ(message_of(kind, path), expected);
  }
}

TEST(InputFiles, TheCapsOfDocsInputs) {
  EXPECT_EQ(kMaxTextFileBytes, std::size_t{4} << 20);
  EXPECT_EQ(kMaxInstancesFileBytes, std::size_t{16} << 20);
}

// A file just under the cap is read (the cap is not off by one).
TEST(InputFiles, AFileAtTheCapIsRead) {
  const std::string path = test_dir().file("instances.txt");
  {
    std::ofstream out(path);
    const std::string line = "mission.toml\n";
    for (std::size_t n = 0; n < kMaxTextFileBytes / line.size(); ++n) out << line;
  }
  EXPECT_EQ(read_text_file(path, "list of instances").size() % 13, 0u);
  EXPECT_THROW(read_text_file(path, "x", 100), RaceError);
}

}  // namespace
}  // namespace automode::race
