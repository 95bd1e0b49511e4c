#include "base/numbers.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace automode::base {

namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_hex_digit(char c) {
  return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? char(c - 'A' + 'a') : c; };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

// Consumes digits (as `digit` says) from the front of `s`; returns how many.
std::size_t take_digits(std::string_view& s, bool (*digit)(char)) {
  std::size_t n = 0;
  while (n < s.size() && digit(s[n])) ++n;
  s.remove_prefix(n);
  return n;
}

// [eE|pP][+-]?[0-9]+ as the whole of `s`; `markers` names the exponent letters.
bool is_exponent(std::string_view s, std::string_view markers) {
  if (s.empty() || markers.find(s.front()) == std::string_view::npos) return false;
  s.remove_prefix(1);
  if (!s.empty() && (s.front() == '+' || s.front() == '-')) s.remove_prefix(1);
  return take_digits(s, is_digit) > 0 && s.empty();
}

// R's decimal literal without a sign: [0-9]+ '.'? [0-9]* or '.' [0-9]+, then an optional
// exponent.
bool is_r_decimal(std::string_view s) {
  std::size_t digits = take_digits(s, is_digit);
  if (!s.empty() && s.front() == '.') {
    s.remove_prefix(1);
    digits += take_digits(s, is_digit);
  }
  return digits > 0 && (s.empty() || is_exponent(s, "eE"));
}

// R's hexadecimal literal after "0x": hex digits, and a fraction only before a binary
// exponent ("0x1.8p1"; R's parser refuses "0x1.8").
bool is_r_hex_body(std::string_view s) {
  std::size_t digits = take_digits(s, is_hex_digit);
  bool fraction = false;
  if (!s.empty() && s.front() == '.') {
    s.remove_prefix(1);
    digits += take_digits(s, is_hex_digit);
    fraction = true;
  }
  if (digits == 0) return false;
  if (s.empty()) return !fraction;
  return is_exponent(s, "pP");
}

// The value of validated text; beyond the doubles it is +-Inf, below them 0 (as strtod,
// which R uses, gives).
double value_of(std::string_view text, std::chars_format format) {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value, format);
  if (ec == std::errc::result_out_of_range) {
    std::string s(text);
    if (format == std::chars_format::hex) s.insert(0, "0x");
    return std::strtod(s.c_str(), nullptr);
  }
  return value;
}

// A sign R applies in front of a literal.
bool take_sign(std::string_view& text) {
  if (!text.empty() && (text.front() == '-' || text.front() == '+')) {
    const bool negative = text.front() == '-';
    text.remove_prefix(1);
    return negative;
  }
  return false;
}

std::optional<double> r_unsigned(std::string_view body) {
  if (body == "Inf") return std::numeric_limits<double>::infinity();
  if (body == "NaN") return std::numeric_limits<double>::quiet_NaN();
  if (body.size() > 2 && body[0] == '0' && (body[1] == 'x' || body[1] == 'X')) {
    const std::string_view hex = body.substr(2);
    if (!is_r_hex_body(hex)) return std::nullopt;
    return value_of(hex, std::chars_format::hex);
  }
  if (!is_r_decimal(body)) return std::nullopt;
  return value_of(body, std::chars_format::general);
}

// A bound as a message shows it: whole numbers as integers, Inf as R writes it.
std::string bound_text(double x) {
  if (std::isinf(x)) return x > 0 ? "Inf" : "-Inf";
  if (x == std::floor(x) && std::fabs(x) < 1e15) return fmt::format("{}", std::int64_t(x));
  return fmt::format("{}", x);
}

std::string out_of_range(std::string_view source, std::string_view text, std::string_view lo,
                         std::string_view hi) {
  return fmt::format("{}: {} out of range [{}, {}]", source, text, lo, hi);
}

std::string not_a(std::string_view source, std::string_view text, std::string_view what) {
  return fmt::format("{}: {} is not {}", source, quoted(text), what);
}

}  // namespace

std::optional<double> parse_r_number(std::string_view text) {
  const bool negative = take_sign(text);
  const auto value = r_unsigned(text);
  if (!value) return std::nullopt;
  return negative ? -*value : *value;
}

std::optional<double> parse_r_as_numeric(std::string_view text) {
  std::string_view body = text;
  const bool negative = take_sign(body);
  const double inf = std::numeric_limits<double>::infinity();
  if (iequals(body, "inf") || iequals(body, "infinity")) return negative ? -inf : inf;
  if (iequals(body, "nan")) return std::numeric_limits<double>::quiet_NaN();
  return parse_r_number(text);
}

bool is_our_integer(std::string_view text, bool negative_allowed) {
  if (negative_allowed && !text.empty() && text.front() == '-') {
    text.remove_prefix(1);
    if (text == "0") return false;  // "-0"
  }
  if (text.empty() || !is_digit(text.front())) return false;
  if (text.front() == '0') return text.size() == 1;
  std::string_view rest = text;
  take_digits(rest, is_digit);
  return rest.empty();
}

bool is_our_real(std::string_view text) {
  if (!text.empty() && text.front() == '-') text.remove_prefix(1);
  if (text.empty() || !is_digit(text.front())) return false;
  if (text.front() == '0') {
    text.remove_prefix(1);
  } else {
    take_digits(text, is_digit);
  }
  if (!text.empty() && text.front() == '.') {
    text.remove_prefix(1);
    if (take_digits(text, is_digit) == 0) return false;
  }
  return text.empty() || is_exponent(text, "eE");
}

Parsed<std::int64_t> parse_integer(std::string_view text, Grammar grammar, std::int64_t lo,
                                   std::int64_t hi, std::string_view source,
                                   bool negative_allowed) {
  Parsed<std::int64_t> out;
  const std::string range_lo = fmt::format("{}", lo), range_hi = fmt::format("{}", hi);
  if (grammar == Grammar::kOurs) {
    if (!is_our_integer(text, negative_allowed)) {
      out.error = not_a(source, text, "an integer");
      return out;
    }
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || v < lo || v > hi) {
      out.error = out_of_range(source, text, range_lo, range_hi);
      return out;
    }
    out.value = v;
    return out;
  }
  const auto d = parse_r_number(text);
  if (!d || std::isnan(*d)) {
    out.error = not_a(source, text, "an integer");
    return out;
  }
  if (std::isfinite(*d) && *d != std::floor(*d)) {
    out.error = not_a(source, text, "an integer");
    return out;
  }
  // 2^63 is the first double beyond int64; compare before converting.
  if (!(*d >= -9223372036854775808.0 && *d < 9223372036854775808.0) ||
      static_cast<std::int64_t>(*d) < lo || static_cast<std::int64_t>(*d) > hi) {
    out.error = out_of_range(source, text, range_lo, range_hi);
    return out;
  }
  out.value = static_cast<std::int64_t>(*d);
  return out;
}

Parsed<double> parse_real(std::string_view text, Grammar grammar, double lo, double hi,
                          std::string_view source) {
  Parsed<double> out;
  double v = 0.0;
  if (grammar == Grammar::kOurs) {
    if (!is_our_real(text)) {
      out.error = not_a(source, text, "a number");
      return out;
    }
    v = value_of(text, std::chars_format::general);
  } else {
    const auto d = parse_r_number(text);
    if (!d) {
      out.error = not_a(source, text, "a number");
      return out;
    }
    // "1e309" is Inf in R too, but the user wrote a number: out of range, as below.
    const bool literal_inf = text.ends_with("Inf");
    if (std::isnan(*d) || literal_inf) {
      out.error = not_a(source, text, "a finite number");
      return out;
    }
    v = *d;
  }
  if (!std::isfinite(v) || v < lo || v > hi) {
    out.error = out_of_range(source, text, bound_text(lo), bound_text(hi));
    return out;
  }
  out.value = v + 0.0;  // -0 reads as 0, so equal texts give equal values
  return out;
}

namespace {

// Appends `ch` to `out`, a control character escaped (\n, \r, \t, else \xNN).
void append_escaped(std::string& out, char ch) {
  const auto c = static_cast<unsigned char>(ch);
  if (ch == '\n') {
    out += "\\n";
  } else if (ch == '\r') {
    out += "\\r";
  } else if (ch == '\t') {
    out += "\\t";
  } else if (c < 0x20 || c == 0x7f) {
    out += fmt::format("\\x{:02x}", c);
  } else {
    out += ch;
  }
}

}  // namespace

std::string quoted(std::string_view text) {
  std::string out = "\"";
  for (const char ch : text) {
    if (ch == '"' || ch == '\\') out += '\\';
    append_escaped(out, ch);
  }
  out += '"';
  return out;
}

std::string shortest(double v) { return v == 0.0 ? "0" : fmt::format("{}", v); }

std::string one_line(std::string_view text) {
  std::string out;
  for (const char ch : text) append_escaped(out, ch);
  return out;
}

}  // namespace automode::base
