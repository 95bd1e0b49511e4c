// irace scenario files (docs/fuzzing.md lists every target) through race::parse_scenario and
// Scenario::validate, as `automode race --scenario` reads them; the file "lives" in a
// per-process scratch folder, so relative paths resolve there. A scenario that validates
// must hold the invariants validate() promises, and `.automode_timeout` reads as a number of
// seconds or is refused with RaceError. race::RaceError is the expected rejection.
#include <cmath>
#include <string>

#include "race/error.hpp"
#include "race/scenario.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace automode;
  static const std::string path = fuzz::scratch_dir() + "/scenario.txt";
  race::Scenario s;
  try {
    s = race::parse_scenario(std::string(fuzz::text_of(data, size)), path);
  } catch (const race::RaceError&) {
    return 0;
  }
  try {
    const auto timeout = race::extra_seconds(s, ".automode_timeout");
    fuzz::require(!timeout || (std::isfinite(*timeout) && *timeout >= 0.0), "scenario",
                  "a timeout that is not a number of seconds >= 0");
  } catch (const race::RaceError&) {
  }
  try {
    s.validate();
  } catch (const race::RaceError&) {
    return 0;
  }
  fuzz::require((s.max_experiments > 0) != (s.max_time > 0), "scenario",
                "validate() let both or neither budget through");
  fuzz::require(s.each_test >= 1 && s.first_test > 1 && s.first_test % s.each_test == 0,
                "scenario", "firstTest / eachTest out of range");
  fuzz::require(s.digits >= 1 && s.digits <= 15, "scenario", "digits out of 1..15");
  fuzz::require(s.confidence > 0.0 && s.confidence < 1.0, "scenario", "confidence out of (0, 1)");
  fuzz::require(!s.seed || (*s.seed >= 0 && *s.seed <= 2147483647), "scenario", "seed range");
  return 0;
}
