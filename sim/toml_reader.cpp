#include "sim/toml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "base/files.hpp"
#include "base/numbers.hpp"

namespace automode::sim {

TomlReader::TomlReader(const std::string& file, const toml::table& table, std::string path)
    : file_(file), table_(&table), path_(std::move(path)) {}

std::string TomlReader::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void TomlReader::fail(std::string_view key, const std::string& problem) const {
  // Through an inherit chain, the key may have been written by another file than file_.
  std::string file = file_;
  if (const toml::node* n = table_->at_path(key).node()) {
    if (const auto& src = n->source().path; src && !src->empty()) file = *src;
  }
  throw Error(file + ": " + key_path(key) + ": " + problem);
}

bool TomlReader::has(std::string_view key) const { return table_->contains(key); }

const toml::node* TomlReader::node(std::string_view key) {
  used_.insert(std::string(key));
  return table_->get(key);
}

const toml::node& TomlReader::require(std::string_view key) {
  const toml::node* n = node(key);
  if (n == nullptr) fail(key, "missing");
  return *n;
}

static bool as_number(const toml::node& n, double& out) {
  if (auto i = n.as_integer()) {
    out = static_cast<double>(i->get());
    return true;
  }
  if (auto f = n.as_floating_point()) {
    out = f->get();
    return true;
  }
  return false;
}

double TomlReader::number(std::string_view key) {
  double v = 0.0;
  if (!as_number(require(key), v)) fail(key, "must be a number");
  if (!std::isfinite(v)) fail(key, "must be a finite number");
  return v;
}

double TomlReader::number(std::string_view key, double fallback) {
  return has(key) ? number(key) : (node(key), fallback);
}

double TomlReader::positive(std::string_view key) {
  const double v = number(key);
  if (!(v > 0.0)) fail(key, "must be > 0, got " + base::shortest(v));
  return v;
}

double TomlReader::non_negative(std::string_view key) {
  const double v = number(key);
  if (v < 0.0) fail(key, "must be >= 0, got " + base::shortest(v));
  return v;
}

double TomlReader::non_negative(std::string_view key, double fallback) {
  return has(key) ? non_negative(key) : (node(key), fallback);
}

double TomlReader::probability(std::string_view key) {
  const double v = number(key);
  if (v < 0.0 || v > 1.0) fail(key, "must be in [0, 1], got " + base::shortest(v));
  return v;
}

long long TomlReader::integer(std::string_view key) {
  const toml::node& n = require(key);
  auto i = n.as_integer();
  if (!i) fail(key, "must be an integer");
  return i->get();
}

long long TomlReader::integer(std::string_view key, long long fallback) {
  return has(key) ? integer(key) : (node(key), fallback);
}

bool TomlReader::boolean(std::string_view key) {
  auto b = require(key).as_boolean();
  if (!b) fail(key, "must be true or false");
  return b->get();
}

bool TomlReader::boolean(std::string_view key, bool fallback) {
  if (!has(key)) return (node(key), fallback);
  auto b = require(key).as_boolean();
  if (!b) fail(key, "must be true or false");
  return b->get();
}

std::string TomlReader::string(std::string_view key) {
  auto s = require(key).as_string();
  if (!s) fail(key, "must be a string");
  return s->get();
}

std::string TomlReader::string(std::string_view key, const std::string& fallback) {
  return has(key) ? string(key) : (node(key), fallback);
}

std::vector<double> TomlReader::numbers(std::string_view key) {
  auto arr = require(key).as_array();
  if (!arr) fail(key, "must be an array of numbers");
  std::vector<double> out;
  for (const auto& el : *arr) {
    double v = 0.0;
    if (!as_number(el, v) || !std::isfinite(v)) fail(key, "must be an array of numbers");
    out.push_back(v);
  }
  return out;
}

std::vector<std::vector<double>> TomlReader::rows(std::string_view key, std::size_t width) {
  const std::string shape = "must be an array of arrays of " + std::to_string(width) + " numbers";
  auto arr = require(key).as_array();
  if (!arr) fail(key, shape);
  std::vector<std::vector<double>> out;
  for (const auto& row : *arr) {
    auto r = row.as_array();
    if (!r || r->size() != width) fail(key, shape);
    std::vector<double> values;
    for (const auto& el : *r) {
      double v = 0.0;
      if (!as_number(el, v) || !std::isfinite(v)) fail(key, shape);
      values.push_back(v);
    }
    out.push_back(std::move(values));
  }
  return out;
}

TomlReader TomlReader::table(std::string_view key) {
  auto t = require(key).as_table();
  if (!t) fail(key, "must be a table");
  return TomlReader(file_, *t, key_path(key));
}

std::vector<TomlReader> TomlReader::tables(std::string_view key) {
  std::vector<TomlReader> out;
  const toml::node* n = node(key);
  if (n == nullptr) return out;
  auto arr = n->as_array();
  if (!arr) fail(key, "must be an array of tables");
  for (std::size_t i = 0; i < arr->size(); ++i) {
    auto t = (*arr)[i].as_table();
    if (!t) fail(key, "must be an array of tables");
    out.emplace_back(file_, *t, key_path(key) + "[" + std::to_string(i) + "]");
  }
  return out;
}

void TomlReader::finish() const {
  for (const auto& [k, v] : *table_) {
    if (!used_.contains(k.str())) fail(k.str(), "unknown key");
  }
}

toml::table parse_toml_file(const std::string& path) {
  // Only a regular file of bounded size: a device (/dev/zero, /dev/urandom) or a pipe would
  // be read until memory runs out.
  base::FileText file = base::read_regular_file(path, kMaxTomlBytes);
  using Problem = base::FileText::Problem;
  const std::string shown = base::one_line(path);  // one line whatever the path holds
  switch (file.problem) {
    case Problem::kNone:
      break;
    case Problem::kMissing:
      throw Error(shown + ": cannot open file (no such file)");
    case Problem::kDirectory:
      throw Error(shown + ": is a directory, not a TOML file");
    case Problem::kNotRegular:
      throw Error(shown + ": not a regular file (" + file.detail + "), not a TOML file");
    case Problem::kTooLarge:
      throw Error(shown + ": larger than " + std::to_string(kMaxTomlBytes >> 20) +
                  " MiB, the most a mission or model file may be");
    case Problem::kUnreadable:
      throw Error(shown + ": cannot open file (" + file.detail + ")");
  }
  const std::string& text = file.text;
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw Error(path + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) +
                ": " + std::string(e.description()));
  }
}

namespace {

// Lays `over` onto `base`: tables merge key by key, anything else replaces. Nodes are moved,
// so each keeps the source (file) it was parsed from.
void merge_into(toml::table& base, toml::table& over) {
  for (auto&& [key, value] : over) {
    toml::node* mine = base.get(key.str());
    if (mine != nullptr && mine->is_table() && value.is_table()) {
      merge_into(*mine->as_table(), *value.as_table());
    } else {
      base.insert_or_assign(key.str(), std::move(value));
    }
  }
}

toml::table parse_inheriting(const std::string& path, std::vector<std::string>& chain) {
  toml::table own = parse_toml_file(path);
  const toml::node* inherit = own.get("inherit");
  if (inherit == nullptr) return own;
  TomlReader r(path, own);
  const auto* name = inherit->as_string();
  if (name == nullptr) r.fail("inherit", "must be a string (a path relative to this file)");
  namespace fs = std::filesystem;
  const fs::path base_path = fs::path(path).parent_path() / name->get();
  // As every input (docs/inputs.md): named for what it is when it is no regular file.
  const base::FileKind kind = base::file_kind(base_path.string());
  const std::string shown = base::one_line(base_path.string());
  if (kind == base::FileKind::kMissing)
    r.fail("inherit", "cannot open \"" + shown + "\" (no such file)");
  if (kind == base::FileKind::kDirectory)
    r.fail("inherit", "the path \"" + shown + "\" is a directory, not a TOML file");
  if (kind != base::FileKind::kRegular)
    r.fail("inherit", "the path \"" + shown + "\" is not a regular file (" +
                          base::file_kind_name(kind) + "), not a TOML file");
  std::error_code ec;
  const std::string canonical = fs::weakly_canonical(base_path, ec).string();
  for (const std::string& seen : chain) {
    if (seen == canonical) r.fail("inherit", "inherits itself through \"" + shown + "\"");
  }
  chain.push_back(canonical);
  toml::table base = parse_inheriting(base_path.string(), chain);
  own.erase("inherit");
  merge_into(base, own);
  return base;
}

}  // namespace

toml::table parse_toml_file_inheriting(const std::string& path) {
  std::error_code ec;
  std::vector<std::string> chain{std::filesystem::weakly_canonical(path, ec).string()};
  return parse_inheriting(path, chain);
}

}  // namespace automode::sim
