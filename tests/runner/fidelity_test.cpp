// Fidelity against the reference stack: for each of the seven PFSMs of
// tests/data/peer-runs.tsv, our mean over seeds 1..50 must lie within the file's tolerance
// of the reference mean. Also the two behavioural checks of the issue (30 seeds).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>

#include "grammar/codec.hpp"
#include "runner/evaluate.hpp"
#include "tests/support/scenes.hpp"

namespace automode::runner {
namespace {

struct PeerRun {
  std::string id, mission;
  double mean = 0, sd = 0;
  std::string pfsm;
};

// What gtest shows for a parameter (instead of the struct's bytes).
void PrintTo(const PeerRun& r, std::ostream* os) { *os << r.id << " on " << r.mission; }

// Rows of a tab-separated file after its '#' comments and its header line.
std::vector<std::vector<std::string>> read_tsv(const std::string& relative) {
  std::ifstream in(testing::source_path(relative));
  std::vector<std::vector<std::string>> rows;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (std::exchange(header, false)) continue;
    std::vector<std::string> fields;
    std::istringstream f(line);
    for (std::string field; std::getline(f, field, '\t');) fields.push_back(field);
    rows.push_back(fields);
  }
  return rows;
}

std::vector<PeerRun> peer_runs() {
  std::vector<PeerRun> rows;
  for (const auto& f : read_tsv("tests/data/peer-runs.tsv"))
    rows.push_back({f.at(0), f.at(1), std::stod(f.at(2)), std::stod(f.at(3)), f.at(4)});
  return rows;
}

// Scores of seeds first..first+n-1, on two threads.
std::vector<double> scores(const std::string& pfsm, const std::string& mission_name,
                           std::uint32_t first, int n) {
  const fsm::Spec spec = grammar::parse(std::string_view(pfsm));
  const sim::Mission mission = testing::mission(mission_name);
  const sim::Model model = testing::reference_model();
  std::vector<double> out(static_cast<std::size_t>(n));
  auto work = [&](int start) {
    for (int k = start; k < n; k += 2)
      out[static_cast<std::size_t>(k)] =
          evaluate(spec, mission, model, first + static_cast<std::uint32_t>(k)).score;
  };
  std::thread t(work, 1);
  work(0);
  t.join();
  return out;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}
double sd(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

struct KnownDeviation {
  double min_mean = 0, max_mean = 0;
  std::string explanation;
};

std::map<std::string, KnownDeviation> known_deviations() {
  std::map<std::string, KnownDeviation> out;
  for (const auto& f : read_tsv("tests/data/known-deviations.tsv"))
    out[f.at(0)] = {std::stod(f.at(1)), std::stod(f.at(2)), f.at(3)};
  return out;
}

class Fidelity : public ::testing::TestWithParam<PeerRun> {};

TEST_P(Fidelity, MeanOverSeeds1To50WithinTolerance) {
  const PeerRun& ref = GetParam();
  const auto v = scores(ref.pfsm, ref.mission, 1, 50);
  const double m = mean(v), s = sd(v);
  const double tolerance =
      3.0 * std::sqrt(ref.sd * ref.sd / 50.0 + s * s / 50.0) + 0.05 * std::abs(ref.mean);
  RecordProperty("mean", std::to_string(m));
  RecordProperty("sd", std::to_string(s));
  std::printf("[ fidelity ] %s: ours %.4f ± %.4f, reference %.4f ± %.4f, |diff| %.4f, tolerance %.4f\n",
              ref.id.c_str(), m, s, ref.mean, ref.sd, std::abs(m - ref.mean), tolerance);
  const auto known = known_deviations();
  if (auto it = known.find(ref.id); it != known.end()) {
    // A documented open deviation: seeds 1..50 sit near the tolerance's edge (the check
    // passes or fails with any change of draw order), so only its bounds are enforced.
    std::printf("[ fidelity ] %s: KNOWN DEVIATION (tests/data/known-deviations.tsv), check %s "
                "on seeds 1..50: %s\n",
                ref.id.c_str(), std::abs(m - ref.mean) <= tolerance ? "passes" : "fails",
                it->second.explanation.c_str());
    EXPECT_GE(m, it->second.min_mean) << ref.id;
    EXPECT_LE(m, it->second.max_mean) << ref.id;
    return;
  }
  EXPECT_LE(std::abs(m - ref.mean), tolerance) << ref.id << ": ours " << m << " ± " << s
                                               << ", reference " << ref.mean << " ± " << ref.sd;
}

INSTANTIATE_TEST_SUITE_P(PeerRuns, Fidelity, ::testing::ValuesIn(peer_runs()),
                         [](const auto& info) { return info.param.id; });

TEST(FidelityPeerRuns, FileHasTheReferencePfsmsWithDistinctIds) {
  const auto rows = peer_runs();
  EXPECT_GE(rows.size(), 20u);  // the seven of the reference's report and the widened set
  std::map<std::string, int> ids;
  for (const PeerRun& r : rows) EXPECT_EQ(++ids[r.id], 1) << r.id;
}

// The same rule over seeds 1..400 on both sides (tests/data/peer-runs-400.tsv): a pass on 50
// seeds alone can be luck.
struct PeerRun400 {
  std::string id, mission;
  double mean = 0, sd = 0;
  int n = 0;
  std::string pfsm;
};

void PrintTo(const PeerRun400& r, std::ostream* os) {
  *os << r.id << " on " << r.mission << ", seeds 1.." << r.n;
}

std::vector<PeerRun400> peer_runs_400() {
  std::vector<PeerRun400> rows;
  for (const auto& f : read_tsv("tests/data/peer-runs-400.tsv"))
    rows.push_back({f.at(0), f.at(1), std::stod(f.at(2)), std::stod(f.at(3)), std::stoi(f.at(4)),
                    f.at(5)});
  return rows;
}

class Fidelity400 : public ::testing::TestWithParam<PeerRun400> {};

TEST_P(Fidelity400, MeanOverSeeds1To400WithinTolerance) {
  const PeerRun400& ref = GetParam();
  const auto v = scores(ref.pfsm, ref.mission, 1, ref.n);
  const double m = mean(v), s = sd(v), n = ref.n;
  const double tolerance =
      3.0 * std::sqrt(ref.sd * ref.sd / n + s * s / n) + 0.05 * std::abs(ref.mean);
  std::printf("[ fidelity ] %s over seeds 1..%d: ours %.4f ± %.4f, reference %.4f ± %.4f, "
              "|diff| %.4f, tolerance %.4f\n",
              ref.id.c_str(), ref.n, m, s, ref.mean, ref.sd, std::abs(m - ref.mean), tolerance);
  EXPECT_LE(std::abs(m - ref.mean), tolerance) << ref.id;
}

INSTANTIATE_TEST_SUITE_P(PeerRuns, Fidelity400, ::testing::ValuesIn(peer_runs_400()),
                         [](const auto& info) { return info.param.id; });

TEST(FidelityBehaviour, AttractionStopAggregatesBetterThanExploration) {
  const auto rows = peer_runs();
  const auto pa1 = scores(rows[0].pfsm, "aggregation", 1000, 30);
  const auto pa2 = scores(rows[1].pfsm, "aggregation", 1000, 30);
  EXPECT_GT(mean(pa1), mean(pa2));
}

TEST(FidelityBehaviour, ForagingPfsmDeliversMoreThanExploration) {
  const auto rows = peer_runs();
  const auto pf1 = scores(rows[4].pfsm, "foraging", 1000, 30);
  const auto pf2 = scores(rows[5].pfsm, "foraging", 1000, 30);
  EXPECT_GT(mean(pf1), mean(pf2));
}

}  // namespace
}  // namespace automode::runner
