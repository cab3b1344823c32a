// balsim — one case of a vehicle file's `cases:` list (docs/vehicle-format.md, "cases"):
// the file's document with the case's overrides deep-merged over it, then read and checked by
// exactly the code that reads a whole file.
//
// The merge builds a new tree out of the ORIGINAL nodes (yaml-cpp's Clone would drop their
// marks, and mutating the base in place would also change YAML aliases of a merged mapping),
// so every value, whether it comes from the base part of the file or from the case, keeps its
// own line and column for error messages.
#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <unordered_set>
#include <utility>
#include <vector>

#include "balsim/io/vehicle_yaml.hpp"
#include "vehicle_yaml_sections.hpp"
#include "yaml_reader.hpp"

namespace balsim {

namespace {

/// Top-level sections a case may override (everything except the file's own bookkeeping:
/// `format_version`, `name` — in a case, `name` is the case's name — and `cases`).
const std::vector<std::string> kOverridable{"simulation", "launch",  "environment",
                                            "aerodynamics", "airframe", "payload",
                                            "motors",     "stages",  "observer"};

using Entries = std::vector<std::pair<YAML::Node, YAML::Node>>;

[[noreturn]] void fail_at(const std::string& file, const YAML::Mark& m, const std::string& key,
                          const std::string& problem) {
  if (m.is_null()) throw InputError(file, 0, 0, key, problem);
  throw InputError(file, m.line + 1, m.column + 1, key, problem);
}

/// 1-based last line of cases[index]: the line before the next entry, or before the next
/// top-level key after `cases`, or the file's last line. Text positions, not a walk of the
/// entry's nodes (a walk would expand YAML aliases: exponential in their nesting).
int entry_last_line(const YAML::Node& doc, const YAML::Node& list, std::size_t index, const std::string& text) {
  if (index + 1 < list.size() && !list[index + 1].Mark().is_null()) return list[index + 1].Mark().line;
  const int entry_line = list[index].Mark().is_null() ? 0 : list[index].Mark().line;
  int next = -1;
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    const int l = it->first.Mark().is_null() ? -1 : it->first.Mark().line;
    if (l > entry_line && (next < 0 || l < next)) next = l;
  }
  if (next >= 0) return next;  // 0-based line of that key = 1-based line before it
  return static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 1;
}

/// The entries of an override mapping, in file order: scalar keys, no duplicates, no empty
/// values (a case replaces values; it cannot delete a key).
Entries override_entries(const std::string& file, const YAML::Node& map, const std::string& path,
                         const std::string& skip = "") {
  Entries out;
  std::unordered_set<std::string> seen;  // linear duplicate check
  for (auto it = map.begin(); it != map.end(); ++it) {
    const YAML::Node k = it->first;
    if (!k.IsScalar()) fail_at(file, k.Mark(), path, "a key is not a name; expected a name");
    const std::string key = path + "." + k.Scalar();
    if (k.Scalar() == skip) continue;
    if (!seen.insert(k.Scalar()).second) fail_at(file, k.Mark(), key, "duplicate key; expected each key once");
    if (it->second.IsNull())
      fail_at(file, k.Mark(), key,
              "has no value; expected a value to replace the base file's (a case cannot remove a key)");
    out.emplace_back(k, it->second);
  }
  return out;
}

/// `base` (a mapping) with `over` merged in: keys in the base's order, then the keys only the
/// case has; a key both give is merged again when both values are mappings, otherwise the
/// case's value (and key node, so its location) replaces the base's. `skip` is left out of the base.
YAML::Node merge(const std::string& file, const YAML::Node& base, const Entries& over, const std::string& path,
                 const std::string& skip = "") {
  YAML::Node out(YAML::NodeType::Map);
  std::vector<bool> used(over.size(), false);
  for (auto it = base.begin(); it != base.end(); ++it) {
    const YAML::Node bk = it->first;
    if (bk.IsScalar() && bk.Scalar() == skip) continue;
    std::size_t j = 0;
    while (j < over.size() && !(bk.IsScalar() && over[j].first.Scalar() == bk.Scalar())) ++j;
    if (j == over.size()) {
      out.force_insert(bk, it->second);
      continue;
    }
    used[j] = true;
    const auto& [ok, ov] = over[j];
    if (it->second.IsMap() && ov.IsMap()) {
      const std::string sub = path + "." + ok.Scalar();
      out.force_insert(ok, merge(file, it->second, override_entries(file, ov, sub), sub));
    } else {
      out.force_insert(ok, ov);
    }
  }
  for (std::size_t j = 0; j < over.size(); ++j)
    if (!used[j]) out.force_insert(over[j].first, over[j].second);
  return out;
}

bool name_char_ok(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == ' ' || c == '_' || c == '-' || c == '.' ||
         c == '+' || c == '=';
}

void check_case_name(const std::string& file, const YAML::Node& name_node, const std::string& key) {
  const std::string& s = name_node.Scalar();
  std::string lower = s;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool ok = !s.empty() && s.size() <= 64 && std::all_of(s.begin(), s.end(), name_char_ok) &&
                  s.front() != '.' && s.front() != ' ' && s.front() != '-' && s.back() != ' ' &&
                  lower != "cases.csv";
  if (!ok)
    fail_at(file, name_node.Mark(), key,
            "case name '" + s + "' cannot be a directory name; expected 1-64 characters from letters, "
            "digits, ' ', '_', '-', '.', '+', '=', not starting with '.', ' ' or '-', not ending with ' ', "
            "and not 'cases.csv'");
}


/// Case `index` of the parsed document `doc`, whose base file is `base`.
VehicleFile case_of(const YAML::Node& doc, const VehicleFile& base, const std::string& text,
                    const std::string& source_name, const std::string& base_dir, std::size_t index) {
  if (index >= base.cases.size())
    throw std::out_of_range("parse_vehicle_case: the file has " + std::to_string(base.cases.size()) +
                            " case(s), not " + std::to_string(index + 1));
  const YAML::Node list = doc["cases"];
  const YAML::Node entry = list[index];
  const std::string where = "cases[" + std::to_string(index) + "]";
  const std::string& case_name = base.cases[index].name;
  check_case_name(source_name, entry["name"], where + ".name");

  const Entries over = override_entries(source_name, entry, where, "name");
  for (const auto& [k, v] : over) {
    const std::string& key = k.Scalar();
    if (std::find(kOverridable.begin(), kOverridable.end(), key) != kOverridable.end()) continue;
    if (key == "format_version" || key == "cases")
      fail_at(source_name, k.Mark(), where + "." + key,
              "'" + key + "' cannot be given in a case; expected name and sections to override: " +
                  detail::join(kOverridable));
    const std::string near = detail::closest(key, kOverridable);
    fail_at(source_name, k.Mark(), where + "." + key,
            "unknown key '" + key + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)") +
                "; expected name and sections to override: " + detail::join(kOverridable));
  }
  // Merge: the path given to merge() is only used in messages of nested override checks.
  const YAML::Node merged = merge(source_name, doc, over, where, "cases");

  CaseScope scope;
  scope.where = where;
  scope.name = case_name;
  scope.first_line = entry.Mark().is_null() ? 0 : entry.Mark().line + 1;
  scope.first_column = entry.Mark().is_null() ? 0 : entry.Mark().column + 1;
  scope.last_line = entry_last_line(doc, list, index, text);
  SourceMap scoped(source_name);
  scoped.set_case(scope);
  try {
    VehicleFile out = parse_vehicle_document(merged, source_name, base_dir);
    out.where.set_case(scope);
    return out;
  } catch (const InputError& e) {
    throw scoped.in_case(e);
  }
}

}  // namespace

Vehicle parse_vehicle_case(const std::string& text, const std::string& source_name,
                           const std::string& base_dir, std::size_t index) {
  const YAML::Node doc = load_yaml_document(text, source_name);
  // The base file on its own: its own errors are reported as they are, and it gives the list.
  const VehicleFile base = parse_vehicle_document(doc, source_name, base_dir);
  return case_of(doc, base, text, source_name, base_dir, index).vehicle;
}

std::vector<VehicleFile> parse_vehicle_cases(const std::string& text, const std::string& source_name,
                                             const std::string& base_dir, VehicleFile& base) {
  const YAML::Node doc = load_yaml_document(text, source_name);
  base = parse_vehicle_document(doc, source_name, base_dir);
  std::vector<VehicleFile> out;
  out.reserve(base.cases.size());
  for (std::size_t i = 0; i < base.cases.size(); ++i)
    out.push_back(case_of(doc, base, text, source_name, base_dir, i));
  return out;
}

}  // namespace balsim
