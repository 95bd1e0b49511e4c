// R data files (.Rdata: irace logs, docs/race.md "The irace log") through race::rdata::read_rdata,
// as `automode ablation` reads them. What reads without an opaque value (an environment, a
// function) is written again with race::rdata::rdata_file and read back: the second reading
// must write the same bytes as the first. std::runtime_error is the expected rejection.
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "race/r_data.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

bool has_opaque(const automode::race::rdata::Value& v) {
  if (v.type == automode::race::rdata::Type::kOpaque) return true;
  for (const auto& item : v.items)
    if (has_opaque(item)) return true;
  for (const auto& [name, value] : v.attributes)
    if (has_opaque(value)) return true;
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace automode::race::rdata;
  namespace fuzz = automode::fuzz;
  std::vector<std::pair<std::string, Value>> objects;
  try {
    objects = read_rdata(fuzz::text_of(data, size));
  } catch (const std::runtime_error&) {
    return 0;
  }
  for (const auto& [name, value] : objects)
    if (has_opaque(value)) return 0;
  std::string first;
  try {
    first = rdata_file(objects);
  } catch (const std::invalid_argument&) {
    return 0;  // a shape the writer refuses (a call without a function, ...)
  } catch (const std::length_error&) {
    return 0;
  }
  const std::string second = rdata_file(read_rdata(first));
  fuzz::require(first == second, "rdata", "written, read and written again, the bytes differ");
  return 0;
}
