// Inputs the fuzz targets of tests/fuzz found (docs/fuzzing.md): each must get the loader's
// one-line automode::Error.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "sim/error.hpp"
#include "sim/mission.hpp"
#include "sim/model.hpp"
#include "tests/support/temp_dir.hpp"

namespace automode::sim {
namespace {

struct VotesCase {
  const char* votes;
  bool accepted;
};

void PrintTo(const VotesCase& c, std::ostream* os) { *os << c.votes; }

class GroundVotesRange : public ::testing::TestWithParam<VotesCase> {};

// The reference model's ground_window is 5, so ground_votes must be in [0, 15). The value
// was cast to int before the check, so 2^32 + 1 became 1 and passed.
TEST_P(GroundVotesRange, IsCheckedBeforeTheCast) {
  automode::testing::TempDir dir("ground-votes");
  const std::string path = dir.file("model.toml");
  std::ofstream(path) << "inherit = \"" << reference_model_path() << "\"\n"
                      << "[reference_model]\nground_votes = " << GetParam().votes << "\n";
  std::string error = "(accepted)";
  try {
    load_model(path);
  } catch (const Error& e) {
    error = e.what();
  }
  if (GetParam().accepted) {
    EXPECT_EQ(error, "(accepted)");
  } else {
    EXPECT_EQ(error, path + ": reference_model.ground_votes: must be in [0, 3 x ground_window)");
  }
}

INSTANTIATE_TEST_SUITE_P(FuzzRegressions, GroundVotesRange,
                         ::testing::Values(VotesCase{"14", true}, VotesCase{"15", false},
                                           VotesCase{"4294967297", false},
                                           VotesCase{"4294967310", false},
                                           VotesCase{"-4294967295", false},
                                           VotesCase{"8589934595", false},
                                           VotesCase{"-1", false}));

// The mission fuzzer's eighth round (tests/fuzz/crashes/mission/crash-ffcc1f8c...): a mutated
// aggregation.toml with `side = 1e308`, whose apothem (side / (2 tan(pi/12))) is infinite, was
// accepted; lengths are now at most 10^4 m (docs/missions.md).
TEST(FuzzRegressions, MissionOfInfiniteApothemIsRefused) {
  const std::string input =
      std::string(AUTOMODE_SOURCE_DIR) +
      "/tests/fuzz/crashes/mission/crash-ffcc1f8c250dbf98fc12b4d98957d66fb89e4b91";
  std::string error = "(accepted)";
  try {
    load_mission(input);
  } catch (const Error& e) {
    error = e.what();
  }
  EXPECT_EQ(error, input + ": arena.side: must be at most 10^4 m, got 1e+308");
}

}  // namespace
}  // namespace automode::sim
