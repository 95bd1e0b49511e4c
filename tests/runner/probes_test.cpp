// The per-step probes (runner/probes.hpp): recording them does not change the run, and each
// column means what docs/fidelity.md says on runs whose values are known.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "grammar/codec.hpp"
#include "runner/evaluate.hpp"
#include "runner/numbers.hpp"
#include "runner/probes.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/scenes.hpp"

namespace automode::runner {
namespace {

using testing::kPa1;

using Row = std::vector<std::string>;

std::vector<Row> rows_of(const std::string& csv) {
  std::vector<Row> rows;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    Row r;
    std::istringstream f(line);
    for (std::string field; std::getline(f, field, ',');) r.push_back(field);
    rows.push_back(r);
  }
  return rows;
}

// Columns of probe_header().
enum Col { kSeed, kStep, kState0, kState1, kState2, kState3, kOnPos, kOnNeg, kStoppedN,
           kStoppedSpeed, kMsgs, kAttrN, kAttrLen, kAttrBearing, kContacts, kColumns };

double num(const Row& r, Col c) { return std::stod(r.at(c)); }

ProbedRun probe(const std::string& pfsm, std::uint32_t seed) {
  return probe_run(grammar::parse(std::string_view(pfsm)), testing::mission("aggregation"),
                   testing::reference_model(), seed);
}

TEST(Probes, HeaderNamesFifteenColumns) {
  const std::string h = probe_header();
  EXPECT_EQ(std::count(h.begin(), h.end(), ','), kColumns - 1);
  EXPECT_EQ(h.rfind("seed,step,state0", 0), 0u);
}

TEST(Probes, RecordingDoesNotChangeTheScore) {
  const fsm::Spec spec = grammar::parse(std::string_view(kPa1));
  for (std::uint32_t seed : {1u, 2u, 3u, 17u}) {
    const ProbedRun r = probe(kPa1, seed);
    EXPECT_EQ(r.score, evaluate(spec, testing::mission("aggregation"), testing::reference_model(),
                                seed).score)
        << "seed " << seed;
  }
}

TEST(Probes, Pa1RowsAddUpAndTheLastRowGivesTheScore) {
  const ProbedRun r = probe(kPa1, 5);
  const auto rows = rows_of(r.csv);
  ASSERT_EQ(rows.size(), 2500u);
  for (std::size_t t = 0; t < rows.size(); ++t) {
    const Row& row = rows[t];
    ASSERT_EQ(row.size(), static_cast<std::size_t>(kColumns));
    EXPECT_EQ(num(row, kStep), static_cast<double>(t + 1));
    EXPECT_EQ(num(row, kState0) + num(row, kState1), 20.0);  // two states
    EXPECT_EQ(num(row, kState2) + num(row, kState3), 0.0);
    EXPECT_EQ(num(row, kStoppedN), num(row, kState1));        // state 1 is stop
    EXPECT_LE(num(row, kAttrN), num(row, kState0));           // attraction with messages
    if (row[kAttrN] != "0") {
      EXPECT_GE(num(row, kAttrBearing), 0.0);
      EXPECT_LE(num(row, kAttrBearing), M_PI);
      EXPECT_GT(num(row, kAttrLen), 0.0);
    } else {
      EXPECT_EQ(row[kAttrLen], "NA");
    }
  }
  const Row& last = rows.back();
  EXPECT_DOUBLE_EQ(std::max(num(last, kOnPos), num(last, kOnNeg)) / 20.0, r.score);
}

TEST(Probes, StoppedSwarmDoesNotMoveAndSendsMessages) {
  // One state, stop: nobody moves after placement, so every stopped robot's speed is 0 and
  // the contact count stays what the placement gave; messages still flow (85 % loss).
  const auto rows = rows_of(probe("--nstates 1 --s0 1", 3).csv);
  double msgs = 0.0;
  for (const Row& row : rows) {
    EXPECT_EQ(num(row, kStoppedN), 20.0);
    if (num(row, kStep) > 1) {
      EXPECT_EQ(num(row, kStoppedSpeed), 0.0);
    }
    EXPECT_EQ(row[kContacts], rows.front()[kContacts]);
    EXPECT_EQ(row[kAttrN], "0");
    msgs += num(row, kMsgs);
  }
  EXPECT_EQ(rows.front()[kStoppedSpeed], "NA");  // no robot was stopped before step 1
  EXPECT_GT(msgs / 2500.0, 0.1);
}

TEST(Probes, CommandLineWritesTheFileAndRefusesSeveralRuns) {
  const testing::TempDir dir("probes");
  const std::string file = dir.file("p.csv");
  std::vector<std::string> args = {"run", "--mission", testing::mission_path("aggregation"),
                                   "--seed", "2", "--probes", file, "--fsm-config"};
  std::istringstream pfsm(kPa1);
  for (std::string tok; pfsm >> tok;) args.push_back(tok);
  const auto ok = testing::run_cli(args);
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_EQ(ok.out, "Score " + format_number(probe(kPa1, 2).score) + "\n");
  EXPECT_EQ(testing::read_all(file), probe(kPa1, 2).csv);

  std::vector<std::string> many = args;
  many.insert(many.begin() + 5, {"--runs", "2"});
  EXPECT_TRUE(testing::is_one_line_error(testing::run_cli(many), "--probes: needs a single run"));
  // An empty path is an error, not a run without the file (the same for --trace).
  for (const char* option : {"--probes", "--trace"}) {
    std::vector<std::string> empty = args;
    empty[5] = option;
    empty[6] = "";
    const auto e = testing::run_cli(empty);
    EXPECT_EQ(e.status, 1) << option;
    EXPECT_EQ(e.err, std::string("automode: run: ") + option + ": empty path\n") << e.err;
    EXPECT_EQ(e.out, "") << option;
  }
}

}  // namespace
}  // namespace automode::runner
