// runner/trace (docs/trace.md): the JSON trace is the run itself (same score, poses within
// the quantum of the CSV trace's), decodes back to what the world did, and bad traces are
// refused with one line naming the key; `automode run --trace FILE.json` and `automode view`.
#include "runner/trace.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "evostick/genome.hpp"
#include "evostick/perceptron.hpp"
#include "grammar/codec.hpp"
#include "runner/evaluate.hpp"
#include "runner/viewer.hpp"
#include "sim/error.hpp"
#include "sim/rng.hpp"
#include "sim/world.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/temp_dir.hpp"

namespace automode::runner {
namespace {

using nlohmann::json;
using testing::is_one_line_error;
using testing::read_all;
using testing::run_cli;
using testing::TempDir;

double wrapped(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

struct Case {
  const char* mission;
  const char* pfsm;
  std::uint32_t seed;
};

class TraceOfAPfsm : public ::testing::TestWithParam<Case> {};

TEST_P(TraceOfAPfsm, IsTheRunAndMatchesTheCsvTraceWithinTheQuantum) {
  const Case c = GetParam();
  const fsm::Spec spec = grammar::parse(std::string_view(c.pfsm));
  const sim::Mission mission =
      sim::load_mission(testing::source_path("irace_scenarios/missions/" + std::string(c.mission)));
  const sim::Model model = sim::reference_model();
  sim::RunOptions options;
  options.trace = true;
  const sim::RunResult plain = evaluate(spec, mission, model, c.seed, options);
  const TracedRun traced = trace_pfsm(spec, mission, model, c.seed);
  EXPECT_EQ(traced.score, plain.score);  // bit for bit: eager sensing is the same run
  EXPECT_EQ(traced.trace["score"].get<double>(), plain.score);

  const DecodedTrace d = decode_trace(traced.trace);
  ASSERT_EQ(d.poses.size(), plain.trace.size());
  ASSERT_EQ(d.robots, mission.robot_count);
  // Half a quantum, plus the rounding of the product back into metres.
  const double dp = 0.5 * kPositionQuantum + 1e-12, da = 0.5 * kAngleQuantum + 1e-12;
  for (std::size_t t = 0; t < d.poses.size(); ++t) {
    for (std::size_t i = 0; i < d.poses[t].size(); ++i) {
      const sim::Pose& want = plain.trace[t][i];
      const sim::Pose& got = d.poses[t][i];
      ASSERT_NEAR(got.x, want.x, dp) << "frame " << t << " robot " << i;
      ASSERT_NEAR(got.y, want.y, dp) << "frame " << t << " robot " << i;
      ASSERT_NEAR(wrapped(got.theta - want.theta), 0.0, da) << "frame " << t << " robot " << i;
    }
  }
  // The score over time ends at the score.
  EXPECT_EQ(d.score.back(), plain.score);
}

INSTANTIATE_TEST_SUITE_P(Missions, TraceOfAPfsm,
                         ::testing::Values(Case{"aggregation.toml", testing::kPa1, 7},
                                           Case{"foraging.toml", testing::kPf1, 11}),
                         [](const auto& info) {
                           return std::string(info.param.mission).substr(0, 4) == "aggr"
                                      ? std::string("Aggregation")
                                      : std::string("Foraging");
                         });

TEST(Trace, FramesDecodeToWhatTheWorldDid) {
  const fsm::Spec spec = grammar::parse(std::string_view(testing::kPf1));
  const sim::Mission mission = sim::load_mission(testing::mission_path("foraging"));
  const sim::Model model = sim::reference_model();
  const TracedRun traced = trace_pfsm(spec, mission, model, 3);
  const DecodedTrace d = decode_trace(traced.trace);
  const std::size_t n = static_cast<std::size_t>(d.robots);
  ASSERT_EQ(d.states.size(), static_cast<std::size_t>(d.steps) + 1);
  ASSERT_EQ(d.carrying.size(), d.states.size());
  // Frame 0: the placement, every robot in state 0, nothing carried, nothing received.
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(d.states[0][i], 0);
    EXPECT_FALSE(d.carrying[0][i]);
    EXPECT_TRUE(d.received[0][i].empty());
    EXPECT_EQ(d.wheels[0][i].left, 0.0);
  }
  long deliveries = 0, links = 0, states_seen[2] = {0, 0};
  for (std::size_t t = 1; t < d.states.size(); ++t) {
    int dropped = 0;  // robots that carried an item and no longer do: deliveries
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_GE(d.states[t][i], 0);
      ASSERT_LT(d.states[t][i], 2);
      ++states_seen[d.states[t][i]];
      dropped += d.carrying[t - 1][i] && !d.carrying[t][i];
      // Wheels within the commanded range plus the noise (never twice v-bar).
      EXPECT_LE(std::abs(d.wheels[t][i].left), 2.0 * model.max_wheel_speed);
      // Every message comes from another robot within range-and-bearing range.
      for (int j : d.received[t][i]) {
        ASSERT_NE(static_cast<std::size_t>(j), i);
        const sim::Pose& a = d.poses[t][i];
        const sim::Pose& b = d.poses[t][static_cast<std::size_t>(j)];
        EXPECT_LE(std::hypot(a.x - b.x, a.y - b.y), model.rab_range + 0.02)
            << "frame " << t << ": " << i << " heard " << j;
        ++links;
      }
    }
    // Foraging's score is the deliveries so far: it grows by the items dropped.
    EXPECT_EQ(d.score[t] - d.score[t - 1], dropped) << "frame " << t;
    deliveries += dropped;
  }
  EXPECT_EQ(static_cast<double>(deliveries), traced.score);
  EXPECT_GT(deliveries, 0);      // the run is not trivial: items were delivered,
  EXPECT_GT(links, 0);           // messages received,
  EXPECT_GT(states_seen[1], 0);  // and both states visited
  EXPECT_GT(states_seen[0], 0);
}

TEST(Trace, OfAGenomeHasNoStatesAndIsTheRun) {
  sim::Rng rng(5, 0);
  const evostick::Genome genome = evostick::random_genome(rng);
  const sim::Mission mission = sim::load_mission(testing::mission_path("aggregation"));
  const sim::Model model = sim::reference_model();
  const TracedRun traced = trace_genome(genome, mission, model, 9);
  EXPECT_EQ(traced.score, sim::run(mission, model, evostick::perceptron_factory(genome), 9).score);
  EXPECT_EQ(traced.trace["controller"]["kind"], "evostick");
  EXPECT_FALSE(traced.trace["frames"].contains("state"));
  EXPECT_FALSE(traced.trace["frames"].contains("carrying"));  // aggregation carries nothing
  const DecodedTrace d = decode_trace(traced.trace);
  EXPECT_TRUE(d.states.empty());
}

TEST(Trace, TextRoundTripsAndDescribesTheMission) {
  const fsm::Spec spec = grammar::parse(std::string_view(testing::kPa1));
  const sim::Mission mission = sim::load_mission(testing::mission_path("aggregation"));
  const TracedRun traced = trace_pfsm(spec, mission, sim::reference_model(), 2);
  const std::string text = trace_text(traced.trace);
  const json back = parse_trace(text, "t.json");
  EXPECT_EQ(back, traced.trace);
  EXPECT_EQ(trace_text(back), text);
  const json& m = back["mission"];
  EXPECT_EQ(m["arena"]["sides"], mission.arena_sides);
  EXPECT_EQ(m["spots"].size(), 2u);
  EXPECT_EQ(m["robot_radius"], 350);  // 0.035 m in 0.1 mm
  EXPECT_EQ(back["controller"]["states"].size(), 2u);
  EXPECT_EQ(back["controller"]["states"][0]["label"], "S0: Attraction\nalpha = 3");
  EXPECT_EQ(back["controller"]["transitions"][0]["label"], "Black floor\nbeta = 1");
  EXPECT_EQ(back["controller"]["pfsm"], grammar::format(spec));
  EXPECT_EQ(back["behaviours"][4]["colour"], "#009e73");
  // 250 s of 20 robots: well under 2 MB, as docs/trace.md promises (about 1 MB here).
  EXPECT_EQ(back["steps"], 2500);
  EXPECT_LT(text.size(), 1500000u) << text.size();
}

// A trace with one thing broken is refused with a line naming it.
TEST(Trace, BrokenTracesNameWhatIsWrong) {
  const fsm::Spec spec = grammar::parse(std::string_view("--nstates 1 --s0 1"));
  const sim::Mission mission = sim::load_mission(testing::mission_path("aggregation"));
  const json good = trace_pfsm(spec, mission, sim::reference_model(), 1).trace;
  const struct {
    std::function<void(json&)> breaks;
    const char* message;
  } cases[] = {
      {[](json& t) { t["format"] = "csv"; }, "format: expected \"automode-trace\""},
      {[](json& t) { t["version"] = 2; }, "version: this automode reads version 1"},
      {[](json& t) { t.erase("frames"); }, "trace: missing key \"frames\""},
      {[](json& t) { t["frames"]["x"].erase(0); }, "frames.x: expected an array of"},
      {[](json& t) { t["frames"]["y"][3] = 0.5; }, "frames[0] robot 3 y: expected an integer"},
      {[](json& t) { t["frames"]["state"][1] = "0"; }, "frames.state[1]: expected a string of 20"},
      {[](json& t) { t["frames"]["received"][2] = "x,,,,,,,,,,,,,,,,,,,"; },
       "frames.received[2] robot 0: 'x' is not a lowercase hexadecimal digit"},
      {[](json& t) { t["frames"]["received"][2] = "100000,,,,,,,,,,,,,,,,,,,"; },
       "frames.received[2] robot 0: names robot 20 of 20"},
      {[](json& t) { t["frames"]["received"][2] = ",,"; }, "expected 20 comma-separated fields"},
      {[](json& t) { t["controller"]["kind"] = "lua"; }, "controller.kind: expected pfsm or"},
      {[](json& t) { t["score"] = "high"; }, "score: expected a number"},
      {[](json& t) { t["control_step"] = 0; },
       "control_step: expected a positive number of seconds"},
      {[](json& t) { t["control_step"] = "0.1"; },
       "control_step: expected a positive number of seconds"},
      {[](json& t) { t.erase("control_step"); }, "trace: missing key \"control_step\""},
      {[](json& t) { t["quanta"]["position"] = 0.001; }, "quanta.position: expected 0.0001"},
      {[](json& t) { t["mission"].erase("arena"); }, "mission: missing key \"arena\""},
      {[](json& t) { t["frames"]["state"][4] = std::string(20, '1'); },
       "frames.state[4]: '1' is not a state of the PFSM"},
      {[](json& t) { t["frames"]["x"][5] = 18446744073709551615ULL; },
       "frames[0] robot 5 x: 18446744073709551615 is outside"},
      {[](json& t) { t["frames"]["received"][2] = "\n,,,,,,,,,,,,,,,,,,,"; },
       "robot 0: '\\x0a' is not a lowercase hexadecimal digit"},
      {[](json& t) { t["controller"]["states"][0]["behaviour"] = 6; },
       "controller.states[0].behaviour: 6 is outside [0, 5]"},
      {[](json& t) { t["behaviours"].erase(0); }, "behaviours: expected an array of 6"},
  };
  for (const auto& c : cases) {
    json t = good;
    c.breaks(t);
    try {
      parse_trace(trace_text(t), "t.json");
      ADD_FAILURE() << "accepted, expected: " << c.message;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("t.json: trace: ", 0), 0u) << e.what();
    }
  }
  EXPECT_THROW(parse_trace("{\"format\": ", "t.json"), Error);
}

TEST(Viewer, PageInlinesTheTraceAndNeedsNoNetwork) {
  const fsm::Spec spec = grammar::parse(std::string_view("--nstates 1 --s0 1"));
  sim::Mission mission = sim::load_mission(testing::mission_path("aggregation"));
  mission.name = "a</script><!--<script>";  // must neither end nor change the script element
  const json trace = trace_pfsm(spec, mission, sim::reference_model(), 1).trace;
  const std::string page = viewer_page(trace);
  EXPECT_EQ(page.find("/*AUTOMODE_TRACE*/"), std::string::npos);
  EXPECT_EQ(page.find("a</script>"), std::string::npos);
  EXPECT_NE(page.find("a\\u003c/script>\\u003c!--\\u003cscript>"), std::string::npos);
  // Nothing the browser would fetch: no external script, style, image or font.
  for (const char* fetch : {"src=\"http", "href=\"http", "url(http", "@import", "src=\"//"})
    EXPECT_EQ(page.find(fetch), std::string::npos) << fetch;
}

// --- the command line

std::vector<std::string> words(const std::string& text) { return grammar::split(text); }

TEST(ViewCli, RunTraceJsonGivesTheSameScoreAndViewWritesThePage) {
  const TempDir dir("view");
  const std::string mission = testing::mission_path("aggregation");
  std::vector<std::string> plain = {"run", "--mission", mission, "--seed", "4", "--fsm-config"};
  for (const std::string& w : words(testing::kPa1)) plain.push_back(w);
  std::vector<std::string> traced = plain;
  traced.insert(traced.begin() + 5, {"--trace", dir.file("t.json")});
  const auto a = run_cli(plain), b = run_cli(traced);
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
  const json trace = parse_trace(read_all(dir.file("t.json")), "t.json");
  EXPECT_EQ(trace["seed"], 4);

  const auto v = run_cli({"view", dir.file("t.json"), "-o", dir.file("page.html")});
  ASSERT_EQ(v.status, 0) << v.err;
  EXPECT_NE(v.err.find("view: wrote"), std::string::npos) << v.err;
  const std::string page = read_all(dir.file("page.html"));
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u) << page.substr(0, 40);

  // The same page straight from the run.
  std::vector<std::string> direct = {
      "view", "--mission", mission, "--seed", "4", "-o", dir.file("direct.html"), "--fsm-config"};
  for (const std::string& w : words(testing::kPa1)) direct.push_back(w);
  const auto w = run_cli(direct);
  ASSERT_EQ(w.status, 0) << w.err;
  EXPECT_EQ(read_all(dir.file("direct.html")), page);
}

TEST(ViewCli, EvostickRunTraceAndViewGenome) {
  const TempDir dir("view-genome");
  const std::string mission = testing::mission_path("aggregation");
  ASSERT_EQ(
      run_cli({"evostick", "random-genome", "--seed", "3", "--out", dir.file("g.txt")}).status, 0);
  const auto a = run_cli(
      {"evostick", "run", "--mission", mission, "--genome", dir.file("g.txt"), "--seed", "8"});
  const auto b = run_cli({"evostick", "run", "--mission", mission, "--genome", dir.file("g.txt"),
                          "--seed", "8", "--trace", dir.file("g.json")});
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_EQ(parse_trace(read_all(dir.file("g.json")), "g.json")["controller"]["kind"], "evostick");
  const auto v = run_cli({"view", "--mission", mission, "--seed", "8", "--genome",
                          dir.file("g.txt"), "-o", dir.file("g.html")});
  ASSERT_EQ(v.status, 0) << v.err;
  EXPECT_NE(read_all(dir.file("g.html")).find("\"kind\":\"evostick\""), std::string::npos);
}

TEST(ViewCli, BadInvocationsAreOneLineErrors) {
  const TempDir dir("view-bad");
  const std::string mission = testing::mission_path("aggregation");
  const std::string out = dir.file("o.html");
  std::ofstream(dir.file("bad.json")) << "{\"format\": \"automode-trace\"}";
  const struct {
    std::vector<std::string> args;
    std::string message;
  } cases[] = {
      {{"view", "--mission", mission, "--seed", "1"}, "--output is required"},
      {{"view", "-o", out}, "give a trace file, or --mission and --seed"},
      {{"view", "--mission", mission, "-o", out, "--fsm-config", "--nstates", "1", "--s0", "1"},
       "--seed is required with --mission"},
      {{"view", "--mission", mission, "--seed", "1", "-o", out},
       "give either a PFSM after --fsm-config or --genome"},
      {{"view", "--mission", mission, "--seed", "1", "-o", out, "--genome", "g.txt", "--fsm-config",
        "--nstates", "1", "--s0", "1"},
       "give either a PFSM after --fsm-config or --genome"},
      {{"view", dir.file("bad.json"), "--seed", "1", "-o", out}, "--seed simulates a run"},
      {{"view", dir.file("missing.json"), "-o", out}, "cannot open the trace (no such file)"},
      {{"view", dir.path(), "-o", out}, "is a directory, not a trace"},
      {{"view", "/dev/zero", "-o", out}, "not a regular file"},
      {{"view", dir.file("bad.json"), "-o", out}, "bad.json: trace: missing key \"version\""},
      {{"view", dir.file("bad.json"), "-o", dir.file("bad.json")},
       "view: --output " + dir.file("bad.json") +
           " is the file the trace argument reads: write it elsewhere"},
      {{"view", "--mission", mission, "--seed", "1", "-o", out, "--fsm-config", "--nstates", "9"},
       "nstates"},
      {{"run", "--mission", mission, "--seed", "1", "--runs", "2", "--trace", dir.file("t.json"),
        "--fsm-config", "--nstates", "1", "--s0", "1"},
       "--trace: needs a single run"},
      {{"evostick", "run", "--mission", mission, "--seed", "1", "--genome", "g.txt", "--trace",
        dir.file("t.csv")},
       "--trace: expected a FILE.json"},
  };
  for (const auto& c : cases) {
    const auto r = run_cli(c.args);
    EXPECT_TRUE(is_one_line_error(r, c.message)) << c.args[1];
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace automode::runner
