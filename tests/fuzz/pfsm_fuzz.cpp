// The PFSM string (docs/fuzzing.md lists every target) through grammar::parse, as `automode run --fsm-config`
// reads it. A string that parses must format to a canonical string that parses back to the
// same machine, and formatting is idempotent. automode::Error is the expected rejection.
#include <string>

#include "grammar/codec.hpp"
#include "sim/error.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace automode;
  const std::string_view text = fuzz::text_of(data, size);
  fsm::Spec spec;
  try {
    spec = grammar::parse(text);
  } catch (const Error&) {
    return 0;
  }
  std::string canonical;
  try {
    canonical = grammar::format(spec);
  } catch (const Error& e) {
    fuzz::broken("pfsm", std::string("a parsed machine does not format: ") + e.what());
  }
  fsm::Spec again;
  try {
    again = grammar::parse(canonical);
  } catch (const Error& e) {
    fuzz::broken("pfsm", "the canonical string '" + canonical + "' does not parse: " + e.what());
  }
  fuzz::require(again == spec, "pfsm", "'" + canonical + "' parses to another machine");
  fuzz::require(grammar::format(again) == canonical, "pfsm", "format is not idempotent");
  return 0;
}
