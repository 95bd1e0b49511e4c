// The Slurm templates of scripts/slurm (docs/mpi.md, "Slurm"), run against stand-in `sbatch`,
// `srun` and `scontrol` commands put first on PATH: there is no Slurm on the test machines.
// The stand-in sbatch starts the script at once as Slurm would (the array's tasks one after
// another, with Slurm's SLURM_ARRAY_* variables); srun runs its command under this build's
// mpirun on the loopback interface; scontrol records what it is asked.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/cli.hpp"
#include "tests/support/fake_automode.hpp"
#include "tests/support/text.hpp"

namespace automode::testing {
namespace {

namespace fs = std::filesystem;

const std::string kSource = AUTOMODE_SOURCE_DIR;

void write_program(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  fs::permissions(path, fs::perms::owner_all);
}

// bin/sbatch, bin/srun and bin/scontrol in `dir`; returns the PATH that puts them first.
std::string stand_ins(const std::string& dir) {
  fs::create_directories(dir + "/bin");
  write_program(dir + "/bin/sbatch", R"(#!/usr/bin/env bash
# Stand-in for Slurm's sbatch: runs the script here and now, as Slurm would start it.
array="" ntasks=1
while [[ $# -gt 0 && "$1" == -* ]]; do
  case "$1" in
    --array=*) array=${1#--array=} ;;
    --ntasks=*) ntasks=${1#--ntasks=} ;;
    --ntasks) ntasks=$2; shift ;;
  esac
  shift
done
script=$1; shift
export SLURM_JOB_ID=${FAKE_JOB_ID:-4242} SLURM_NTASKS=$ntasks SLURM_SUBMIT_DIR=$PWD
[[ -n "$array" ]] || exec bash "$script" "$@"
lo=${array%-*} hi=${array#*-}
export SLURM_ARRAY_JOB_ID=$SLURM_JOB_ID SLURM_ARRAY_TASK_MIN=$lo SLURM_ARRAY_TASK_MAX=$hi
export SLURM_ARRAY_TASK_COUNT=$((hi - lo + 1)) SLURM_ARRAY_TASK_STEP=1
status=0
for ((id = lo; id <= hi; id++)); do
  SLURM_ARRAY_TASK_ID=$id bash "$script" "$@" || status=1
done
exit $status
)");
#ifdef AUTOMODE_MPIEXEC
  // srun's own options (--kill-on-bad-exit=1) are dropped.
  write_program(dir + "/bin/srun", std::string("#!/usr/bin/env bash\n"
                                               "while [[ \"$1\" == --* ]]; do shift; done\nexec ") +
                                       AUTOMODE_MPIEXEC +
                                       " --oversubscribe -np \"$SLURM_NTASKS\" --mca pml ob1 "
                                       "--mca btl tcp,self --mca btl_tcp_if_include lo --mca "
                                       "oob_tcp_if_include lo \"$@\"\n");
#endif
  write_program(dir + "/bin/scontrol",
                "#!/usr/bin/env bash\necho \"$*\" >> '" + dir + "/scontrol.log'\n");
  return dir + "/bin:" + std::getenv("PATH");
}

// The designs the fake automode was asked for, "method task design", with how many times.
std::map<std::string, int> designs_run(const std::string& calls_log) {
  std::map<std::string, int> runs;
  for (const std::string& line : lines_of(read_all(calls_log))) {
    const std::vector<std::string> w = words(line);
    std::string method, task, seed;
    for (std::size_t k = 0; k + 1 < w.size(); ++k) {
      if (w[k] == "--seed") seed = w[k + 1];
      if (w[k] == "--scenario") {
        const std::string folder = fs::path(w[k + 1]).parent_path().filename();
        method = folder.substr(0, folder.find('-'));
        task = folder.substr(folder.find('-') + 1);
      }
      if (w[k] == "--mission" && w[0] == "evostick" && w[1] == "design") {
        method = "evostick";
        task = fs::path(w[k + 1]).stem();
      }
    }
    if (!method.empty() && (w[0] == "race" || (w[0] == "evostick" && w[1] == "design")))
      ++runs[method + " " + task + " " + seed];
  }
  return runs;
}

TEST(SlurmPaperArray, EveryDesignOfThePlanRunsInExactlyOneArrayTask) {
  for (const std::string array : {"0-3", "1-4"}) {
    SCOPED_TRACE(array);
    const TempDir tmp("slurm-array");
    RunOptions options;
    options.cwd = tmp.path();
    options.env = {{"PATH", stand_ins(tmp.path())},
                   {"AUTOMODE_HOME", kSource},
                   {"AUTOMODE_BIN", write_fake_automode(tmp.path())}};
    const CliResult r = run_program(tmp.path() + "/bin/sbatch",
                                    {"--array=" + array, kSource + "/scripts/slurm/paper.sbatch",
                                     "paper", "--quick", "--designs", "5"},
                                    options);
    ASSERT_EQ(r.status, 0) << r.err;
    for (int k = 1; k <= 4; ++k)
      EXPECT_NE(r.err.find(fmt::format("shard {}/4 of {}/paper", k, tmp.path())), std::string::npos)
          << r.err;
    const std::map<std::string, int> runs = designs_run(tmp.path() + "/calls.log");
    // 2 methods x 2 tasks x 5 designs, each once.
    EXPECT_EQ(runs.size(), 20u);
    for (const std::string method : {"vanilla", "evostick"})
      for (const std::string task : {"aggregation", "foraging"})
        for (int d = 1; d <= 5; ++d) {
          const std::string key = fmt::format("{} {} {}", method, task, d);
          const auto at = runs.find(key);
          EXPECT_TRUE(at != runs.end() && at->second == 1)
              << key << " ran " << (at == runs.end() ? 0 : at->second) << " times";
        }
    // One CSV for the whole folder: a header and its rows for all 20 designs.
    std::map<std::string, int> rows;
    for (const std::string& line : lines_of(read_all(tmp.path() + "/paper/results.csv")))
      if (line.rfind("method,", 0) != 0) ++rows[line.substr(0, line.find(",quick,"))];
    EXPECT_EQ(rows.size(), 4u);  // method,task pairs
    // The analysis job's command reads that folder (R is not needed to check it is found).
    const std::string analyze = read_all(kSource + "/scripts/slurm/analyze.sbatch");
    EXPECT_NE(analyze.find("scripts/analyze-paper\" --csv \"$dir/results.csv\""),
              std::string::npos);
  }
  // Not an array task: one line saying so.
  const TempDir tmp("slurm-not-array");
  RunOptions options;
  options.env = {{"PATH", stand_ins(tmp.path())}, {"AUTOMODE_HOME", kSource}};
  const CliResult r = run_program(tmp.path() + "/bin/sbatch",
                                  {kSource + "/scripts/slurm/paper.sbatch", "paper"}, options);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("not an array task"), std::string::npos) << r.err;
}

#ifdef AUTOMODE_TEST_HAVE_MPI

std::size_t experiment_lines(const std::string& path) {
  std::size_t n = 0;
  for (const std::string& line : lines_of(read_all(path)))
    n += line.find("\"type\":\"experiment\"") != std::string::npos;
  return n;
}

// A race under design.sbatch that the time limit's signal stops is requeued, and the requeued
// job resumes it to the output of a race that was never stopped.
TEST(SlurmDesign, TimeLimitRequeuesTheRaceAndTheRequeuedJobFinishesIt) {
  const TempDir tmp("slurm-design");
  const std::string path = stand_ins(tmp.path());
  const std::vector<std::string> race = {
      "--scenario",
      kSource + "/irace_scenarios/vanilla-aggregation/scenario.txt",
      "--mode",
      "irace",
      "--max-experiments",
      "300",
      "--seed",
      "4"};
  std::vector<std::string> whole_args = {"race"};
  whole_args.insert(whole_args.end(), race.begin(), race.end());
  whole_args.insert(whole_args.end(), {"--parallel", "2"});
  const CliResult whole = run_cli(whole_args);
  ASSERT_EQ(whole.status, 0) << whole.err;

  std::vector<std::string> job = {"--ntasks", "3", kSource + "/scripts/slurm/design.sbatch", "race",
                                  tmp.path() + "/run"};
  job.insert(job.end(), race.begin(), race.end());
  const std::vector<std::pair<std::string, std::string>> env = {
      {"PATH", path},
      {"AUTOMODE_BIN", AUTOMODE_BINARY},
      {"OMPI_ALLOW_RUN_AS_ROOT", "1"},
      {"OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1"}};
  // The first job, signalled (USR1, as --signal=B:USR1@300 would) once 60 experiments are in.
  const std::string err_path = tmp.file("job1.err");
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    if (chdir(tmp.path().c_str()) != 0) _exit(127);
    if (!std::freopen(err_path.c_str(), "w", stderr) || !std::freopen("/dev/null", "w", stdout))
      _exit(127);
    for (const auto& [name, value] : env) setenv(name.c_str(), value.c_str(), 1);
    exec_program(tmp.path() + "/bin/sbatch", job);
  }
  ASSERT_GT(pid, 0);
  const std::string journal = tmp.path() + "/run/journal.jsonl";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (experiment_lines(journal) < 60 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGUSR1);  // the stand-in sbatch is the batch script (exec)
  int wstatus = 0;
  waitpid(pid, &wstatus, 0);
  const std::string err = read_all(err_path);
  ASSERT_TRUE(WIFEXITED(wstatus)) << err;
  EXPECT_EQ(WEXITSTATUS(wstatus), 0) << err;
  EXPECT_NE(err.find("requeueing job 4242 to resume"), std::string::npos) << err;
  EXPECT_EQ(read_all(tmp.path() + "/scontrol.log"), "requeue 4242\n");
  const std::size_t journaled = experiment_lines(journal);
  EXPECT_GE(journaled, 60u);
  EXPECT_LT(journaled, 300u) << "the race finished before the signal";
  kill(-pid, SIGKILL);  // nothing of the first job may outlive it

  // The requeued job: the same command, now with --resume.
  RunOptions options;
  options.cwd = tmp.path();
  options.env = env;
  const CliResult second = run_program(tmp.path() + "/bin/sbatch", job, options);
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_NE(second.err.find("--resume " + journal), std::string::npos) << second.err;
  EXPECT_EQ(read_all(tmp.path() + "/run/race.txt"), whole.out);
  EXPECT_NE(read_all(tmp.path() + "/run/summary.json").find("\"experiments_per_rank\""),
            std::string::npos);
}

// An EvoStick design under design.sbatch: the genome threads give.
TEST(SlurmDesign, EvostickDesignGivesTheGenomeOfThreads) {
  const TempDir tmp("slurm-evostick");
  std::string mission = read_all(kSource + "/irace_scenarios/missions/aggregation.toml");
  mission.replace(mission.find("duration = 250.0"), 16, "duration = 25.0");
  std::ofstream(tmp.file("short.toml")) << mission;
  const std::vector<std::string> design = {
      "--mission", tmp.file("short.toml"), "--budget", "1100", "--seed", "2"};
  std::vector<std::string> threads = {"evostick",   "design", "--out", tmp.file("threads.txt"),
                                      "--parallel", "2"};
  threads.insert(threads.end(), design.begin(), design.end());
  ASSERT_EQ(run_cli(threads).status, 0);
  std::vector<std::string> job = {"--ntasks=3", kSource + "/scripts/slurm/design.sbatch",
                                  "evostick", tmp.path() + "/run"};
  job.insert(job.end(), design.begin(), design.end());
  RunOptions options;
  options.cwd = tmp.path();
  options.env = {{"PATH", stand_ins(tmp.path())},
                 {"AUTOMODE_BIN", AUTOMODE_BINARY},
                 {"OMPI_ALLOW_RUN_AS_ROOT", "1"},
                 {"OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1"}};
  const CliResult r = run_program(tmp.path() + "/bin/sbatch", job, options);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_all(tmp.path() + "/run/genome.txt"), read_all(tmp.file("threads.txt")));
  EXPECT_EQ(lines_of(read_all(tmp.path() + "/run/log.jsonl")).size(), 2u);  // 1 generation
}

#endif

}  // namespace
}  // namespace automode::testing
