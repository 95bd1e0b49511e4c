// `automode race` and its journal (runner/race_command.cpp), issue 17 class 5: the paths given
// to --journal, --resume and --summary are checked before the race starts (no empty path, no
// directory or special file named "exists"), and a resume refuses a journal whose lines do not
// match their checksums, naming the file and the line; a journal written before checksums
// resumes with a warning. The race is the synthetic awk target-runner of
// tests/data/race/synthetic.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "tests/support/cli.hpp"
#include "tests/support/text.hpp"

namespace automode::testing {
namespace {

namespace fs = std::filesystem;

const std::string kSynthetic = std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/synthetic";

std::vector<std::string> synthetic_race(const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"race",
                                   "--scenario",
                                   kSynthetic + "/scenario.txt",
                                   "--max-experiments",
                                   "200",
                                   "--seed",
                                   "1",
                                   "--parallel",
                                   "2"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

int line_count(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

void write_lines(const std::string& path, const std::vector<std::string>& lines) {
  std::ofstream out(path, std::ios::binary);
  for (const auto& line : lines) out << line << '\n';
}

std::string best_section(const std::string& out) {
  const std::size_t at = out.find("# Best configurations as commandlines");
  return at == std::string::npos ? std::string() : out.substr(at);
}

class RaceJournal : public ::testing::Test {
 public:
  void SetUp() override {
    dir_ = make_temp_dir("race-journal");
    ASSERT_FALSE(dir_.empty());
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string at(const std::string& name) const { return dir_ + "/" + name; }
  std::string dir_;
};

TEST_F(RaceJournal, PathsAreCheckedBeforeTheRaceStarts) {
  write_lines(at("journal.jsonl"), {"{}"});
  fs::create_symlink("journal.jsonl", at("link.jsonl"));
  fs::create_symlink("nowhere.jsonl", at("dangling.jsonl"));
  ASSERT_EQ(::mkfifo(at("fifo").c_str(), 0600), 0);
  const struct {
    std::vector<std::string> options;
    std::string expected;
  } cases[] = {
      // Each of these ran the race silently without the file.
      {{"--journal", ""}, "race: --journal: empty path"},
      {{"--resume", ""}, "race: --resume: empty path"},
      {{"--summary", ""}, "race: --summary: empty path"},
      // These were all "exists, continue with --resume".
      {{"--journal", dir_}, "race: --journal " + dir_ + ": is a directory, not a journal file"},
      {{"--journal", "/dev/full"},
       "race: --journal /dev/full: is a character device, not a journal file"},
      {{"--journal", at("fifo")}, "race: --journal " + at("fifo") + ": is a fifo, not a journal"},
      {{"--journal", at("dangling.jsonl")},
       at("dangling.jsonl") + ": is a symbolic link to a missing file"},
      // A link to an existing journal is an existing journal.
      {{"--journal", at("link.jsonl")},
       "race: journal " + at("link.jsonl") + " exists (continue it with --resume"},
      {{"--resume", dir_}, dir_ + ": is a directory, not a journal"},
      {{"--resume", "/dev/null"},
       "/dev/null: not a regular file (a character device), not a journal"},
      {{"--resume", at("fifo")}, at("fifo") + ": not a regular file (a fifo), not a journal"},
      // A summary that cannot be written fails now, not after the race.
      {{"--summary", at("no/summary.json")},
       "race: --summary " + at("no/summary.json") + ": cannot write: the folder " + at("no") +
           " does not exist"},
  };
  for (const auto& c : cases) {
    const CliResult r = run_cli(synthetic_race(c.options));
    SCOPED_TRACE(::testing::PrintToString(c.options));
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(line_count(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("# plan"), std::string::npos) << r.err;
  }
  EXPECT_TRUE(S_ISFIFO([&] {
    struct stat st {};
    ::lstat(at("fifo").c_str(), &st);
    return st.st_mode;
  }()));
}

// Replaces the value of "key": in a journal line (up to the next ',' or '}').
std::string with_value(std::string line, const std::string& key, const std::string& value) {
  const std::string pattern = "\"" + key + "\":";
  const std::size_t at = line.find(pattern);
  EXPECT_NE(at, std::string::npos) << key << " not in " << line;
  if (at == std::string::npos) return line;
  const std::size_t from = at + pattern.size();
  return line.replace(from, line.find_first_of(",}", from) - from, value);
}

std::string without_chain(const std::string& line) {
  const std::size_t at = line.rfind(",\"chain\":\"");
  return at == std::string::npos ? line : line.substr(0, at) + "}";
}

bool is_experiment(const std::string& line) {
  return line.find("\"type\":\"experiment\"") != std::string::npos;
}

TEST_F(RaceJournal, ResumeRefusesATamperedJournalNamingTheLine) {
  const std::string journal = at("whole.jsonl");
  const CliResult whole = run_cli(synthetic_race({"--journal", journal}));
  ASSERT_EQ(whole.status, 0) << whole.err;
  std::vector<std::string> lines = lines_of(read_all(journal));
  // As if interrupted in the last iteration: its record is not written yet, so the last lines
  // are experiments after the last iteration record (where a changed cost used to resume to
  // another elite without a word).
  ASSERT_NE(lines.back().find("\"type\":\"iteration\""), std::string::npos) << lines.back();
  lines.pop_back();
  ASSERT_TRUE(is_experiment(lines.back())) << lines.back();
  ASSERT_TRUE(is_experiment(lines[2])) << lines[2];
  using Lines = std::vector<std::string>;
  const int last = static_cast<int>(lines.size());
  // (A string first: GCC 12's -Wrestrict misreads ":" + std::to_string(last) at -O3.)
  const std::string last_line = std::to_string(last);
  const struct Case {
    const char* name;
    std::function<Lines(Lines)> tamper;
    std::string expected;  // "" = resumes to the uninterrupted run's elites
  } cases[] = {
      {"changed cost after the last iteration record",
       [](Lines l) {
         l.back() = with_value(l.back(), "cost", "-1000");
         return l;
       },
       ":" + last_line + ": journal line does not match its checksum"},
      {"changed configuration id",
       [](Lines l) {
         l[2] = with_value(l[2], "configuration_id", "99999");
         return l;
       },
       ":3: journal line does not match its checksum"},
      {"deleted line",
       [](Lines l) {
         l.erase(l.begin() + 3);
         return l;
       },
       ":4: journal line does not match its checksum"},
      {"swapped lines",
       [](Lines l) {
         std::swap(l[1], l[2]);
         return l;
       },
       ":2: journal line does not match its checksum"},
      {"a line without its checksum",
       [](Lines l) {
         l[4] = without_chain(l[4]);
         return l;
       },
       ":5: journal line has no checksum"},
      {"intact", [](Lines l) { return l; }, ""},
      {"written before checksums",
       [](Lines l) {
         for (auto& line : l) line = without_chain(line);
         return l;
       },
       ""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = at("resumed.jsonl");
    write_lines(path, c.tamper(lines));
    const CliResult r = run_cli(synthetic_race({"--resume", path}));
    if (c.expected.empty()) {
      ASSERT_EQ(r.status, 0) << r.err;
      EXPECT_EQ(best_section(r.out), best_section(whole.out));
      EXPECT_EQ(r.out, whole.out);
      const bool old = std::string(c.name) == "written before checksums";
      EXPECT_EQ(
          r.err.find("automode race: warning: " + path + " has no checksums") != std::string::npos,
          old)
          << r.err;
      // The journal goes on in its own format.
      EXPECT_EQ(read_all(path).find("\"chain\"") == std::string::npos, old);
    } else {
      EXPECT_EQ(r.status, 1) << r.err;
      EXPECT_EQ(r.out, "");
      EXPECT_EQ(line_count(r.err), 1) << r.err;
      EXPECT_NE(r.err.find(path + c.expected), std::string::npos) << r.err;
    }
  }
}

// Through a link of our own to /proc/self/fd/1 (what /dev/stdout is): nothing under /dev is
// given to the binary, so that one with the old writer could not replace /dev/stdout.
TEST_F(RaceJournal, SummaryToStdoutFollowsTheBestConfigurations) {
  fs::create_symlink("/proc/self/fd/1", at("stdout"));
  const CliResult r = run_cli(synthetic_race({"--summary", at("stdout")}));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::size_t best = r.out.find("# Best configurations as commandlines");
  const std::size_t summary = r.out.find("\"stop_reason\"");
  ASSERT_NE(best, std::string::npos) << r.out;
  ASSERT_NE(summary, std::string::npos) << r.out;
  EXPECT_LT(best, summary);
  EXPECT_TRUE(fs::is_symlink(at("stdout")));
}

}  // namespace
}  // namespace automode::testing
