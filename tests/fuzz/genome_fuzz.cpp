// EvoStick genome files (docs/fuzzing.md lists every target) through evostick::parse_genome, as
// read_genome reads them. A genome that parses must print (format_genome) to a line that
// parses to the same 50 weights, each in [-5, 5]. automode::Error is the expected rejection.
#include <cmath>
#include <string>

#include "evostick/genome.hpp"
#include "sim/error.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace automode;
  evostick::Genome genome;
  try {
    genome = evostick::parse_genome(fuzz::text_of(data, size), "fuzz");
  } catch (const Error&) {
    return 0;
  }
  for (const double w : genome) {
    fuzz::require(std::isfinite(w) && std::abs(w) <= evostick::kWeightBound, "genome",
                  "a weight outside [-5, 5] was accepted");
  }
  const std::string line = evostick::format_genome(genome);
  evostick::Genome again;
  try {
    again = evostick::parse_genome(line, "fuzz round trip");
  } catch (const Error& e) {
    fuzz::broken("genome", "a formatted genome does not parse: " + std::string(e.what()));
  }
  fuzz::require(again == genome, "genome", "'" + line + "' reads back to other weights");
  return 0;
}
