// irace forbidden files through race::parse_forbidden, against a fixed space with every
// parameter type, a condition and a dependent domain (kSpace below). A file that parses must
// evaluate on sampled configurations (TRUE, FALSE or NA; RaceError for an expression R also
// refuses, such as "a" + 1), and a configuration it forbids must never come out of
// sample_uniform. race::RaceError is the expected rejection. docs/fuzzing.md lists every target.
#include <string>

#include "race/error.hpp"
#include "race/parameters.hpp"
#include "race/random.hpp"
#include "race/sampler.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

constexpr const char* kSpace = R"(
algo  "--algo "  c     (acs, as, mmas, "b c")
lvl   "--lvl "   o     (low, mid, high)
alpha "--alpha " r     (0, 5)
beta  "--beta "  r,log (0.01, 10)
ants  "--ants "  i     (1, 10) | algo != "as"
top   "--top "   i     (0, "ants - 1") | algo == "mmas"
q     "--q "     i,log (1, 1000)
fix   "--fix "   c     (1)
)";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace automode;
  static const race::ParameterSpace space = race::parse_parameters(kSpace, "space.txt");
  race::Forbidden forbidden;
  try {
    forbidden = race::parse_forbidden(fuzz::text_of(data, size), "fuzz-forbidden.txt", space);
  } catch (const race::RaceError&) {
    return 0;
  }
  for (const auto& rule : forbidden.rules()) {
    fuzz::require(rule.line >= 1 && !rule.expression.empty(), "forbidden", "a rule without line");
    for (const std::string& name : rule.expression.variables()) {
      fuzz::require(space.find(name).has_value(), "forbidden", "a rule names '" + name + "'");
    }
  }
  race::Random rng(1);
  for (int i = 0; i < 4; ++i) {
    try {
      const race::Configuration c = race::sample_uniform(space, race::Forbidden{}, rng);
      (void)forbidden.is_forbidden(space, c);
    } catch (const race::RaceError&) {
      return 0;  // an expression R refuses to evaluate
    }
  }
  try {
    race::Random again(2);
    const race::Configuration c = race::sample_uniform(space, forbidden, again);
    fuzz::require(!forbidden.is_forbidden(space, c), "forbidden",
                  "sample_uniform returned a forbidden configuration");
  } catch (const race::RaceError&) {
    // everything forbidden (too many retries) or an evaluation error
  }
  return 0;
}
