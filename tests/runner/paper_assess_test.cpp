// Issue 19's protocol pieces (docs/paper-protocol.md): the commit in `automode --version`, the
// fingerprint every reproduce-paper row carries and the refusal to mix fingerprints, the K
// assessment runs per design and model (--assess-runs, resumable), unfinished designs resumed
// from their journal or checkpoint, analyze-paper's two views against an independent R script,
// and the budget trend. Scripts run with a fake automode (a small bash script) where no real
// simulation is needed. The analyze-paper tests need R: they
// fail if Rscript is missing (always with CI=true); AUTOMODE_SKIP_R=1 skips them explicitly.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/cli.hpp"
#include "tests/support/fake_automode.hpp"
#include "tests/support/text.hpp"

namespace automode::testing {
namespace {

namespace fs = std::filesystem;

const char* const kRscript = "/usr/bin/Rscript";
const std::string kSource = AUTOMODE_SOURCE_DIR;
const std::string kReproduce = kSource + "/scripts/reproduce-paper";
const std::string kAnalyze = kSource + "/scripts/analyze-paper";
const std::string kHeader =
    "method,task,arm,budget,design,design_seed,model,seed,score,design_seconds,controller,run,"
    "fingerprint";

// A shell command's result (for git and cmake, which run_program needs by full path).
CliResult sh(const std::string& command) { return run_program("/bin/sh", {"-c", command}); }

// scripts/reproduce-paper's assessment seed of run r of design d on model m.
std::uint64_t assessment_seed(std::uint64_t d, std::uint64_t m, std::uint64_t r) {
  return 2147483648ull + (7919 * d + 104729 * m) % 2000000000ull + (r - 1);
}

// The calls of the fake that start with `command` ("race", "run", "evostick design", ...).
std::vector<std::string> calls(const std::string& dir, const std::string& command) {
  std::vector<std::string> found;
  for (const auto& line : lines_of(read_all(dir + "/calls.log")))
    if (line.rfind(command + " ", 0) == 0) found.push_back(line);
  return found;
}

std::string value_after(const std::string& call, const std::string& option) {
  const auto w = words(call);
  const auto it = std::find(w.begin(), w.end(), option);
  return it == w.end() || it + 1 == w.end() ? "" : *(it + 1);
}

bool has_word(const std::string& call, const std::string& word) {
  const auto w = words(call);
  return std::find(w.begin(), w.end(), word) != w.end();
}

// ---------------------------------------------------------------------------------------
// The commit in --version.

// `automode --version` names a commit of this repository that HEAD contains (the tree may
// have moved on since the build), with -dirty when the built folders had changes.
TEST(AutomodeVersion, NamesTheCommitItWasBuiltFrom) {
  const CliResult r = run_program(AUTOMODE_BINARY, {"--version"});
  ASSERT_EQ(r.status, 0) << r.err;
  std::smatch m;
  const std::regex line("automode 0\\.1\\.0 \\(commit ([0-9a-f]{40})(-dirty)?\\)\n");
  ASSERT_TRUE(std::regex_match(r.out, m, line)) << r.out;
  if (!fs::exists(kSource + "/.git")) GTEST_SKIP() << "no .git in " << kSource;
  const CliResult ancestor =
      sh("git -C '" + kSource + "' merge-base --is-ancestor " + m[1].str() + " HEAD");
  EXPECT_EQ(ancestor.status, 0) << m[1] << " is not a commit of HEAD's history: " << ancestor.err;
}

// runner/version_stamp.cmake on a repository of its own: the commit, -dirty exactly when a
// file of the built folders differs from it or is new there (a change elsewhere does not
// count), "unknown" without .git; the output is rewritten only when its text changes.
TEST(AutomodeVersion, StampFollowsTheCommitAndTheDirtyState) {
  const TempDir tmp("version-stamp");
  const std::string repo = tmp.file("src");
  const std::string out = tmp.file("version_commit.cpp");
  fs::create_directories(repo + "/sim");
  fs::create_directories(repo + "/docs");
  std::ofstream(repo + "/sim/a.cpp") << "int a;\n";
  std::ofstream(repo + "/docs/a.md") << "a\n";
  const std::string git = "git -C '" + repo + "' -c user.name=t -c user.email=t@example.org ";
  ASSERT_EQ(sh(git + "init -q && " + git + "add -A && " + git + "commit -q -m one").status, 0);
  const std::string head = lines_of(sh(git + "rev-parse HEAD").out).at(0);
  const std::string stamp = "cmake -DSOURCE_DIR='" + repo + "' -DOUTPUT='" + out +
                            "' '-DFOLDERS=sim;runner;CMakeLists.txt' -P '" + kSource +
                            "/runner/version_stamp.cmake'";
  const auto commit_in = [&]() {
    const CliResult r = sh(stamp);
    EXPECT_EQ(r.status, 0) << r.err;
    std::smatch m;
    const std::string text = read_all(out);
    std::regex_search(text, m, std::regex("return \"([^\"]*)\";"));
    return m.size() > 1 ? m[1].str() : "<" + text + ">";
  };
  struct Case {
    std::string change;  // a shell command run in the repository before the stamp
    std::string commit;  // what the stamp must say
  };
  const std::vector<Case> cases = {
      {"true", head},
      {"echo '// edit' >> sim/a.cpp", head + "-dirty"},
      {"git checkout -q -- sim/a.cpp && echo edit >> docs/a.md", head},
      {"touch sim/new.cpp", head + "-dirty"},
      {"rm sim/new.cpp && mkdir -p runner && echo x > runner/b.cpp", head + "-dirty"},
      {"rm -r runner && git add -A && git -c user.name=t -c user.email=t@example.org commit -q -m two",
       ""},  // a new commit without any reconfigure: the new HEAD
      {"mv .git .git-away", "unknown"},
  };
  for (const Case& c : cases) {
    ASSERT_EQ(sh("cd '" + repo + "' && " + c.change).status, 0) << c.change;
    const std::string want =
        c.commit.empty() ? lines_of(sh(git + "rev-parse HEAD").out).at(0) : c.commit;
    EXPECT_EQ(commit_in(), want) << c.change;
  }
  // Nothing changed: the file is not rewritten (so nothing recompiles).
  struct stat before {}, after {};
  ASSERT_EQ(::stat(out.c_str(), &before), 0);
  ::sleep(1);
  EXPECT_EQ(commit_in(), "unknown");
  ASSERT_EQ(::stat(out.c_str(), &after), 0);
  EXPECT_EQ(before.st_mtim.tv_sec, after.st_mtim.tv_sec);
  EXPECT_EQ(before.st_mtim.tv_nsec, after.st_mtim.tv_nsec);
}

// ---------------------------------------------------------------------------------------
// reproduce-paper: seeds, --assess-runs, fingerprints.

// Run r of design d on model m has the seed of run 1 + r - 1: for d <= 99, m <= 20 and
// K <= 791 all are distinct and in [2^31, 2^32), above every seed a design draws. At K = 792
// (and so at the 1000 first planned) runs collide: design 1 on model 4 is 791 seeds below
// design 54 on the reference, so --assess-runs stops at 791.
TEST(ReproducePaperAssess, AssessmentSeedsAreDistinctAndFresh) {
  const auto all_seeds = [](std::uint64_t k) {
    std::vector<std::uint64_t> seeds;
    seeds.reserve(99 * 21 * k);
    for (std::uint64_t d = 1; d <= 99; ++d)
      for (std::uint64_t m = 0; m <= 20; ++m)
        for (std::uint64_t r = 1; r <= k; ++r) seeds.push_back(assessment_seed(d, m, r));
    std::sort(seeds.begin(), seeds.end());
    return seeds;
  };
  const auto seeds = all_seeds(791);
  EXPECT_GE(seeds.front(), 2147483648ull);
  EXPECT_LT(seeds.back(), 4294967296ull);
  EXPECT_EQ(std::adjacent_find(seeds.begin(), seeds.end()), seeds.end());
  const auto more = all_seeds(792);
  EXPECT_NE(std::adjacent_find(more.begin(), more.end()), more.end());
  EXPECT_EQ(assessment_seed(1, 4, 792), assessment_seed(54, 0, 1));
}

TEST(ReproducePaperAssess, BadAssessRunsIsOneLineAndStatusOne) {
  for (const std::string bad : {"0", "792", "1000", "-1", "01", "1.5", "three", "", "99999"}) {
    const CliResult r = run_program(kReproduce, {"--assess-runs", bad, "--list"});
    EXPECT_EQ(r.status, 1) << bad;
    EXPECT_EQ(r.err, "reproduce-paper: --assess-runs must be an integer in [1, 791], not '" + bad + "'\n");
  }
  EXPECT_EQ(run_program(kReproduce, {"--assess-runs", "791", "--designs", "1", "--list"}).status, 0);
  const CliResult r = run_program(kReproduce, {"--assess-runs"});
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "reproduce-paper: option --assess-runs needs a value\n");
}

// --assess-runs 3 on one quick design per method: 3 rows per design and model on seeds S..S+2,
// the same for both methods, one `run --runs 3` call per design and model; a rerun adds
// nothing; --assess-runs 4 adds run 4 only, without redesigning.
TEST(ReproducePaperAssess, AssessRunsAreKeptAndResumed) {
  const TempDir tmp("paper-assess");
  const std::string fake = write_fake_automode(tmp.path());
  const std::string out = tmp.file("out");
  const std::vector<std::string> base = {"--quick", "--designs", "1", "--tasks", "aggregation",
                                         "--bin", fake, "--out", out, "--jobs", "1"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  CliResult r = run_program(kReproduce, with({"--assess-runs", "3"}));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv3 = read_all(out + "/results.csv");
  const auto lines = lines_of(csv3);
  ASSERT_EQ(lines.size(), 1u + 2 * 2 * 3) << csv3;
  EXPECT_EQ(lines[0], kHeader);
  const auto record = lines_of(read_all(out + "/fingerprint.txt"));
  ASSERT_GE(record.size(), 3u);
  EXPECT_EQ(record[1], "version automode 0.1.0 (commit 0000000000000000000000000000000000000000)");
  ASSERT_TRUE(std::regex_match(record[0], std::regex("fingerprint [0-9a-f]{16}"))) << record[0];
  const std::string fingerprint = record[0].substr(12);
  EXPECT_EQ(record[2].rfind("file sim/models/reference.toml ", 0), 0u) << record[2];
  std::map<std::string, std::set<std::string>> seeds_by_method;  // "model run seed" per method
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = csv_fields(lines[i]);
    ASSERT_EQ(f.size(), 13u) << lines[i];
    const int model = f[6] == "reference" ? 0 : 1;
    const int run = std::stoi(f[11]);
    EXPECT_EQ(f[6], model == 0 ? "reference" : "pr3-biases");
    EXPECT_EQ(std::stoull(f[7]), assessment_seed(1, model, run)) << lines[i];
    const std::uint64_t seed = std::stoull(f[7]);
    EXPECT_EQ(f[8], "0." + std::to_string(seed % (f[0] == "evostick" ? 97 : 89))) << lines[i];
    EXPECT_EQ(f[12], fingerprint);
    seeds_by_method[f[0]].insert(f[6] + " " + f[11] + " " + f[7]);
  }
  ASSERT_EQ(seeds_by_method.size(), 2u);
  EXPECT_EQ(seeds_by_method["vanilla"].size(), 6u);
  EXPECT_EQ(seeds_by_method["vanilla"], seeds_by_method["evostick"]);
  const auto runs = calls(tmp.path(), "run");
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(value_after(runs[0], "--runs"), "3");
  EXPECT_EQ(value_after(runs[0], "--seed"), std::to_string(assessment_seed(1, 0, 1)));
  EXPECT_EQ(calls(tmp.path(), "evostick run").size(), 2u);

  // A rerun adds nothing and calls nothing but --version.
  std::filesystem::remove(tmp.path() + "/calls.log");
  r = run_program(kReproduce, with({"--assess-runs", "3"}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("2 already done"), std::string::npos) << r.err;
  EXPECT_EQ(read_all(out + "/results.csv"), csv3);
  EXPECT_EQ(lines_of(read_all(tmp.path() + "/calls.log")), std::vector<std::string>{"--version"});

  // --list: designed with 3 runs is "to assess" for 4, "done" for 3.
  r = run_program(kReproduce, {"--quick", "--designs", "1", "--tasks", "aggregation", "--out", out,
                               "--list", "--assess-runs", "4"});
  EXPECT_EQ(r.out, "vanilla-aggregation-quick-d01 to assess\nevostick-aggregation-quick-d01 to assess\n");
  r = run_program(kReproduce, {"--quick", "--designs", "2", "--tasks", "aggregation", "--out", out,
                               "--list", "--assess-runs", "3"});
  EXPECT_EQ(r.out, "vanilla-aggregation-quick-d01 done\nevostick-aggregation-quick-d01 done\n"
                   "vanilla-aggregation-quick-d02 to do\nevostick-aggregation-quick-d02 to do\n");

  // --assess-runs 4: exactly one more run per design and model, no new race or evolution.
  std::filesystem::remove(tmp.path() + "/calls.log");
  r = run_program(kReproduce, with({"--assess-runs", "4"}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("vanilla-aggregation-quick-d01: assessment runs 4..4 added"), std::string::npos) << r.err;
  EXPECT_TRUE(calls(tmp.path(), "race").empty());
  EXPECT_TRUE(calls(tmp.path(), "evostick design").empty());
  const auto more = calls(tmp.path(), "run");
  ASSERT_EQ(more.size(), 2u);
  EXPECT_EQ(value_after(more[0], "--runs"), "1");
  EXPECT_EQ(value_after(more[0], "--seed"), std::to_string(assessment_seed(1, 0, 4)));
  EXPECT_EQ(value_after(more[1], "--seed"), std::to_string(assessment_seed(1, 1, 4)));
  const auto lines4 = lines_of(read_all(out + "/results.csv"));
  ASSERT_EQ(lines4.size(), 1u + 2 * 2 * 4);
  std::set<std::string> old_rows(lines.begin(), lines.end()), new_rows(lines4.begin(), lines4.end());
  std::vector<std::string> added;
  std::set_difference(new_rows.begin(), new_rows.end(), old_rows.begin(), old_rows.end(),
                      std::back_inserter(added));
  ASSERT_EQ(added.size(), 4u);  // every old row kept, one new run per design and model
  for (const auto& a : added) EXPECT_EQ(csv_fields(a)[11], "4") << a;
  // Each design's rows stay grouped by model, runs in order.
  const auto design = lines_of(read_all(out + "/designs/vanilla-aggregation-quick-d01/rows.csv"));
  ASSERT_EQ(design.size(), 8u);
  for (std::size_t i = 0; i < design.size(); ++i) {
    EXPECT_EQ(csv_fields(design[i])[6], i < 4 ? "reference" : "pr3-biases");
    EXPECT_EQ(csv_fields(design[i])[11], std::to_string(i % 4 + 1));
  }
}

// A stopped run's unfinished designs continue: a race from its journal (--resume), an
// evolution from its checkpoint (--resume), each announced on stderr, design_seconds adding
// the earlier attempt's time; a design whose assessment failed is only assessed again; an
// unfinished folder of another run, or with no journal, starts over; a design another run
// holds the lock of is skipped; a finished design keeps none of these files. The fake stops as an
// interrupted race or evolution does when FAKE_STOP is set, and fails its assessment runs when
// FAKE_FAIL_RUN is (docs/paper-protocol.md, Resuming).
TEST(ReproducePaperAssess, UnfinishedDesignsContinueFromTheirJournalOrCheckpoint) {
  const TempDir tmp("paper-resume");
  const std::string fake = write_fake_automode(tmp.path());
  const std::string out = tmp.file("out");
  const auto args = [&](int designs) {
    return std::vector<std::string>{"--quick",
                                    "--designs",
                                    std::to_string(designs),
                                    "--tasks",
                                    "aggregation",
                                    "--bin",
                                    fake,
                                    "--out",
                                    out,
                                    "--jobs",
                                    "1"};
  };
  const auto partial = [&](const std::string& method, int d) {
    return out + "/designs/" + method + "-aggregation-quick-d0" + std::to_string(d) + ".partial";
  };
  RunOptions stop;
  stop.env = {{"FAKE_STOP", "1"}};
  CliResult r = run_program(kReproduce, args(1), stop);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("reproduce-paper: vanilla-aggregation-quick-d01: the race was stopped (exit "
                       "130); a rerun continues it\n"),
            std::string::npos)
      << r.err;
  const std::string journal = partial("vanilla", 1) + "/journal.jsonl";
  const std::string checkpoint = partial("evostick", 1) + "/genome.txt.checkpoint.json";
  EXPECT_EQ(read_all(journal), "{\"experiment\": 1}\n");
  EXPECT_TRUE(fs::exists(checkpoint));
  const auto first = calls(tmp.path(), "race");
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(value_after(first[0], "--journal"), journal);
  EXPECT_EQ(value_after(first[0], "--resume"), "");
  ASSERT_EQ(calls(tmp.path(), "evostick design").size(), 1u);
  EXPECT_FALSE(has_word(calls(tmp.path(), "evostick design")[0], "--resume"));
  // The first attempts "started" at 1000 s and last wrote at 1100.5 s.
  for (const std::string& state : {journal, checkpoint}) {
    const std::string folder = fs::path(state).parent_path().string();
    ASSERT_TRUE(fs::exists(folder + "/started")) << folder;
    std::ofstream(folder + "/started") << "1000.0\n";
    ASSERT_EQ(sh("touch -d @1100.5 '" + state + "'").status, 0);
  }

  fs::remove(tmp.path() + "/calls.log");
  r = run_program(kReproduce, args(1));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(
      r.err.find("reproduce-paper: vanilla-aggregation-quick-d01: resuming from " + journal + "\n"),
      std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("reproduce-paper: evostick-aggregation-quick-d01: resuming from " +
                       checkpoint + "\n"),
            std::string::npos)
      << r.err;
  const auto races = calls(tmp.path(), "race");
  ASSERT_EQ(races.size(), 1u);
  EXPECT_EQ(value_after(races[0], "--resume"), journal);
  EXPECT_EQ(value_after(races[0], "--journal"), "");
  EXPECT_EQ(value_after(races[0], "--seed"), "1");
  const auto evolutions = calls(tmp.path(), "evostick design");
  ASSERT_EQ(evolutions.size(), 1u);
  EXPECT_EQ(words(evolutions[0]).back(), "--resume");
  const auto rows = lines_of(read_all(out + "/results.csv"));
  ASSERT_EQ(rows.size(), 1u + 2 * 2);
  for (std::size_t i = 1; i < rows.size(); ++i) {  // 100.5 s before, a few ms now
    const double seconds = std::stod(csv_fields(rows[i])[9]);
    EXPECT_GE(seconds, 100.5) << rows[i];
    EXPECT_LT(seconds, 150.0) << rows[i];
  }
  for (const std::string method : {"vanilla", "evostick"}) {
    const std::string dir = out + "/designs/" + method + "-aggregation-quick-d01";
    EXPECT_TRUE(fs::exists(dir + "/rows.csv")) << dir;
    EXPECT_FALSE(fs::exists(dir + ".partial")) << dir;
    for (const char* left :
         {"journal.jsonl", "journal.experiments.csv", "genome.txt.checkpoint.json", "started",
          "seconds-before", "designed", "run-key"})
      EXPECT_FALSE(fs::exists(dir + "/" + left)) << dir << "/" << left;
  }
  EXPECT_EQ(read_all(out + "/designs/vanilla-aggregation-quick-d01/pfsm.txt"),
            "--nstates 1 --s0 0 --rwm0 50\n");

  // Designs 2: designed, then their assessment fails; a rerun assesses them, designs nothing.
  RunOptions fail;
  fail.env = {{"FAKE_FAIL_RUN", "1"}};
  r = run_program(kReproduce, args(2), fail);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(fs::exists(partial("vanilla", 2) + "/designed"));
  EXPECT_TRUE(fs::exists(partial("evostick", 2) + "/designed"));
  const std::string run_key = read_all(partial("vanilla", 2) + "/run-key");  // this run's
  fs::remove(tmp.path() + "/calls.log");
  r = run_program(kReproduce, args(2));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(
      r.err.find(
          "vanilla-aggregation-quick-d02: designed by an earlier attempt, assessing it again"),
      std::string::npos)
      << r.err;
  EXPECT_TRUE(calls(tmp.path(), "race").empty());
  EXPECT_TRUE(calls(tmp.path(), "evostick design").empty());
  EXPECT_EQ(calls(tmp.path(), "run").size(), 2u);  // vanilla's two models
  EXPECT_EQ(lines_of(read_all(out + "/results.csv")).size(), 1u + 2 * 2 * 2);

  // Designs 3: an unfinished race of another run (its key differs) and an evolution's folder
  // of this run with no checkpoint both start over, each saying why.
  ASSERT_TRUE(fs::create_directories(partial("vanilla", 3)));
  std::ofstream(partial("vanilla", 3) + "/run-key") << "0123456789abcdef /elsewhere\n";
  std::ofstream(partial("vanilla", 3) + "/journal.jsonl") << "{\"experiment\": 1}\n";
  std::ofstream(partial("vanilla", 3) + "/started") << "1000.0\n";
  ASSERT_TRUE(fs::create_directories(partial("evostick", 3)));
  std::ofstream(partial("evostick", 3) + "/evostick.log") << "old\n";
  std::ofstream(partial("evostick", 3) + "/run-key") << run_key;
  fs::remove(tmp.path() + "/calls.log");
  r = run_program(kReproduce, args(3));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(
      r.err.find(
          "reproduce-paper: vanilla-aggregation-quick-d03: its unfinished folder is another run's "
          "(another fingerprint or folder): starting it over\n"),
      std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("reproduce-paper: evostick-aggregation-quick-d03: its unfinished folder has "
                       "no checkpoint to continue from: starting it over\n"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("resuming"), std::string::npos) << r.err;
  const auto fresh = calls(tmp.path(), "race");
  ASSERT_EQ(fresh.size(), 1u);
  EXPECT_EQ(value_after(fresh[0], "--journal"), partial("vanilla", 3) + "/journal.jsonl");
  EXPECT_FALSE(has_word(calls(tmp.path(), "evostick design").at(0), "--resume"));
  EXPECT_EQ(read_all(out + "/designs/evostick-aggregation-quick-d03/evostick.log"), "");
  for (const auto& row :
       lines_of(read_all(out + "/designs/vanilla-aggregation-quick-d03/rows.csv")))
    EXPECT_LT(std::stod(csv_fields(row)[9]), 50.0) << row;  // nothing of the other run's time

  // Designs 4: another process holds vanilla d04's lock, so this run skips that design (and
  // ends with status 1); once the lock is free, a rerun designs it.
  {
    const std::string lock_path = out + "/.locks/vanilla-aggregation-quick-d04";
    const int fd = ::open(lock_path.c_str(), O_WRONLY | O_CREAT, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
    fs::remove(tmp.path() + "/calls.log");
    r = run_program(kReproduce, args(4));
    ::close(fd);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(
        r.err.find(
            "reproduce-paper: vanilla-aggregation-quick-d04: another run is working on it (lock " +
            lock_path + "): skipped\n"),
        std::string::npos)
        << r.err;
    EXPECT_TRUE(calls(tmp.path(), "race").empty());
    EXPECT_EQ(calls(tmp.path(), "evostick design").size(), 1u);  // evostick d04 is not locked
    EXPECT_FALSE(fs::exists(partial("vanilla", 4)));
  }
  r = run_program(kReproduce, args(4));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(out + "/designs/vanilla-aggregation-quick-d04/rows.csv"));

  // Designs 5: a race that fails (not stopped by a signal) says how, where to look, and how to
  // start it over.
  RunOptions fail_race;
  fail_race.env = {{"FAKE_FAIL_RACE", "1"}};
  r = run_program(kReproduce, args(5), fail_race);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(
      r.err.find(
          "reproduce-paper: vanilla-aggregation-quick-d05: the race failed (exit 2, see " +
          partial("vanilla", 5) +
          "/race.log); a rerun continues it where it stopped; to start it over instead, remove " +
          partial("vanilla", 5) + "\n"),
      std::string::npos)
      << r.err;

  // Designs 6: an unfinished folder with no run-key at all (a script from before run-keys) is
  // another run's too.
  ASSERT_TRUE(fs::create_directories(partial("evostick", 6)));
  std::ofstream(partial("evostick", 6) + "/genome.txt.checkpoint.json") << "{}\n";
  std::ofstream(partial("evostick", 6) + "/started") << "1000.0\n";
  r = run_program(kReproduce, args(6));
  EXPECT_NE(r.err.find("reproduce-paper: evostick-aggregation-quick-d06: its unfinished folder is "
                       "another run's (another fingerprint or folder): starting it over\n"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("evostick-aggregation-quick-d06: resuming"), std::string::npos) << r.err;
}

// The state letter of process `pid` in /proc (R, S, T, Z, ...), or 0 once it is gone.
char process_state(pid_t pid) {
  const std::string stat = read_all("/proc/" + std::to_string(pid) + "/stat");
  const std::size_t paren = stat.rfind(')');
  return paren != std::string::npos && paren + 2 < stat.size() ? stat[paren + 2] : '\0';
}

// Polls every 10 ms until `done()` holds; false if 60 s (a guard against a hang) pass first.
template <typename Done>
bool eventually(Done done) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!done()) {
    if (std::chrono::steady_clock::now() > give_up) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// Signals to the script alone (kill PID) reach its designs: SIGTSTP suspends the running race
// with the script and SIGCONT resumes it; SIGTERM stops it once, the script waits until it has
// stopped (the fake takes half a second, as a race finishing its journal), says so and exits
// 143, and a rerun continues the race from its journal (FAKE_BLOCK: the fake race waits for
// the signal).
TEST(ReproducePaperAssess, SignalToTheScriptStopsItsDesignsAndARerunContinues) {
  const TempDir tmp("paper-signal");
  const std::string fake = write_fake_automode(tmp.path());
  const std::string out = tmp.file("out");
  const std::vector<std::string> args = {"--quick", "--designs",   "1",     "--methods", "vanilla",
                                         "--tasks", "aggregation", "--bin", fake,        "--out",
                                         out,       "--jobs",      "1"};
  const std::string err_path = tmp.file("err"), pid_path = tmp.path() + "/blocked.pid";
  const pid_t pid = start_program(kReproduce, args, err_path, {{"FAKE_BLOCK", "1"}});
  ASSERT_GT(pid, 0);
  int wstatus = 0;
  ASSERT_TRUE(wait_while_running(
      pid, [&] { return fs::exists(pid_path); }, &wstatus))
      << read_all(err_path);
  const pid_t race = static_cast<pid_t>(std::stol(read_all(pid_path)));
  // Whatever happens below, nothing of the designs' process group outlives the test.
  const pid_t group = getpgid(race);
  ASSERT_GT(group, 0);
  EXPECT_NE(group, getpgid(pid));  // the designs run in a process group of their own
  struct KillGroup {
    pid_t group, script;
    ~KillGroup() {
      ::kill(-group, SIGKILL);
      if (::kill(script, SIGKILL) == 0) waitpid(script, nullptr, 0);
    }
  } kill_group{group, pid};

  ASSERT_EQ(::kill(pid, SIGTSTP), 0);
  EXPECT_TRUE(eventually([&] { return process_state(race) == 'T'; })) << process_state(race);
  ASSERT_EQ(::kill(pid, SIGCONT), 0);
  EXPECT_TRUE(eventually([&] { return process_state(race) != 'T'; })) << process_state(race);

  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  ASSERT_TRUE(eventually([&] { return waitpid(pid, &wstatus, WNOHANG) == pid; }))
      << read_all(err_path);
  // The script ended after its race had (a zombie has ended).
  const char state = process_state(race);
  EXPECT_TRUE(state == '\0' || state == 'Z') << state;
  EXPECT_EQ(read_all(tmp.path() + "/blocked.log"), "stopped TERM\n");  // signalled once
  const std::string err = read_all(err_path);
  ASSERT_TRUE(WIFEXITED(wstatus)) << err;
  EXPECT_EQ(WEXITSTATUS(wstatus), 128 + SIGTERM) << err;
  EXPECT_NE(err.find("reproduce-paper: stopped by SIGTERM: the finished designs are kept; a rerun "
                     "continues the "
                     "unfinished ones\n"),
            std::string::npos)
      << err;
  const std::string journal = out + "/designs/vanilla-aggregation-quick-d01.partial/journal.jsonl";
  EXPECT_EQ(read_all(journal), "{\"experiment\": 1}\n");

  fs::remove(tmp.path() + "/calls.log");
  const CliResult r = run_program(kReproduce, args);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("vanilla-aggregation-quick-d01: resuming from " + journal),
            std::string::npos)
      << r.err;
  ASSERT_EQ(calls(tmp.path(), "race").size(), 1u);
  EXPECT_EQ(value_after(calls(tmp.path(), "race")[0], "--resume"), journal);
  EXPECT_EQ(lines_of(read_all(out + "/results.csv")).size(), 3u);
}

// A folder whose finished designs carry another fingerprint (another commit, or rows from
// before fingerprints) is refused with one line before anything runs.
TEST(ReproducePaperAssess, MixedFingerprintsInOneFolderAreRefused) {
  const TempDir tmp("paper-fingerprint");
  const std::string fake = write_fake_automode(tmp.path());
  const std::string out = tmp.file("out");
  const std::vector<std::string> args = {"--quick", "--designs", "1", "--methods", "vanilla",
                                         "--tasks", "aggregation", "--bin", fake, "--out", out,
                                         "--jobs", "1"};
  const std::string commit_a(40, 'a'), commit_b(40, 'b');
  RunOptions a, b;
  a.env = {{"FAKE_COMMIT", commit_a}};
  b.env = {{"FAKE_COMMIT", commit_b}};
  ASSERT_EQ(run_program(kReproduce, args, a).status, 0);
  const std::string fingerprint_a = lines_of(read_all(out + "/fingerprint.txt")).at(0).substr(12);
  // B's fingerprint, from a folder of its own.
  std::vector<std::string> b_args = args;
  b_args[10] = tmp.file("b-alone");
  ASSERT_EQ(run_program(kReproduce, b_args, b).status, 0);
  const std::string fingerprint_b = lines_of(read_all(b_args[10] + "/fingerprint.txt")).at(0).substr(12);
  ASSERT_NE(fingerprint_a, fingerprint_b);

  const std::string csv = read_all(out + "/results.csv");
  const std::string record = read_all(out + "/fingerprint.txt");
  std::filesystem::remove(tmp.path() + "/calls.log");
  CliResult r = run_program(kReproduce, args, b);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "reproduce-paper: " + out + " holds results of fingerprint " + fingerprint_a +
                       " (commit " + commit_a + "), this run is " + fingerprint_b +
                       ": use --bin with the binary of that commit, or another --out\n");
  EXPECT_EQ(lines_of(read_all(tmp.path() + "/calls.log")), std::vector<std::string>{"--version"});
  EXPECT_EQ(read_all(out + "/results.csv"), csv);
  EXPECT_EQ(read_all(out + "/fingerprint.txt"), record);
  // The same binary again is fine.
  EXPECT_EQ(run_program(kReproduce, args, a).status, 0);

  // A design of the old 11-column format is fingerprint "unknown".
  const std::string old_out = tmp.file("old");
  fs::create_directories(old_out + "/designs/vanilla-aggregation-quick-d01");
  std::ofstream(old_out + "/designs/vanilla-aggregation-quick-d01/rows.csv")
      << "vanilla,aggregation,quick,300,1,1,reference,2147491567,0.5,1.0,\"--nstates 1 --s0 0 --rwm0 50\"\n";
  auto old_args = args;
  old_args[10] = old_out;
  r = run_program(kReproduce, old_args, a);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "reproduce-paper: " + old_out + " holds results of fingerprint unknown (commit unknown), this run is " +
                       fingerprint_a + ": use --bin with the binary of that commit, or another --out\n");
}

// The real binary: run r of an assessment is `automode run --seed S+r-1`.
TEST(ReproducePaperSlow, AssessRunsUseConsecutiveSeeds) {
  const TempDir tmp("paper-assess-real");
  const std::string out = tmp.file("out");
  const CliResult r = run_program(kReproduce, {"--quick", "--designs", "1", "--methods", "vanilla",
                                               "--tasks", "aggregation", "--assess-runs", "3",
                                               "--bin", AUTOMODE_BINARY, "--out", out, "--jobs", "1"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto lines = lines_of(read_all(out + "/results.csv"));
  ASSERT_EQ(lines.size(), 7u);
  const std::string fingerprint = lines_of(read_all(out + "/fingerprint.txt")).at(0).substr(12);
  const std::string version = lines_of(run_program(AUTOMODE_BINARY, {"--version"}).out).at(0);
  EXPECT_EQ(lines_of(read_all(out + "/fingerprint.txt")).at(1), "version " + version);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = csv_fields(lines[i]);
    ASSERT_EQ(f.size(), 13u);
    const std::string model = f[6] == "reference" ? kSource + "/sim/models/reference.toml"
                                                  : kSource + "/sim/models/pseudo-reality/" + f[6] + ".toml";
    std::vector<std::string> args = {"run", "--quiet", "--mission", kSource + "/irace_scenarios/missions/aggregation.toml",
                                     "--model", model, "--seed", f[7], "--fsm-config"};
    for (const auto& w : words(f[10])) args.push_back(w);
    const CliResult single = run_program(AUTOMODE_BINARY, args);
    ASSERT_EQ(single.status, 0) << single.err;
    EXPECT_EQ(single.out, f[8] + "\n") << lines[i];
    EXPECT_EQ(f[12], fingerprint);
  }
}

// ---------------------------------------------------------------------------------------
// analyze-paper: the two views, fingerprints, the budget trend.

// Rows of a CSV written by R, by the values of the columns `key` (joined with '/').
std::map<std::string, std::vector<std::string>> rows_by(const std::string& path, const std::vector<std::size_t>& key,
                                                        const std::string& only_last = "") {
  std::map<std::string, std::vector<std::string>> rows;
  const auto lines = lines_of(read_all(path));
  for (std::size_t i = 1; i < lines.size(); ++i) {
    auto f = csv_fields(lines[i]);
    if (!only_last.empty() && f.back() != only_last) continue;
    std::string k;
    for (std::size_t j : key) k += (k.empty() ? "" : "/") + f.at(j);
    rows[k] = f;
  }
  return rows;
}

void expect_same_number(const std::string& got, const std::string& want, const std::string& what) {
  if (want == "NA") {
    EXPECT_EQ(got, "NA") << what;
  } else {
    EXPECT_NEAR(std::stod(got), std::stod(want), 1e-9) << what;
  }
}

// tests/data/paper/assess-k3.csv (6 designs a method, 3 runs per design and model, scores in
// steps of 0.05: ties) against tests/data/paper/assess-k3-expected.R's wilcox.test numbers.
TEST(PaperAnalysisAssess, DesignMeanViewMatchesTheRScript) {
  AUTOMODE_REQUIRE_TOOL(kRscript, "Rscript");
  const TempDir tmp("analyze-k3");
  const std::string out = tmp.path();
  const CliResult r = run_program(kAnalyze, {"--csv", kSource + "/tests/data/paper/assess-k3.csv", "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto means = rows_by(out + "/design-means.csv", {0, 4, 3});  // method/model/design
  const auto gap = rows_by(out + "/gap.csv", {0, 3}, "design-mean");
  const auto versus = rows_by(out + "/methods.csv", {0, 3}, "design-mean");
  const auto expected = lines_of(read_all(kSource + "/tests/data/paper/assess-k3-expected.csv"));
  ASSERT_EQ(expected.size(), 1u + 36 + 6 + 4);
  std::size_t checked = 0;
  for (std::size_t i = 1; i < expected.size(); ++i) {
    const auto e = csv_fields(expected[i]);
    const std::string what = expected[i];
    if (e[0] == "mean") {
      const auto it = means.find(e[1] + "/" + e[2] + "/" + e[3]);
      ASSERT_NE(it, means.end()) << what;
      EXPECT_EQ(it->second[5], "3") << what;
      expect_same_number(it->second[6], e[4], what);
    } else if (e[0] == "gap") {
      const auto it = gap.find(e[1] + "/" + e[2]);
      ASSERT_NE(it, gap.end()) << what;
      EXPECT_EQ(it->second[4], "6");
      for (std::size_t j = 0; j < 5; ++j) expect_same_number(it->second[7 + j], e[4 + j], what);
    } else {
      const auto it = versus.find(e[1] + "/" + e[2]);
      ASSERT_NE(it, versus.end()) << what;
      expect_same_number(it->second[8], e[8], what);
    }
    ++checked;
  }
  EXPECT_EQ(checked, 46u);

  // The first-run view is the old analysis of run 1 alone, row for row.
  {
    std::ofstream f(out + "/run1.csv");
    const auto lines = lines_of(read_all(kSource + "/tests/data/paper/assess-k3.csv"));
    f << "method,task,arm,budget,design,design_seed,model,seed,score,design_seconds,controller\n";
    for (std::size_t i = 1; i < lines.size(); ++i) {
      const auto c = csv_fields(lines[i]);
      if (c[11] != "1") continue;
      f << lines[i].substr(0, lines[i].rfind(",", lines[i].rfind(",") - 1)) << "\n";
    }
  }
  const TempDir one("analyze-k3-run1");
  ASSERT_EQ(run_program(kAnalyze, {"--csv", out + "/run1.csv", "--out", one.path()}).status, 0);
  const auto first = rows_by(out + "/gap.csv", {0, 3}, "first-run");
  const auto alone = rows_by(one.path() + "/gap.csv", {0, 3}, "first-run");
  ASSERT_EQ(first.size(), 6u);
  EXPECT_EQ(first, alone);
  const std::string report = read_all(out + "/REPORT.md");
  EXPECT_NE(report.find("Fingerprint `0123456789abcdef`, commit unknown"), std::string::npos) << report;
  EXPECT_NE(report.find("### first-run view"), std::string::npos) << report;
  EXPECT_NE(report.find("### design-mean view"), std::string::npos) << report;
  EXPECT_NE(report.find("| aggregation | 10000 | EvoStick loses to pooled | held | held |"), std::string::npos) << report;
  EXPECT_NE(report.find("| aggregation | 10000 | AutoMoDe-Vanilla beats EvoStick on pr1-noise | did not hold | held |"),
            std::string::npos)
      << report;
  EXPECT_TRUE(is_png(out + "/fig-aggregation-10000.png"));
  EXPECT_TRUE(is_png(out + "/fig-aggregation-10000-design-mean.png"));
  // K = 1: one view, said once.
  const std::string single = read_all(one.path() + "/REPORT.md");
  EXPECT_NE(single.find("the first-run view (the paper's single run) and the design-mean view are the same"),
            std::string::npos)
      << single;
  EXPECT_EQ(single.find("### "), std::string::npos) << single;
  EXPECT_NE(single.find("Fingerprint: unknown, commit unknown. The CSV predates fingerprints"), std::string::npos) << single;
}

TEST(PaperAnalysisAssess, MixedFingerprintsAreRefused) {
  AUTOMODE_REQUIRE_TOOL(kRscript, "Rscript");
  const TempDir tmp("analyze-mixed");
  const auto lines = lines_of(read_all(kSource + "/tests/data/paper/assess-k3.csv"));
  const std::string mixed = tmp.file("mixed.csv"), other = tmp.file("other.csv");
  {
    std::ofstream f(mixed), g(other);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      std::string line = lines[i];
      std::string changed = line;
      if (i > 0) changed.replace(changed.rfind(',') + 1, std::string::npos, "fedcba9876543210");
      f << (i >= 40 ? changed : line) << "\n";
      std::string arm50 = changed;
      if (i > 0) arm50.replace(arm50.find(",10000,10000,"), 13, ",50000,50000,");
      g << arm50 << "\n";
    }
  }
  CliResult r = run_program(kAnalyze, {"--csv", mixed});
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "analyze-paper: " + mixed + ": more than one fingerprint: 0123456789abcdef and fedcba9876543210 "
                   "(first row of fedcba9876543210: row 41); analyse one fingerprint at a time\n");
  r = run_program(kAnalyze, {"--csv", kSource + "/tests/data/paper/assess-k3.csv", "--csv", other, "--out", tmp.file("o")});
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "analyze-paper: " + other + ": fingerprint fedcba9876543210, but " + kSource +
                       "/tests/data/paper/assess-k3.csv has 0123456789abcdef: the budget arms of one analysis must "
                       "come from one fingerprint\n");
  r = run_program(kAnalyze, {"--csv", kSource + "/tests/data/paper/assess-k3.csv", "--csv",
                             kSource + "/tests/data/paper/assess-k3.csv", "--out", tmp.file("o")});
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "analyze-paper: " + kSource + "/tests/data/paper/assess-k3.csv: budget arm 10000 is also in " + kSource +
                       "/tests/data/paper/assess-k3.csv (several --csv need different budget arms)\n");
}

// Two budget arms of 6 designs: EvoStick's per-design pooled gaps (simulation minus the mean
// over pr1 and pr2) of 0.11..0.16 at 10000; at 50000 either 0.31..0.36 (grows) or the same
// (flat). `runs` assessment runs per design and model, all equal; `designs` of them per method.
void write_arm(const std::string& path, const std::string& arm, bool grows, int runs,
               const std::string& task = "aggregation", int designs = 6) {
  std::ofstream f(path);
  f << kHeader << "\n";
  for (const std::string method : {"vanilla", "evostick"})
    for (int d = 1; d <= designs; ++d)
      for (const std::string model : {"reference", "pr1-noise", "pr2-distortions"})
        for (int run = 1; run <= runs; ++run) {
          double gap = method == "evostick" ? 0.1 + 0.01 * d : 0.01 * d;
          if (method == "evostick" && grows && arm == "50000") gap += 0.2;
          // pr1 and pr2 lie 0.02 either side of the pooled value.
          const double score = model == "reference" ? 0.8 : 0.8 - gap + (model == "pr1-noise" ? 0.02 : -0.02);
          f << method << "," << task << "," << arm << "," << arm << "," << d << "," << d << ","
            << model << ",1," << score << ",1.0,\"c\"," << run << ",00000000000000ff\n";
        }
}

TEST(PaperAnalysisAssess, BudgetTrendSaysHeldOrNot) {
  AUTOMODE_REQUIRE_TOOL(kRscript, "Rscript");
  struct Case {
    bool grows;
    int runs;
    std::string sentence;  // one per view
  };
  const std::string held =
      "(one-sided rank-sum test of the per-design pooled gaps, the larger budget's greater; "
      "the paper, Table 3: it grows from 10000 to 50000, then saturates): ";
  const std::vector<Case> cases = {
      // All 6 large gaps above all 6 small ones: exact p = 1 / C(12, 6) = 1/924.
      {true, 1, "- aggregation (both views): EvoStick's mismatch grows from budget 10000 to 50000 " + held +
                    "**held** — median gaps 0.135 vs 0.335, p 0.00108."},
      {true, 2, "- aggregation (design-mean view): EvoStick's mismatch grows from budget 10000 to 50000 " + held +
                    "**held** — median gaps 0.135 vs 0.335, p 0.00108."},
      // The same gaps: W = 18 = its mean, every value tied in pairs; R's normal approximation
      // with continuity and tie corrections gives p = Phi(0.5 / sqrt(3 (13 - 36 / 132))) = 0.532.
      {false, 1, "- aggregation (both views): EvoStick's mismatch grows from budget 10000 to 50000 " + held +
                     "**did not hold** — median gaps 0.135 vs 0.135, p 0.532."},
      {false, 2, "- aggregation (first-run view): EvoStick's mismatch grows from budget 10000 to 50000 " + held +
                     "**did not hold** — median gaps 0.135 vs 0.135, p 0.532."},
      {false, 2, "- aggregation (design-mean view): EvoStick's mismatch grows from budget 10000 to 50000 " + held +
                     "**did not hold** — median gaps 0.135 vs 0.135, p 0.532."},
  };
  for (const Case& c : cases) {
    const TempDir tmp("analyze-trend");
    write_arm(tmp.file("a.csv"), "10000", c.grows, c.runs);
    write_arm(tmp.file("b.csv"), "50000", c.grows, c.runs);
    const CliResult r = run_program(kAnalyze, {"--csv", tmp.file("a.csv"), "--csv", tmp.file("b.csv"), "--out", tmp.file("o")});
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string report = read_all(tmp.file("o") + "/REPORT.md");
    EXPECT_NE(report.find(c.sentence), std::string::npos) << c.sentence << "\n" << report;
    EXPECT_TRUE(is_png(tmp.file("o") + "/fig-trend-aggregation.png"));
    const auto trend = rows_by(tmp.file("o") + "/trend.csv", {0, 1, 3});  // view/method/arm
    ASSERT_EQ(trend.size(), 8u);
    // Evenly spaced gaps: the Hodges-Lehmann estimate is their median.
    EXPECT_NEAR(std::stod(trend.at("first-run/evostick/10000")[7]), 0.135, 1e-9);
    EXPECT_NEAR(std::stod(trend.at("design-mean/evostick/50000")[7]), c.grows ? 0.335 : 0.135, 1e-9);
    EXPECT_EQ(trend.at("first-run/vanilla/50000")[5], "6");
  }
}

// The paper's own trend differs per task (Tables 3 and 4), and an arm of one design cannot be
// tested: the sentence says which and why, the smaller budget's count first.
TEST(PaperAnalysisAssess, BudgetTrendNamesThePapersFindingPerTask) {
  AUTOMODE_REQUIRE_TOOL(kRscript, "Rscript");
  const TempDir tmp("analyze-trend-task");
  write_arm(tmp.file("a.csv"), "10000", true, 1, "foraging");
  write_arm(tmp.file("b.csv"), "50000", true, 1, "foraging", 1);
  CliResult r = run_program(
      kAnalyze, {"--csv", tmp.file("a.csv"), "--csv", tmp.file("b.csv"), "--out", tmp.file("o")});
  ASSERT_EQ(r.status, 0) << r.err;
  std::string report = read_all(tmp.file("o") + "/REPORT.md");
  const std::string sentence =
      "- foraging (both views): EvoStick's mismatch grows from budget 10000 to 50000 (one-sided "
      "rank-sum test of the "
      "per-design pooled gaps, the larger budget's greater; the paper, Table 4: it grows with the "
      "budget, 39 then 57 "
      "then 70): could not be tested (6 and 1 designs, fewer than 2 a side) — median gaps 0.135 vs "
      "0.310, p NA.";
  EXPECT_NE(report.find(sentence), std::string::npos) << report;
  EXPECT_EQ(report.find("saturates"), std::string::npos) << report;
}

}  // namespace
}  // namespace automode::testing
