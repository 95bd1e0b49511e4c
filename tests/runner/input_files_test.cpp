// Every file automode reads is a regular file of bounded size (docs/inputs.md), end to end
// through the `automode` binary: scenario files and the files they name, genome files.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "tests/support/cli.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/temp_dir.hpp"

namespace automode::runner {
namespace {

using testing::run_cli;

const std::string kSynthetic = std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/synthetic";

struct Case {
  std::string name;
  std::string error;  // part of the one line on stderr
};

// A scenario like the synthetic one with `key` set to `path`.
std::string scenario_with(const std::string& dir, const std::string& key, const std::string& path) {
  std::string parameters = kSynthetic + "/parameters.txt",
              instances = kSynthetic + "/instances.txt";
  std::string extra;
  if (key == "parameterFile") parameters = path;
  if (key == "trainInstancesFile") instances = path;
  if (key == "forbiddenFile" || key == "configurationsFile") extra = key + " = \"" + path + "\"\n";
  const std::string scenario =
      dir + "/scenario-" + std::to_string(std::hash<std::string>{}(key + path)) + ".txt";
  std::ofstream(scenario) << "parameterFile = \"" << parameters << "\"\n"
                          << "trainInstancesDir = \"\"\n"
                          << "trainInstancesFile = \"" << instances << "\"\n"
                          << "targetRunner = \"" << kSynthetic << "/target-runner\"\n"
                          << "maxExperiments = 200\n"
                          << extra;
  return scenario;
}

TEST(InputFilesCli, RaceScenarioTable) {
  const std::string dir = testing::test_dir().path();
  const std::string fifo = dir + "/fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string big = dir + "/big.txt";
  std::ofstream(big).put('#');
  std::filesystem::resize_file(big, (std::size_t{4} << 20) + 1);
  const std::vector<Case> cases = {
      {"/dev/zero", "/dev/zero: not a regular file (a character device), not a scenario file"},
      {"/dev/urandom",
       "/dev/urandom: not a regular file (a character device), not a scenario file"},
      {dir, dir + ": is a directory, not a scenario file"},
      {fifo, fifo + ": not a regular file (a fifo), not a scenario file"},
      {big, big + ": larger than 4 MiB, the most a scenario file may be"},
      {dir + "/missing.txt", dir + "/missing.txt: cannot open the scenario file (no such file)"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    EXPECT_TRUE(testing::is_one_line_error(run_cli({"race", "--scenario", c.name}), c.error));
  }
}

// The files a scenario names get the same checks, each named with its kind.
TEST(InputFilesCli, FilesTheScenarioNamesTable) {
  const std::string dir = testing::test_dir().path();
  const std::string fifo = dir + "/fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string big = dir + "/big.txt";
  std::ofstream(big).put('#');
  std::filesystem::resize_file(big, (std::size_t{16} << 20) + 1);
  struct FileCase {
    std::string key, path, error;
  };
  const std::vector<FileCase> cases = {
      {"parameterFile", "/dev/urandom",
       "/dev/urandom: not a regular file (a character device), not a parameter file"},
      {"parameterFile", "/dev/zero",
       "/dev/zero: not a regular file (a character device), not a parameter file"},
      {"parameterFile", dir, dir + ": is a directory, not a parameter file"},
      {"parameterFile", fifo, fifo + ": not a regular file (a fifo), not a parameter file"},
      {"parameterFile", big, big + ": larger than 4 MiB, the most a parameter file may be"},
      {"trainInstancesFile", "/dev/zero",
       "/dev/zero: not a regular file (a character device), not a list of instances"},
      {"trainInstancesFile", big,
       big + ": larger than 16 MiB, the most a list of instances may be"},
      {"trainInstancesFile", fifo, fifo + ": not a regular file (a fifo), not a list of instances"},
      {"forbiddenFile", "/dev/urandom",
       "/dev/urandom: not a regular file (a character device), not a forbidden file"},
      {"forbiddenFile", dir, dir + ": is a directory, not a forbidden file"},
      {"configurationsFile", "/dev/zero",
       "/dev/zero: not a regular file (a character device), not a configurations file"},
      {"configurationsFile", dir + "/missing.txt",
       dir + "/missing.txt: cannot open the configurations file (no such file)"},
  };
  for (const FileCase& c : cases) {
    SCOPED_TRACE(c.key + " = " + c.path);
    const std::string scenario = scenario_with(dir, c.key, c.path);
    EXPECT_TRUE(testing::is_one_line_error(run_cli({"race", "--scenario", scenario}), c.error));
  }
}

TEST(InputFilesCli, EvostickGenomeTable) {
  const std::string dir = testing::test_dir().path();
  const std::string fifo = dir + "/fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string big = dir + "/big.txt";
  std::ofstream(big).put('0');
  std::filesystem::resize_file(big, (std::size_t{4} << 20) + 1);
  const std::vector<Case> cases = {
      {"/dev/zero", "/dev/zero: not a regular file (a character device), not a genome file"},
      {"/dev/urandom", "/dev/urandom: not a regular file (a character device), not a genome file"},
      {dir, dir + ": is a directory, not a genome file"},
      {fifo, fifo + ": not a regular file (a fifo), not a genome file"},
      {big, big + ": larger than 4 MiB, the most a genome file may be"},
      {dir + "/missing.txt", dir + "/missing.txt: cannot read genome file (no such file)"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    EXPECT_TRUE(testing::is_one_line_error(
        run_cli({"evostick", "run", "--mission", testing::mission_path("aggregation"), "--genome",
                 c.name, "--seed", "1"}),
        c.error));
  }
}

}  // namespace
}  // namespace automode::runner
