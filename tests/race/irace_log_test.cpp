// race/irace_log read back: an irace log we write reads back to the same parameter space (the
// same R parameters list, byte for byte), configurations, instances and scenario options; and
// R irace 3.5's own log (tests/data/race/irace-log/r-irace.Rdata) reads too.
#include "race/irace_log.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "race/error.hpp"
#include "race/r_data.hpp"

namespace automode::race {
namespace {

const char* const kParameters = R"(algo "--algo " c ("fast", "slow")
lvl "--lvl=" o (low, mid, high)
n "-n " i (1, 10)
eps "--eps " r,log (0.001, 1) | algo == "fast"
k "-k " i (0, "n - 1") | algo %in% c("slow") & n > 2
fix "--fix " c (only)
neg "--neg " r (-5.5, 5)
dep "--dep " i (-3, "n")
)";

std::string temp_file(const std::string& name) {
  const char* tmp = std::getenv("TMPDIR");
  return std::string(tmp != nullptr && *tmp != 0 ? tmp : "/tmp") + "/automode-" +
         std::to_string(::getpid()) + "-" + name;
}

Configuration configuration(const ParameterSpace& space, const std::vector<std::string>& values) {
  Configuration c = space.empty_configuration();
  for (std::size_t p = 0; p < space.size(); ++p) {
    if (values[p] == "NA") continue;
    c[p].na = false;
    if (space[p].is_numeric())
      c[p].number = std::stod(values[p]);
    else
      c[p].string = values[p];
  }
  return c;
}

TEST(IraceLog, ReadsBackWhatItWrites) {
  const ParameterSpace space = parse_parameters(kParameters, "parameters.txt", 4);
  Scenario scenario = parse_scenario(
      "maxExperiments = 300\nfirstTest = 4\ntestType = \"t-test\"\ndeterministic = 1\n"
      "targetRunner = \"/bin/true\"\ndigits = 3\nparallel = 2\n",
      "/tmp/scenario.txt");
  const std::vector<std::string> instances = {"a", "b c", "d"};
  IteratedRaceResult result;
  result.configurations = {
      {1, 0, configuration(space, {"fast", "mid", "3", "0.05", "NA", "only", "-1.25", "-2"})},
      {2, 1, configuration(space, {"slow", "low", "7", "NA", "4", "only", "4", "7"})}};
  IterationRecord it;
  it.elites = {2, 1};
  result.iterations = {it};
  const IraceLogInput input{&scenario, &space, &instances, 7, &result, 1.5};
  const std::string path = temp_file("irace-log-test.Rdata");
  std::ofstream(path, std::ios::binary) << irace_log_file(input);
  const IraceLog log = read_irace_log(path);
  std::remove(path.c_str());
  EXPECT_EQ(rdata::serialize(irace_parameters(log.space)),
            rdata::serialize(irace_parameters(space)));
  ASSERT_EQ(log.configurations.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(log.configurations[k].id, result.configurations[k].id);
    EXPECT_EQ(log.configurations[k].parent, result.configurations[k].parent);
    EXPECT_EQ(log.space.command_line(log.configurations[k].configuration),
              space.command_line(result.configurations[k].configuration));
  }
  EXPECT_EQ(log.instances, instances);
  EXPECT_EQ(log.iteration_elites, std::vector<int>{2});
  EXPECT_EQ(log.scenario.max_experiments, 300);
  EXPECT_EQ(log.scenario.first_test, 4);
  EXPECT_EQ(log.scenario.test_type, "t-test");
  EXPECT_TRUE(log.scenario.deterministic);
  EXPECT_EQ(log.scenario.digits, 3);
  EXPECT_EQ(log.scenario.parallel, 2);
  EXPECT_EQ(log.scenario.target_runner, "/bin/true");
  EXPECT_EQ(log.scenario.scenario_file, "/tmp/scenario.txt");
  EXPECT_EQ(log.scenario.log_file, "");
  EXPECT_EQ(log.scenario.seed, 7);  // the seed the run used
}

// R irace 3.5's log of the toy scenario of tests/data/race/irace-log (make.R): its parameters
// rebuild the space R read from parameters.txt, and its configurations and options read.
TEST(IraceLog, ReadsTheLogRIraceWrote) {
  const std::string data = std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/irace-log";
  const IraceLog log = read_irace_log(data + "/r-irace.Rdata");
  const ParameterSpace space = read_parameters(data + "/parameters.txt", 4);
  EXPECT_EQ(rdata::serialize(irace_parameters(log.space)),
            rdata::serialize(irace_parameters(space)));
  EXPECT_EQ(log.instances.size(), 5u);
  EXPECT_EQ(log.scenario.max_experiments, 200);
  EXPECT_EQ(log.scenario.first_test, 5);
  EXPECT_EQ(log.scenario.test_type, "F-test");
  ASSERT_FALSE(log.configurations.empty());
  for (std::size_t k = 0; k < log.configurations.size(); ++k)
    EXPECT_EQ(log.configurations[k].id, static_cast<int>(k) + 1);
  EXPECT_FALSE(log.iteration_elites.empty());
}

TEST(IraceLog, WhatIsNotAnIraceLogIsAnError) {
  const std::string path = temp_file("not-a-log.Rdata");
  std::ofstream(path, std::ios::binary) << rdata::rdata_file({{"x", rdata::integers({1})}});
  try {
    read_irace_log(path);
    ADD_FAILURE() << "no error";
  } catch (const RaceError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": holds no iraceResults list (not an irace log)");
  }
  std::ofstream(path, std::ios::binary)
      << rdata::rdata_file({{"iraceResults", rdata::named_list({{"scenario", rdata::null()}})}});
  try {
    read_irace_log(path);
    ADD_FAILURE() << "no error";
  } catch (const RaceError& e) {
    EXPECT_NE(std::string(e.what()).find("instances"), std::string::npos) << e.what();
  }
  std::ofstream(path, std::ios::binary) << "garbage";
  EXPECT_THROW(read_irace_log(path), RaceError);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace automode::race
