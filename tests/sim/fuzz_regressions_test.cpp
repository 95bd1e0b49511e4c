// Inputs found while writing the fuzz targets of tests/fuzz (docs/fuzzing.md): each must get
// the loader's one-line automode::Error.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "sim/error.hpp"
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

}  // namespace
}  // namespace automode::sim
