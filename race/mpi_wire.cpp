#include "race/mpi_wire.hpp"

#include <fmt/format.h>

#include <cstring>
#include <limits>
#include <type_traits>

#include "race/error.hpp"

namespace automode::race {
namespace {

// Appends fixed-size values (their bytes) and length-prefixed strings.
class Writer {
 public:
  template <typename T>
  void put(T value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&value);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  std::vector<char> take() { return std::move(bytes_); }

 private:
  std::vector<char> bytes_;
};

class Reader {
 public:
  explicit Reader(const std::vector<char>& bytes) : bytes_(bytes) {}
  template <typename T>
  T get() {
    need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  std::string get_string() {
    const auto size = get<std::uint64_t>();
    need(size);
    std::string s(bytes_.data() + at_, bytes_.data() + at_ + size);
    at_ += size;
    return s;
  }
  // A count of items of at least `item_bytes` each: refused when the message cannot hold
  // them, so a malformed count allocates nothing.
  std::size_t get_count(std::size_t item_bytes) {
    const auto n = get<std::uint64_t>();
    if (item_bytes > 0 && n > (bytes_.size() - at_) / item_bytes)
      throw RaceError(
          fmt::format("MPI message: {} items announced, {} bytes left", n, bytes_.size() - at_));
    return static_cast<std::size_t>(n);
  }
  void finish() const {
    if (at_ != bytes_.size())
      throw RaceError(fmt::format("MPI message: {} bytes left over", bytes_.size() - at_));
  }

 private:
  void need(std::size_t n) const {
    if (n > bytes_.size() - at_)
      throw RaceError(fmt::format("MPI message: truncated ({} bytes, {} more needed at {})",
                                  bytes_.size(), n, at_));
  }
  const std::vector<char>& bytes_;
  std::size_t at_ = 0;
};

void put_optional(Writer& w, const std::optional<double>& x) {
  w.put<std::uint8_t>(x ? 1 : 0);
  w.put<double>(x.value_or(0.0));
}
std::optional<double> get_optional(Reader& r) {
  const bool has = r.get<std::uint8_t>() != 0;
  const double x = r.get<double>();
  return has ? std::optional<double>(x) : std::nullopt;
}

}  // namespace

std::vector<char> encode_experiments(std::uint64_t chunk, const std::vector<Experiment>& batch,
                                     std::size_t first, std::size_t count) {
  Writer w;
  w.put<std::uint64_t>(chunk);
  w.put<std::uint64_t>(count);
  for (std::size_t k = first; k < first + count; ++k) {
    const Experiment& e = batch[k];
    w.put<std::int32_t>(e.configuration_id);
    w.put<std::int32_t>(e.instance_index);
    w.put_string(e.instance);
    w.put<std::uint32_t>(e.seed);
    w.put_string(e.command_line);
    w.put_string(e.configuration_label);
    w.put_string(e.instance_label);
    w.put<std::uint8_t>(e.known ? 1 : 0);
    put_optional(w, e.bound);
    w.put<std::uint8_t>(e.configuration != nullptr ? 1 : 0);
    if (e.configuration != nullptr) {
      w.put<std::uint64_t>(e.configuration->size());
      for (const Scalar& s : *e.configuration) {
        w.put<std::uint8_t>(s.na ? 1 : 0);
        w.put<double>(s.number);
        w.put_string(s.string);
      }
    }
  }
  return w.take();
}

std::vector<WireExperiment> decode_experiments(const std::vector<char>& bytes,
                                               std::uint64_t& chunk) {
  Reader r(bytes);
  chunk = r.get<std::uint64_t>();
  // The smallest experiment: ids, seed, four empty strings, flags and the bound.
  const std::size_t n = r.get_count(4 + 4 + 4 + 4 * 8 + 1 + 9 + 1);
  std::vector<WireExperiment> out(n);
  for (WireExperiment& w : out) {
    Experiment& e = w.experiment;
    e.configuration_id = r.get<std::int32_t>();
    e.instance_index = r.get<std::int32_t>();
    e.instance = r.get_string();
    e.seed = r.get<std::uint32_t>();
    e.command_line = r.get_string();
    e.configuration_label = r.get_string();
    e.instance_label = r.get_string();
    e.known = r.get<std::uint8_t>() != 0;
    e.bound = get_optional(r);
    w.has_configuration = r.get<std::uint8_t>() != 0;
    if (w.has_configuration) {
      w.configuration.resize(r.get_count(1 + 8 + 8));
      for (Scalar& s : w.configuration) {
        s.na = r.get<std::uint8_t>() != 0;
        s.number = r.get<double>();
        s.string = r.get_string();
      }
    }
  }
  r.finish();
  // Pointers into `out` only once it no longer moves.
  for (WireExperiment& w : out)
    w.experiment.configuration = w.has_configuration ? &w.configuration : nullptr;
  return out;
}

std::vector<char> encode_results(std::uint64_t chunk, const std::vector<Result>& results) {
  Writer w;
  w.put<std::uint64_t>(chunk);
  w.put<std::uint64_t>(results.size());
  for (const Result& result : results) {
    w.put<double>(result.cost);
    put_optional(w, result.time);
  }
  return w.take();
}

std::vector<Result> decode_results(const std::vector<char>& bytes, std::uint64_t& chunk) {
  Reader r(bytes);
  chunk = r.get<std::uint64_t>();
  std::vector<Result> results(r.get_count(8 + 1 + 8));
  for (Result& result : results) {
    result.cost = r.get<double>();
    result.time = get_optional(r);
  }
  r.finish();
  return results;
}

std::vector<char> encode_failure(std::uint64_t chunk, const std::string& message) {
  Writer w;
  w.put<std::uint64_t>(chunk);
  w.put_string(message);
  return w.take();
}

std::string decode_failure(const std::vector<char>& bytes, std::uint64_t& chunk) {
  Reader r(bytes);
  chunk = r.get<std::uint64_t>();
  std::string message = r.get_string();
  r.finish();
  return message;
}

}  // namespace automode::race
