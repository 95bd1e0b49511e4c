// race/progress: the durations and the ETA of automode race's progress lines.
#include "race/progress.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace automode::race {
namespace {

TEST(DurationText, SecondsMinutesHours) {
  EXPECT_EQ(duration_text(0), "0.0s");
  EXPECT_EQ(duration_text(4.24), "4.2s");
  EXPECT_EQ(duration_text(9.94), "9.9s");
  EXPECT_EQ(duration_text(9.96), "10s");
  EXPECT_EQ(duration_text(42.4), "42s");
  EXPECT_EQ(duration_text(59.6), "1m00s");  // rounded before choosing the unit
  EXPECT_EQ(duration_text(83), "1m23s");
  EXPECT_EQ(duration_text(3599.4), "59m59s");
  EXPECT_EQ(duration_text(3600), "1h00m");
  EXPECT_EQ(duration_text(7530), "2h05m");
  EXPECT_EQ(duration_text(100 * 3600.0 + 59), "100h00m");
  EXPECT_EQ(duration_text(std::nan("")), "?");
  EXPECT_EQ(duration_text(std::numeric_limits<double>::infinity()), "?");
  EXPECT_EQ(duration_text(-1), "?");
}

TEST(EtaSeconds, ElapsedPerExperimentRunTimesWhatRemains) {
  EXPECT_DOUBLE_EQ(eta_seconds(10.0, 100, 830), 83.0);
  EXPECT_EQ(duration_text(eta_seconds(10.0, 100, 830)), "1m23s");
  // Experiments answered from a journal do not count as run: a resumed run that has run
  // 50 in 5 s, with 900 left, needs 90 s, however many the journal answered.
  EXPECT_DOUBLE_EQ(eta_seconds(5.0, 50, 900), 90.0);
  EXPECT_EQ(eta_seconds(5.0, 50, 0), 0.0);
  EXPECT_EQ(eta_seconds(5.0, 50, -3), 0.0);
  EXPECT_TRUE(std::isnan(eta_seconds(0.5, 0, 100)));
  EXPECT_EQ(duration_text(eta_seconds(0.5, 0, 100)), "?");
}

}  // namespace
}  // namespace automode::race
