// The MPI evaluator's messages (race/mpi_wire.hpp): what leaves rank 0 arrives whole, every bit
// of a cost included, and a damaged message is refused rather than read past its end.
#include "race/mpi_wire.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "race/error.hpp"

namespace automode::race {
namespace {

std::vector<Experiment> sample_batch(const std::vector<Configuration>& configurations) {
  std::vector<Experiment> batch(3);
  batch[0].configuration_id = 7;
  batch[0].instance_index = 2;
  batch[0].instance = "missions/aggregation.toml";
  batch[0].seed = 2147483647u;
  batch[0].configuration = &configurations[0];
  batch[0].command_line = "--nstates 1 --s0 0";
  batch[1].configuration_id = 8;
  batch[1].instance_index = 1;
  batch[1].instance = "";
  batch[1].seed = 1;
  batch[1].configuration_label = "testConfig1";
  batch[1].instance_label = "1t";
  batch[1].known = true;
  batch[1].bound = 12.5;
  batch[1].command_line = std::string("a\0b\n", 4);  // any byte travels
  batch[2].configuration_id = 9;
  batch[2].configuration = &configurations[1];
  return batch;
}

TEST(MpiWire, ExperimentsArriveWholeWithTheirConfigurations) {
  std::vector<Configuration> configurations(2);
  configurations[0] = {Scalar{false, 0.1 + 0.2, ""}, Scalar{true, 0.0, ""},
                       Scalar{false, 0.0, "wander"}};
  configurations[1] = {};
  const std::vector<Experiment> batch = sample_batch(configurations);
  std::uint64_t chunk = 0;
  // The chunk of experiments 1 and 2 only.
  const std::vector<WireExperiment> got =
      decode_experiments(encode_experiments(41, batch, 1, 2), chunk);
  EXPECT_EQ(chunk, 41u);
  ASSERT_EQ(got.size(), 2u);
  const Experiment& a = got[0].experiment;
  EXPECT_EQ(a.configuration_id, 8);
  EXPECT_EQ(a.instance_index, 1);
  EXPECT_EQ(a.instance, "");
  EXPECT_EQ(a.seed, 1u);
  EXPECT_EQ(a.configuration_label, "testConfig1");
  EXPECT_EQ(a.instance_label, "1t");
  EXPECT_TRUE(a.known);
  ASSERT_TRUE(a.bound.has_value());
  EXPECT_EQ(*a.bound, 12.5);
  EXPECT_EQ(a.command_line, std::string("a\0b\n", 4));
  EXPECT_EQ(a.configuration, nullptr);
  const Experiment& b = got[1].experiment;
  EXPECT_EQ(b.configuration_id, 9);
  EXPECT_FALSE(b.known);
  EXPECT_FALSE(b.bound.has_value());
  ASSERT_NE(b.configuration, nullptr);
  EXPECT_EQ(b.configuration, &got[1].configuration);
  EXPECT_TRUE(b.configuration->empty());

  const std::vector<WireExperiment> first =
      decode_experiments(encode_experiments(0, batch, 0, 1), chunk);
  ASSERT_EQ(first.size(), 1u);
  ASSERT_NE(first[0].experiment.configuration, nullptr);
  const Configuration& c = *first[0].experiment.configuration;
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].number, 0.1 + 0.2);  // bit for bit, not as printed
  EXPECT_FALSE(c[0].na);
  EXPECT_TRUE(c[1].na);
  EXPECT_EQ(c[2].string, "wander");
  EXPECT_EQ(first[0].experiment.seed, 2147483647u);
}

TEST(MpiWire, ResultsKeepInfinitiesNanAndTheirTimes) {
  const std::vector<Result> results = {{-0.85, std::nullopt},
                                       {std::numeric_limits<double>::infinity(), 3.25},
                                       {-std::numeric_limits<double>::infinity(), 0.0},
                                       {std::numeric_limits<double>::quiet_NaN(), std::nullopt},
                                       {-0.0, 1e-300}};
  std::uint64_t chunk = 0;
  const std::vector<Result> got = decode_results(encode_results(5, results), chunk);
  EXPECT_EQ(chunk, 5u);
  ASSERT_EQ(got.size(), results.size());
  for (std::size_t k = 0; k < results.size(); ++k) {
    EXPECT_EQ(std::memcmp(&got[k].cost, &results[k].cost, sizeof(double)), 0) << k;
    EXPECT_EQ(got[k].time, results[k].time) << k;
  }
  EXPECT_TRUE(std::signbit(got[4].cost));
}

TEST(MpiWire, FailuresCarryTheirText) {
  std::uint64_t chunk = 0;
  EXPECT_EQ(decode_failure(encode_failure(9, "target-runner failed: exit 3"), chunk),
            "target-runner failed: exit 3");
  EXPECT_EQ(chunk, 9u);
}

TEST(MpiWire, DamagedMessagesAreRefused) {
  std::vector<Configuration> configurations(2);
  configurations[0] = {Scalar{false, 1.0, ""}};
  const std::vector<Experiment> batch = sample_batch(configurations);
  const std::vector<char> whole = encode_experiments(1, batch, 0, 3);
  std::uint64_t chunk = 0;
  // Every truncation, and one byte too many.
  for (std::size_t n = 0; n < whole.size(); ++n) {
    const std::vector<char> cut(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(n));
    EXPECT_THROW(decode_experiments(cut, chunk), RaceError) << n;
  }
  std::vector<char> longer = whole;
  longer.push_back(0);
  EXPECT_THROW(decode_experiments(longer, chunk), RaceError);
  // A count beyond what the message holds allocates nothing and is refused.
  std::vector<char> huge = encode_results(1, {});
  huge[8] = static_cast<char>(0xff);
  huge[15] = static_cast<char>(0x7f);
  try {
    decode_results(huge, chunk);
    ADD_FAILURE() << "accepted";
  } catch (const RaceError& e) {
    EXPECT_NE(std::string(e.what()).find("MPI message: "), std::string::npos) << e.what();
  }
  const std::vector<char> results = encode_results(2, {{1.0, 2.0}});
  for (std::size_t n = 0; n < results.size(); ++n) {
    const std::vector<char> cut(results.begin(), results.begin() + static_cast<std::ptrdiff_t>(n));
    EXPECT_THROW(decode_results(cut, chunk), RaceError) << n;
  }
}

}  // namespace
}  // namespace automode::race
