// The real R irace (3.5) runs the shipped vanilla-aggregation scenario unchanged through its
// target-runner wrapper, and its best PFSM beats exploration alone on 20 seeds.
// If irace is missing the test fails (with CI=true always); AUTOMODE_SKIP_R=1 skips it
// explicitly on a machine without R. Install R with `scripts/setup --with-r`.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/cli.hpp"

namespace automode::testing {
namespace {

const char* const kIrace = "/usr/lib/R/site-library/irace/bin/irace";

bool env_is(const char* name, const char* value) {
  const char* v = std::getenv(name);
  return v != nullptr && std::string(v) == value;
}

// Runs `program args...` in `cwd` with AUTOMODE_BIN set; stdout and stderr together.
CliResult run_program(const std::string& program, const std::vector<std::string>& args,
                      const std::string& cwd) {
  const std::string out_path = "/tmp/automode-r-irace-" + std::to_string(getpid()) + ".out";
  const pid_t pid = fork();
  if (pid == 0) {
    if (!std::freopen(out_path.c_str(), "w", stdout)) _exit(127);
    if (dup2(fileno(stdout), fileno(stderr)) < 0) _exit(127);
    if (chdir(cwd.c_str()) != 0) _exit(127);
    setenv("AUTOMODE_BIN", AUTOMODE_BINARY, 1);
    std::vector<std::string> copy = args;
    std::string bin = program;
    std::vector<char*> argv = {bin.data()};
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  int wstatus = 0;
  waitpid(pid, &wstatus, 0);
  CliResult r;
  r.status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1;
  r.out = read_all(out_path);
  std::remove(out_path.c_str());
  return r;
}

// Mean of the "Score X" lines of `automode run --runs 20` from seed 1.
double mean_score(const std::vector<std::string>& pfsm) {
  std::vector<std::string> run = {"run", "--mission",
                                  std::string(AUTOMODE_SOURCE_DIR) +
                                      "/irace_scenarios/missions/aggregation.toml",
                                  "--seed", "1", "--runs", "20", "--fsm-config"};
  run.insert(run.end(), pfsm.begin(), pfsm.end());
  const CliResult r = run_cli(run);
  EXPECT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  double sum = 0;
  int n = 0;
  for (std::string word; lines >> word;) {
    if (word != "Score") continue;
    double v = 0;
    lines >> v;
    sum += v;
    ++n;
  }
  EXPECT_EQ(n, 20) << r.out;
  return n == 0 ? 0.0 : sum / n;
}

TEST(RIrace, VanillaAggregationBestBeatsExplorationAlone) {
  if (access(kIrace, X_OK) != 0) {
    if (env_is("CI", "true"))
      FAIL() << "R irace not found at " << kIrace
             << " (CI=true): install it with scripts/setup --with-r";
    if (env_is("AUTOMODE_SKIP_R", "1")) GTEST_SKIP() << "AUTOMODE_SKIP_R=1: R irace not run";
    FAIL() << "R irace not found at " << kIrace
           << ": install it with scripts/setup --with-r, or set AUTOMODE_SKIP_R=1 to skip";
  }
  char exec_template[] = "/tmp/automode-r-irace-XXXXXX";
  ASSERT_NE(mkdtemp(exec_template), nullptr);
  const std::string exec_dir = exec_template;
  const std::string scenario =
      std::string(AUTOMODE_SOURCE_DIR) + "/irace_scenarios/vanilla-aggregation/scenario.txt";
  const CliResult r = run_program(kIrace,
                                  {"--scenario", scenario, "--max-experiments", "200", "--seed",
                                   "1", "--parallel", "2", "--exec-dir", exec_dir},
                                  exec_dir);
  std::remove((exec_dir + "/irace.Rdata").c_str());
  rmdir(exec_dir.c_str());
  ASSERT_EQ(r.status, 0) << r.out;
  const std::size_t header = r.out.find("# Best configurations as commandlines");
  ASSERT_NE(header, std::string::npos) << r.out;
  std::istringstream lines(r.out.substr(header));
  std::string line;
  std::getline(lines, line);
  ASSERT_TRUE(std::getline(lines, line)) << r.out;
  std::vector<std::string> pfsm = words(line);
  ASSERT_GT(pfsm.size(), 2u) << line;
  pfsm.erase(pfsm.begin());  // the configuration ID
  ASSERT_EQ(pfsm.front(), "--nstates") << line;

  const double best = mean_score(pfsm);
  const double exploration = mean_score({"--nstates", "1", "--s0", "0", "--rwm0", "50"});
  EXPECT_GT(best, exploration) << "irace's best: " << line;
}

}  // namespace
}  // namespace automode::testing
