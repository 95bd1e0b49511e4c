// scripts/plot-race: a race journal (tests/data/race/plot-race-journal.jsonl, from a real small
// race) gives one PNG and one stdout line with its counts; every bad input is one stderr line,
// exit status 1 and no PNG. The script needs R: the tests fail if Rscript is missing (always
// with CI=true); AUTOMODE_SKIP_R=1 skips them explicitly.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/support/cli.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/text.hpp"

namespace automode::testing {
namespace {

namespace fs = std::filesystem;

const char* const kRscript = "/usr/bin/Rscript";
const std::string kSource = AUTOMODE_SOURCE_DIR;
const std::string kScript = kSource + "/scripts/plot-race";
const std::string kFixture = kSource + "/tests/data/race/plot-race-journal.jsonl";

CliResult plot_race(const std::vector<std::string>& args) { return run_program(kScript, args); }

// How many lines of the fixture have "type":"<type>".
int count_records(const std::string& type) {
  int n = 0;
  for (const auto& line : lines_of(read_all(kFixture)))
    n += line.find("\"type\":\"" + type + "\"") != std::string::npos;
  return n;
}

// The files in `dir` whose names end with ".png" or hold ".tmp" (a PNG left half-written).
std::vector<std::string> pngs_in(const std::string& dir) {
  std::vector<std::string> found;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".png") != std::string::npos || name.find(".tmp") != std::string::npos)
      found.push_back(name);
  }
  return found;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

TEST(PlotRace, FixtureGivesAPngAndItsCounts) {
  AUTOMODE_REQUIRE_TOOL(kRscript, "Rscript");
  const TempDir dir("plot-race");
  // The default output is the journal's path with .png for its extension.
  const std::string journal = dir.file("race.jsonl");
  fs::copy_file(kFixture, journal);
  const int experiments = count_records("experiment");
  const int iterations = count_records("iteration");
  ASSERT_GT(experiments, 0);
  ASSERT_GT(iterations, 0);
  const CliResult r = plot_race({journal});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out, "plot-race: wrote " + dir.file("race.png") + " (" + std::to_string(experiments) +
                       " experiments, " + std::to_string(iterations) + " iterations)\n");
  EXPECT_TRUE(is_png(dir.file("race.png")));
  EXPECT_EQ(pngs_in(dir.path()), std::vector<std::string>{"race.png"});
}

TEST(PlotRace, OutputOptionChoosesThePng) {
  AUTOMODE_REQUIRE_TOOL(kRscript, "Rscript");
  const TempDir dir("plot-race-o");
  const std::string out = dir.file("chosen.png");
  const CliResult r = plot_race({kFixture, "-o", out});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("plot-race: wrote " + out + " (", 0), 0u) << r.out;
  EXPECT_TRUE(is_png(out));
  EXPECT_EQ(pngs_in(dir.path()), std::vector<std::string>{"chosen.png"});
}

// A bad input: exit status 1, nothing on stdout, one stderr line starting "plot-race: " and
// naming the problem, and no PNG (nor a temporary one) in `dir`.
void expect_refused(const std::vector<std::string>& args, const std::string& problem,
                    const std::string& dir) {
  const CliResult r = plot_race(args);
  EXPECT_TRUE(is_one_line_error(r, problem));
  EXPECT_EQ(r.err.rfind("plot-race: ", 0), 0u) << r.err;
  EXPECT_EQ(r.err.find("Execution halted"), std::string::npos) << r.err;
  EXPECT_TRUE(pngs_in(dir).empty()) << ::testing::PrintToString(pngs_in(dir));
}

TEST(PlotRace, MissingFileIsOneLine) {
  AUTOMODE_REQUIRE_TOOL(kRscript, "Rscript");
  const TempDir dir("plot-race-missing");
  expect_refused({dir.file("none.jsonl")}, dir.file("none.jsonl") + ": no such file", dir.path());
}

TEST(PlotRace, DirectoryIsOneLine) {
  AUTOMODE_REQUIRE_TOOL(kRscript, "Rscript");
  const TempDir dir("plot-race-dir");
  fs::create_directory(dir.file("folder.jsonl"));
  expect_refused({dir.file("folder.jsonl"), "-o", dir.file("out.png")},
                 dir.file("folder.jsonl") + ": is a directory", dir.path());
}

TEST(PlotRace, EmptyFileIsOneLine) {
  AUTOMODE_REQUIRE_TOOL(kRscript, "Rscript");
  const TempDir dir("plot-race-empty");
  write_file(dir.file("empty.jsonl"), "");
  expect_refused({dir.file("empty.jsonl")}, dir.file("empty.jsonl") + ": is empty", dir.path());
}

TEST(PlotRace, GarbageLineIsNamedByItsNumber) {
  AUTOMODE_REQUIRE_TOOL(kRscript, "Rscript");
  const TempDir dir("plot-race-garbage");
  const auto lines = lines_of(read_all(kFixture));
  ASSERT_GE(lines.size(), 3u);
  std::string text;
  for (std::size_t i = 0; i < lines.size(); ++i) text += (i == 2 ? "hello" : lines[i]) + "\n";
  write_file(dir.file("garbage.jsonl"), text);
  expect_refused({dir.file("garbage.jsonl")},
                 dir.file("garbage.jsonl") + ":3: not a journal record", dir.path());
}

TEST(PlotRace, JournalWithoutIterationRecordIsOneLine) {
  AUTOMODE_REQUIRE_TOOL(kRscript, "Rscript");
  const TempDir dir("plot-race-noit");
  // The fixture up to its first iteration record: a race that has not finished an iteration.
  std::string text;
  for (const auto& line : lines_of(read_all(kFixture))) {
    if (line.find("\"type\":\"iteration\"") != std::string::npos) break;
    text += line + "\n";
  }
  ASSERT_NE(text.find("\"type\":\"experiment\""), std::string::npos);
  write_file(dir.file("started.jsonl"), text);
  expect_refused({dir.file("started.jsonl")},
                 "no iteration record: the race has not finished an iteration", dir.path());
}

TEST(PlotRace, BadOptionsAreOneLine) {
  AUTOMODE_REQUIRE_TOOL(kRscript, "Rscript");
  const TempDir dir("plot-race-options");
  const std::string out = dir.file("out.png");
  expect_refused({kFixture, "--bogus", "-o", out}, "unknown option --bogus", dir.path());
  expect_refused({kFixture, "-o"}, "option -o needs a value", dir.path());
  expect_refused({}, "usage: plot-race JOURNAL [-o OUT.png]", dir.path());
  expect_refused({kFixture, kFixture, "-o", out}, "one journal expected", dir.path());
  expect_refused({kFixture, "-o", dir.file("none/out.png")}, "no such folder", dir.path());
}

}  // namespace
}  // namespace automode::testing
