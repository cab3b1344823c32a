// balsim — VehicleSpec (include/balsim/balsim.hpp): a vehicle file's YAML document plus values
// set by key path, built into a Vehicle by exactly the reader of a whole file.
//
// Key paths are the vehicle file's: mapping keys joined by '.', list elements as [i]
// ("launch.elevation_deg", "stages[1].motor"). Setting a value builds a new document out of the
// ORIGINAL nodes with only the nodes along the path replaced (as a `cases:` entry is merged,
// src/io/vehicle_yaml_cases.cpp), so every value not set keeps its line and column for messages;
// a value that was set has no location, and its errors name its key path. (YAML::Node has
// reference semantics: assigning to a node writes into the node it refers to, so nodes here are
// rebound with reset() and the base document is never written.)
// Values cross the API as JSON: numbers are written in shortest round-trip form (fmt "{}"), so
// the reader parses back the identical double.
#include <fmt/format.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "balsim/balsim.hpp"
#include "balsim/io/vehicle_loader.hpp"
#include "balsim/io/vehicle_yaml.hpp"
#include "../io/vehicle_yaml_sections.hpp"

namespace balsim {

struct VehicleSpec::Base {
  std::string source_name;  ///< messages and Vehicle::source
  std::string base_dir;     ///< thrust_file paths are relative to it
  YAML::Node doc;
  std::optional<Vehicle> vehicle;  ///< a deck's or a coded vehicle as given (used without overrides)
};

namespace {

/// One step of a key path: a mapping key, or a list index.
struct Step {
  std::string key;
  std::optional<std::size_t> index;
};

std::vector<Step> parse_path(const std::string& path) {
  std::vector<Step> out;
  std::size_t i = 0;
  const auto bad = [&](const std::string& why) -> InputError {
    return InputError(path, "malformed key path (" + why + "); expected keys joined by '.', list elements as [i], "
                            "e.g. launch.elevation_deg or stages[0].motor");
  };
  while (i <= path.size()) {
    std::size_t j = i;
    while (j < path.size() && path[j] != '.' && path[j] != '[') ++j;
    if (j == i) throw bad("an empty key");
    out.push_back({path.substr(i, j - i), std::nullopt});
    while (j < path.size() && path[j] == '[') {
      const std::size_t close = path.find(']', j);
      if (close == std::string::npos || close == j + 1) throw bad("an unclosed or empty [");
      const std::string digits = path.substr(j + 1, close - j - 1);
      if (digits.find_first_not_of("0123456789") != std::string::npos) throw bad("an index that is not a number");
      out.push_back({"", std::stoul(digits)});
      j = close + 1;
    }
    if (j == path.size()) break;
    if (path[j] != '.') throw bad("text after ]");
    i = j + 1;
  }
  return out;
}

YAML::Node to_yaml(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return YAML::Node(YAML::NodeType::Null);
    case nlohmann::json::value_t::boolean: return YAML::Node(j.get<bool>() ? "true" : "false");
    case nlohmann::json::value_t::number_integer: return YAML::Node(std::to_string(j.get<long long>()));
    case nlohmann::json::value_t::number_unsigned: return YAML::Node(std::to_string(j.get<unsigned long long>()));
    case nlohmann::json::value_t::number_float: return YAML::Node(fmt::format("{}", j.get<double>()));
    case nlohmann::json::value_t::string: return YAML::Node(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      YAML::Node n(YAML::NodeType::Sequence);
      for (const auto& e : j) n.push_back(to_yaml(e));
      return n;
    }
    case nlohmann::json::value_t::object: {
      YAML::Node n(YAML::NodeType::Map);
      for (const auto& [k, v] : j.items()) n.force_insert(YAML::Node(k), to_yaml(v));
      return n;
    }
    default: throw InputError("", "a value that cannot be written to a vehicle file");
  }
}

nlohmann::json to_json(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return nullptr;
  if (n.IsSequence()) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& e : n) a.push_back(to_json(e));
    return a;
  }
  if (n.IsMap()) {
    nlohmann::json o = nlohmann::json::object();
    for (auto it = n.begin(); it != n.end(); ++it) o[it->first.Scalar()] = to_json(it->second);
    return o;
  }
  const std::string& s = n.Scalar();
  if (n.Tag() == "!") return s;  // quoted: a string
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  if (!s.empty()) {
    char* end = nullptr;
    errno = 0;
    const long long i = std::strtoll(s.c_str(), &end, 10);
    if (*end == '\0' && errno == 0) return i;
    const double d = std::strtod(s.c_str(), &end);
    if (*end == '\0') return d;
  }
  return s;
}

/// `node` with the value at steps[pos…] replaced by `value` (new nodes only along the path).
YAML::Node replaced(const YAML::Node& node, const std::vector<Step>& steps, std::size_t pos,
                    const YAML::Node& value, const std::string& path) {
  if (pos == steps.size()) return value;
  const Step& s = steps[pos];
  if (s.index) {
    if (!node.IsSequence() || *s.index >= node.size())
      throw InputError(path, "no list element [" + std::to_string(*s.index) + "] here; expected an index below " +
                                 std::to_string(node.IsSequence() ? node.size() : 0));
    YAML::Node out(YAML::NodeType::Sequence);
    for (std::size_t i = 0; i < node.size(); ++i)
      out.push_back(i == *s.index ? replaced(node[i], steps, pos + 1, value, path) : node[i]);
    return out;
  }
  if (node.IsDefined() && !node.IsNull() && !node.IsMap())
    throw InputError(path, "'" + s.key + "' is below a value that is not a mapping; expected a mapping there");
  YAML::Node out(YAML::NodeType::Map);
  bool found = false;
  if (node.IsMap())
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == s.key) {
        out.force_insert(it->first, replaced(it->second, steps, pos + 1, value, path));
        found = true;
      } else {
        out.force_insert(it->first, it->second);
      }
    }
  if (!found) out.force_insert(YAML::Node(s.key), replaced(YAML::Node(), steps, pos + 1, value, path));
  return out;
}

/// The node at a key path, or an undefined node.
YAML::Node find(const YAML::Node& root, const std::vector<Step>& steps) {
  YAML::Node n = root;
  for (const Step& s : steps) {
    if (s.index) {
      if (!n.IsSequence() || *s.index >= n.size()) return YAML::Node(YAML::NodeType::Undefined);
      n.reset(n[*s.index]);
    } else {
      if (!n.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
      YAML::Node next(YAML::NodeType::Undefined);
      for (auto it = n.begin(); it != n.end(); ++it)
        if (it->first.IsScalar() && it->first.Scalar() == s.key) next.reset(it->second);
      if (!next.IsDefined()) return next;
      n.reset(next);
    }
  }
  return n;
}

void leaf_keys(const YAML::Node& n, const std::string& prefix, std::vector<std::string>& out) {
  if (n.IsMap() && n.size() > 0) {
    for (auto it = n.begin(); it != n.end(); ++it)
      leaf_keys(it->second, prefix.empty() ? it->first.Scalar() : prefix + "." + it->first.Scalar(), out);
  } else if (n.IsSequence() && n.size() > 0) {
    for (std::size_t i = 0; i < n.size(); ++i) leaf_keys(n[i], indexed_key(prefix, i), out);
  } else {
    out.push_back(prefix);
  }
}

/// The document with every override applied, in order.
YAML::Node applied(const VehicleSpec::Base& b, const std::vector<std::pair<std::string, nlohmann::json>>& over) {
  YAML::Node doc = b.doc;  // (reset() rebinds; operator= would write into the shared base document)
  for (const auto& [path, value] : over) doc.reset(replaced(doc, parse_path(path), 0, to_yaml(value), path));
  return doc;
}

}  // namespace

const char* library_version() { return BALSIM_LIBRARY_VERSION; }

VehicleSpec VehicleSpec::load(const std::string& path) {
  if (!is_deck_path(path)) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw InputError(path, 0, 0, "", "cannot open vehicle file");
    std::ostringstream ss;
    ss << f.rdbuf();
    return from_yaml(ss.str(), path, std::filesystem::path(path).parent_path().string());
  }
  VehicleSpec s = from_vehicle(load_vehicle(path));
  auto b = std::make_shared<Base>(*s.base_);
  b->source_name = path + " (converted to YAML)";
  s.base_ = b;
  return s;
}

VehicleSpec VehicleSpec::from_yaml(const std::string& text, const std::string& source_name,
                                   const std::string& base_dir) {
  auto b = std::make_shared<Base>();
  b->source_name = source_name;
  b->base_dir = base_dir;
  b->doc = load_yaml_document(text, source_name);
  parse_vehicle_document(b->doc, source_name, base_dir);  // the whole-file check, now
  VehicleSpec s;
  s.base_ = b;
  return s;
}

VehicleSpec VehicleSpec::from_vehicle(const Vehicle& v) {
  validate(v);
  std::ostringstream ss;
  write_vehicle_yaml(v, ss);
  auto b = std::make_shared<Base>();
  b->source_name = v.source.empty() ? "<vehicle built in code, as YAML>" : v.source + " (as YAML)";
  b->doc = load_yaml_document(ss.str(), b->source_name);
  b->vehicle = v;
  VehicleSpec s;
  s.base_ = b;
  return s;
}

nlohmann::json VehicleSpec::get(const std::string& key_path) const {
  const YAML::Node n = find(applied(*base_, overrides_), parse_path(key_path));
  if (!n.IsDefined()) throw InputError(key_path, "no such key in " + base_->source_name);
  return to_json(n);
}

void VehicleSpec::set(const std::string& key_path, const nlohmann::json& value) {
  // Applied at once to a copy, so that a path through a scalar or past a list's end fails here.
  replaced(applied(*base_, overrides_), parse_path(key_path), 0, to_yaml(value), key_path);
  overrides_.emplace_back(key_path, value);
}

bool VehicleSpec::has(const std::string& key_path) const {
  return find(applied(*base_, overrides_), parse_path(key_path)).IsDefined();
}

std::vector<std::string> VehicleSpec::keys() const {
  std::vector<std::string> out;
  leaf_keys(applied(*base_, overrides_), "", out);
  return out;
}

std::vector<std::string> VehicleSpec::overridden() const {
  std::vector<std::string> out;
  for (const auto& o : overrides_) out.push_back(o.first);
  return out;
}

Vehicle VehicleSpec::vehicle() const {
  if (overrides_.empty() && base_->vehicle) return *base_->vehicle;
  return parse_vehicle_document(applied(*base_, overrides_), base_->source_name, base_->base_dir).vehicle;
}

const std::string& VehicleSpec::source() const { return base_->source_name; }

}  // namespace balsim
