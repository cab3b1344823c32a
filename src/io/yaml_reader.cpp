// balsim — internal: checked reading of YAML mappings (see yaml_reader.hpp).
#include "yaml_reader.hpp"

#include <string_view>

#include <algorithm>
#include <cmath>

#include "balsim/io/vehicle_yaml.hpp"
#include "number_text.hpp"

namespace balsim::detail {

// ---- context ---------------------------------------------------------------------------

void YamlContext::fail(const YAML::Mark& mark, const std::string& key,
                       const std::string& problem) const {
  if (mark.is_null()) throw InputError(file_, 0, 0, key, problem);
  throw InputError(file_, mark.line + 1, mark.column + 1, key, problem);
}

void YamlContext::record(const std::string& canonical, const YAML::Mark& mark,
                         const std::string& display) {
  if (mark.is_null()) map_.record(canonical, 0, 0, display);
  else map_.record(canonical, mark.line + 1, mark.column + 1, display);
}

void YamlContext::relocate(const InputError& e) const { throw map_.locate(e); }

// ---- helpers -----------------------------------------------------------------------------

namespace {
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0u : 1u)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string kind(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Null: return "no value";
    default: return "'" + n.Scalar() + "'";
  }
}
}  // namespace

namespace {

/// Is `word` an abbreviation of `key` by its '_'-separated parts: a non-empty prefix of the
/// first part, then a prefix (possibly empty) of each following part, in order? "cna" →
/// "cn_alpha", "xcp" → "xcp_m", "refd" → "reference_diameter_m".
bool abbreviates(std::string_view word, std::string_view key, bool first = true) {
  if (word.empty()) return !first;
  const std::size_t end = std::min(key.find('_'), key.size());
  const std::string_view part = key.substr(0, end);
  const std::string_view rest = end < key.size() ? key.substr(end + 1) : std::string_view();
  for (std::size_t n = std::min(part.size(), word.size()); n + 1 > (first ? 1u : 0u); --n) {
    if (word.substr(0, n) != part.substr(0, n)) continue;
    if (n == word.size()) return true;
    if (!rest.empty() && abbreviates(word.substr(n), rest, false)) return true;
    if (n == 0) break;
  }
  return false;
}

}  // namespace

std::string closest(const std::string& word, const std::vector<std::string>& candidates) {
  // An abbreviation by parts beats spelling distance ("cna" is cn_alpha, not cd); the shortest
  // such key when several are.
  std::string abbrev;
  for (const auto& c : candidates)
    if (c != word && c.find('_') != std::string::npos && abbreviates(word, c) && (abbrev.empty() || c.size() < abbrev.size()))
      abbrev = c;
  if (!abbrev.empty()) return abbrev;
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) best_d = d, best = c;
  }
  return best;
}

std::string join(const std::vector<std::string>& words) {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : ", ") + w;
  return s;
}

std::string typed_as_string(const YAML::Node& n) {
  const std::string& tag = n.Tag();
  if (tag.empty() || tag == "?") return "";
  if (tag == "!") return " (quoted)";
  static const std::string core = "tag:yaml.org,2002:";
  if (tag == core + "int" || tag == core + "float" || tag == core + "bool") return "";
  if (tag.rfind(core, 0) == 0) return " (tagged !!" + tag.substr(core.size()) + ")";
  return " (tagged " + tag + ")";
}

double scalar_number(const YamlContext& ctx, const YAML::Node& n, const std::string& key,
                     const std::string& what) {
  double v = 0;
  const std::string typed = n.IsScalar() ? typed_as_string(n) : "";
  if (!n.IsScalar() || !typed.empty() || !parse_double(n.Scalar(), v))
    ctx.fail(n.Mark(), key, "got " + kind(n) + typed + "; expected " + what);
  if (!std::isfinite(v)) ctx.fail(n.Mark(), key, "got " + n.Scalar() + "; expected " + what +
                                                     " (a finite number, not NaN or infinity)");
  return v;
}

Rows read_rows(YamlContext& ctx, const YAML::Node& node, const YAML::Mark& where,
               const std::string& canon, const std::string& display,
               const std::vector<std::string>& columns, std::size_t min_rows) {
  const std::string shape = "[" + join(columns) + "]";
  if (!node.IsSequence())
    ctx.fail(where, display, "got " + kind(node) + "; expected a list of rows " + shape);
  if (node.size() < min_rows)
    ctx.fail(where, display,
             "has " + std::to_string(node.size()) + " row(s); expected at least " +
                 std::to_string(min_rows) + " rows " + shape);
  ctx.record(canon, where, display);
  Rows out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node row = node[i];
    const std::string ci = canon + "[" + std::to_string(i) + "]";
    const std::string di = display + "[" + std::to_string(i) + "]";
    if (!row.IsSequence() || row.size() != columns.size())
      ctx.fail(row.Mark(), di,
               "got " + (row.IsSequence() ? "a row of " + std::to_string(row.size()) + " values"
                                          : kind(row)) +
                   "; expected a row of " + std::to_string(columns.size()) + " numbers " + shape);
    std::vector<double> r;
    for (std::size_t j = 0; j < columns.size(); ++j)
      r.push_back(scalar_number(ctx, row[j], di + "." + columns[j], "a number"));
    ctx.record(ci, row.Mark(), di);
    out.push_back(std::move(r));
  }
  return out;
}

// ---- MapReader -----------------------------------------------------------------------------

MapReader::MapReader(YamlContext& ctx, const YAML::Node& node, const YAML::Mark& where,
                     std::string canon_path, std::string display_path)
    : ctx_(&ctx), where_(where), canon_(std::move(canon_path)), display_(std::move(display_path)) {
  if (!node.IsMap())
    ctx.fail(node.IsDefined() && !node.Mark().is_null() ? node.Mark() : where, display_,
             "got " + kind(node) + "; expected a mapping of keys");
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node k = it->first;
    if (!k.IsScalar()) ctx.fail(k.Mark(), display_, "a key is " + kind(k) + "; expected a name");
    if (!index_.emplace(k.Scalar(), entries_.size()).second)
      ctx.fail(k.Mark(), join_path(display_, k.Scalar()), "duplicate key; expected each key once");
    entries_.push_back(Entry{k.Scalar(), k, it->second});
  }
  ctx.record(canon_, where_, display_);
}

MapReader::MapReader(YamlContext& ctx, const YAML::Node& node, const YAML::Mark& where,
                     std::string canon_path, std::string display_path,
                     std::vector<std::string> allowed)
    : MapReader(ctx, node, where, std::move(canon_path), std::move(display_path)) {
  for (const Entry& e : entries_) {
    if (std::find(allowed.begin(), allowed.end(), e.key) != allowed.end()) continue;
    const std::string near = closest(e.key, allowed);
    ctx.fail(e.key_node.Mark(), display(e.key),
             "unknown key '" + e.key + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)") +
                 "; expected one of: " + join(allowed));
  }
}

MapReader MapReader::any_keys(YamlContext& ctx, const YAML::Node& node, const YAML::Mark& where,
                              std::string canon_path, std::string display_path) {
  return MapReader(ctx, node, where, std::move(canon_path), std::move(display_path));
}

const MapReader::Entry* MapReader::find(const std::string& key) const {
  const auto it = index_.find(key);
  return it == index_.end() ? nullptr : &entries_[it->second];
}

std::vector<std::string> MapReader::keys() const {
  std::vector<std::string> k;
  for (const Entry& e : entries_) k.push_back(e.key);
  return k;
}

YAML::Node MapReader::value(const std::string& key) const {
  const Entry* e = find(key);
  return e ? e->value : YAML::Node();
}

YAML::Mark MapReader::mark_of(const std::string& key) const {
  const Entry* e = find(key);
  return e ? e->key_node.Mark() : where_;
}

void MapReader::missing(const std::string& key, const std::string& expected) const {
  ctx_->fail(where_, display(key), "missing required key '" + key + "'" +
                                       (display_.empty() ? "" : " in " + display_) +
                                       "; expected " + expected);
}

void MapReader::fail(const std::string& key, const std::string& problem) const {
  const Entry* e = find(key);
  const bool at_key = !e || e->value.IsNull() || e->value.Mark().is_null();
  ctx_->fail(e ? (at_key ? e->key_node.Mark() : e->value.Mark()) : where_, display(key), problem);
}

void MapReader::record(const Entry& e) const {
  const YAML::Mark m = e.value.IsNull() || e.value.Mark().is_null() ? e.key_node.Mark()
                                                                     : e.value.Mark();
  ctx_->record(canon(e.key), m, display(e.key));
}

const MapReader::Entry& MapReader::present(const std::string& key) const {
  const Entry* e = find(key);
  record(*e);
  return *e;
}

double MapReader::number(const std::string& key, std::optional<double> dflt,
                         const std::string& what) {
  if (!has(key)) {
    if (!dflt) missing(key, what);
    return *dflt;
  }
  const Entry& e = present(key);
  if (e.value.IsNull()) fail(key, "has no value; expected " + what);
  return scalar_number(*ctx_, e.value, display(key), what);
}

double MapReader::angle(const std::string& key, std::optional<double> dflt_rad,
                        const std::string& what) {
  if (!has(key)) {
    if (!dflt_rad) missing(key, what);
    return *dflt_rad;
  }
  return deg_to_rad(number(key, std::nullopt, what));
}

int MapReader::integer(const std::string& key, std::optional<int> dflt, const std::string& what) {
  if (!has(key)) {
    if (!dflt) missing(key, what);
    return *dflt;
  }
  const Entry& e = present(key);
  int v = 0;
  const std::string typed = e.value.IsScalar() ? typed_as_string(e.value) : "";
  if (!e.value.IsScalar() || !typed.empty() || !YAML::convert<int>::decode(e.value, v))
    fail(key, "got " + kind(e.value) + typed + "; expected " + what);
  return v;
}

bool MapReader::boolean(const std::string& key, std::optional<bool> dflt) {
  if (!has(key)) {
    if (!dflt) missing(key, "true or false");
    return *dflt;
  }
  const Entry& e = present(key);
  const std::string typed = e.value.IsScalar() ? typed_as_string(e.value) : "";
  const std::string s = e.value.IsScalar() && typed.empty() ? e.value.Scalar() : "";
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  fail(key, "got " + kind(e.value) + typed + "; expected true or false");
}

std::string MapReader::string(const std::string& key, std::optional<std::string> dflt) {
  if (!has(key)) {
    if (!dflt) missing(key, "a string");
    return *dflt;
  }
  const Entry& e = present(key);
  if (!e.value.IsScalar()) fail(key, "got " + kind(e.value) + "; expected a string");
  return e.value.Scalar();
}

std::size_t MapReader::choice(const std::string& key, const std::vector<std::string>& names,
                              std::optional<std::size_t> dflt) {
  if (!has(key)) {
    if (!dflt) missing(key, "one of: " + join(names));
    return *dflt;
  }
  const Entry& e = present(key);
  const std::string s = e.value.IsScalar() ? e.value.Scalar() : "";
  for (std::size_t i = 0; i < names.size(); ++i)
    if (s == names[i]) return i;
  const std::string near = e.value.IsScalar() ? closest(s, names) : "";
  fail(key, "got " + kind(e.value) + (near.empty() ? "" : " (did you mean '" + near + "'?)") +
                "; expected one of: " + join(names));
}

std::optional<MapReader> MapReader::map(const std::string& key, std::vector<std::string> allowed,
                                        bool required) {
  if (!has(key)) {
    if (required) missing(key, "a mapping with keys: " + join(allowed));
    return std::nullopt;
  }
  const Entry& e = present(key);
  return MapReader(*ctx_, e.value, e.key_node.Mark(), canon(key), display(key),
                   std::move(allowed));
}

Rows MapReader::rows(const std::string& key, const std::vector<std::string>& columns,
                     std::size_t min_rows) {
  if (!has(key)) {
    if (min_rows > 0) missing(key, "a list of rows [" + join(columns) + "]");
    return {};
  }
  const Entry& e = present(key);
  return read_rows(*ctx_, e.value, e.key_node.Mark(), canon(key), display(key), columns, min_rows);
}

}  // namespace balsim::detail
