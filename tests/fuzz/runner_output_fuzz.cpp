// What a target-runner prints (docs/target-runners.md) through race::parse_runner_output,
// with and without a required time, and through race::parse_time_only_output (a runner whose
// cost a targetEvaluator gives), and every whitespace-separated token through
// race::parse_r_number, the R number grammar of that output. A result must be a cost that is
// not NaN, and a time (when present) >= the minimum measurable time; parse_r_number must
// agree with race::r_parse_number (as.numeric in R expressions) on every number it reads.
// race::RaceError is the expected rejection.
#include <cmath>
#include <string>

#include "race/error.hpp"
#include "race/expression.hpp"
#include "race/process_evaluator.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

void check_result(const automode::race::Result& r, bool require_time) {
  using automode::fuzz::require;
  require(!std::isnan(r.cost), "runner_output", "a NaN cost was accepted");
  if (require_time) require(r.time.has_value(), "runner_output", "required time missing");
  if (r.time) require(*r.time >= 0.01, "runner_output", "a time below the minimum");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace automode;
  const std::string_view text = fuzz::text_of(data, size);
  for (const bool require_time : {false, true}) {
    try {
      check_result(race::parse_runner_output(text, require_time, 0.01), require_time);
    } catch (const race::RaceError&) {
    }
  }
  // The runner's output when a targetEvaluator scores: no cost, and a finite time if any.
  try {
    const race::Result r = race::parse_time_only_output(text, 0.01);
    fuzz::require(std::isnan(r.cost), "runner_output", "a time-only output gave a cost");
    if (r.time)
      fuzz::require(std::isfinite(*r.time) && *r.time >= 0.01, "runner_output",
                    "a time-only output gave a time that is not finite or below the minimum");
  } catch (const race::RaceError&) {
  }
  for (const std::string& token : race::split_words(text)) {
    const auto ours = race::parse_r_number(token);
    if (!ours) continue;
    double theirs = 0.0;
    fuzz::require(race::r_parse_number(token, theirs), "runner_output",
                  "'" + race::escape_control_characters(token) +
                      "' is a number to parse_r_number but not to r_parse_number");
    fuzz::require(theirs == *ours, "runner_output",
                  "'" + race::escape_control_characters(token) + "' reads as two numbers");
  }
  return 0;
}
