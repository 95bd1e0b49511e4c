// `cmake --install` (docs/mpi.md, "Installing"): the binary and its data in a prefix, where the
// installed binary finds the data without the source tree (base::data_dir()).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/cli.hpp"

namespace automode::testing {
namespace {

namespace fs = std::filesystem;

TEST(Install, TheInstalledBinaryReadsTheInstalledData) {
  const TempDir prefix("install");
  const CliResult install =
      run_program(AUTOMODE_CMAKE, {"--install", AUTOMODE_BUILD_DIR, "--prefix", prefix.path()});
  ASSERT_EQ(install.status, 0) << install.out << install.err;
  const std::string bin = prefix.path() + "/bin/automode";
  const std::string data = prefix.path() + "/share/automode";
  for (const std::string file :
       {"sim/models/reference.toml", "sim/models/pseudo-reality/pr1-noise.toml",
        "irace_scenarios/missions/aggregation.toml",
        "irace_scenarios/vanilla-aggregation/scenario.txt",
        "irace_scenarios/vanilla-aggregation/target-runner", "grammar/vanilla.txt",
        "evostick/evostick.txt", "scripts/reproduce-paper", "scripts/slurm/design.sbatch",
        "scripts/slurm/paper.sbatch"})
    EXPECT_TRUE(fs::exists(data + "/" + file)) << file;
  EXPECT_TRUE(fs::is_symlink(data + "/irace_scenarios/vanilla-aggregation/target-runner-time"));

  // A race's check from the installed scenario (its relative paths lead into the prefix).
  const CliResult check =
      run_program(bin, {"race", "--scenario",
                        data + "/irace_scenarios/vanilla-aggregation/scenario.txt", "--check"});
  ASSERT_EQ(check.status, 0) << check.err;
  EXPECT_NE(check.out.find("# Check successful."), std::string::npos) << check.out;

  // The reference model comes from the prefix: a broken copy there breaks the installed
  // binary's runs, and only its.
  const std::vector<std::string> run = {
      "run",       "--mission", data + "/irace_scenarios/missions/aggregation.toml",
      "--seed",    "1",         "--fsm-config",
      "--nstates", "1",         "--s0",
      "0",         "--rwm0",    "50"};
  ASSERT_EQ(run_program(bin, run).status, 0);
  std::ofstream(data + "/sim/models/reference.toml", std::ios::app) << "no_such_key = 1\n";
  const CliResult broken = run_program(bin, run);
  EXPECT_EQ(broken.status, 1);
  EXPECT_NE(broken.err.find(data + "/sim/models/reference.toml"), std::string::npos) << broken.err;
  EXPECT_EQ(run_program(AUTOMODE_BINARY, run).status, 0);
  // AUTOMODE_DATA_DIR wins over both.
  RunOptions options;
  options.env = {{"AUTOMODE_DATA_DIR", AUTOMODE_SOURCE_DIR}};
  EXPECT_EQ(run_program(bin, run, options).status, 0);
}

}  // namespace
}  // namespace automode::testing
