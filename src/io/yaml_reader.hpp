// balsim — internal: checked reading of YAML mappings for the vehicle loader.
//
// Every value read is located: the context records, for each key path the Vehicle
// validator uses ("motors[0].isp_s"), the YAML mark and the path as the user wrote it
// ("motors.mk66.isp_s"), so that an InputError thrown by validate() can be re-thrown with
// the file, line and column.
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <unordered_map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "balsim/error.hpp"
#include "balsim/io/source_map.hpp"

namespace balsim::detail {

class YamlContext {
 public:
  explicit YamlContext(std::string file) : file_(file), map_(std::move(file)) {}
  const std::string& file() const { return file_; }
  /// Every key path read so far with its location (for errors raised after reading).
  const SourceMap& source_map() const { return map_; }

  /// InputError at `mark` (0-based, as yaml-cpp gives it; reported 1-based).
  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& key,
                         const std::string& problem) const;
  void record(const std::string& canonical, const YAML::Mark& mark, const std::string& display);
  /// Re-throws an InputError whose key is a canonical path with the recorded location of
  /// that path (or of its nearest recorded parent).
  [[noreturn]] void relocate(const InputError& e) const;

 private:
  std::string file_;
  SourceMap map_;
};

/// The closest of `candidates` to `word` by edit distance, or "" when none is close.
std::string closest(const std::string& word, const std::vector<std::string>& candidates);
/// "a, b, c"
std::string join(const std::vector<std::string>& words);

/// A scalar written to be read as a string: quoted ('10', "10") or tagged !!str (or any tag
/// other than !!int, !!float, !!bool): never read as a number or boolean. Returns the note
/// for messages (" (quoted)", " (tagged !!str)") or "" for a plain scalar.
std::string typed_as_string(const YAML::Node& n);

/// Reads one number scalar: not quoted or tagged as a string, a number, finite.
double scalar_number(const YamlContext& ctx, const YAML::Node& n, const std::string& key,
                     const std::string& what);

using Rows = std::vector<std::vector<double>>;

/// A YAML mapping with a fixed set of allowed keys. Construction rejects a non-mapping,
/// duplicate keys and unknown keys (suggesting the closest allowed key).
class MapReader {
 public:
  /// `where` locates the mapping for "missing key" errors (the mark of the key that
  /// introduced it); `canon` / `display` are its key paths ("" for the document).
  MapReader(YamlContext& ctx, const YAML::Node& node, const YAML::Mark& where, std::string canon,
            std::string display, std::vector<std::string> allowed);
  /// A mapping whose keys are arbitrary names (motors: {name: {...}}): no key check.
  static MapReader any_keys(YamlContext& ctx, const YAML::Node& node, const YAML::Mark& where,
                            std::string canon, std::string display);

  bool has(const std::string& key) const { return find(key) != nullptr; }
  YAML::Node value(const std::string& key) const;  ///< null node when absent
  YAML::Mark mark_of(const std::string& key) const;  ///< key's mark, or the mapping's
  std::string canon(const std::string& key) const { return join_path(canon_, key); }
  std::string display(const std::string& key) const { return join_path(display_, key); }
  const std::string& display() const { return display_; }
  const YAML::Mark& where() const { return where_; }
  YamlContext& ctx() const { return *ctx_; }
  /// Keys in file order (for any_keys mappings).
  std::vector<std::string> keys() const;

  [[noreturn]] void missing(const std::string& key, const std::string& expected) const;
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;

  /// Number with a unit in its key name; required when `dflt` is empty.
  double number(const std::string& key, std::optional<double> dflt, const std::string& what);
  /// An angle or angular rate given in degrees (…_deg, …_dps): returned in radians.
  double angle(const std::string& key, std::optional<double> dflt_rad, const std::string& what);
  int integer(const std::string& key, std::optional<int> dflt, const std::string& what);
  bool boolean(const std::string& key, std::optional<bool> dflt);
  std::string string(const std::string& key, std::optional<std::string> dflt);
  /// One of `names` (the spelling in the file); returns its index.
  std::size_t choice(const std::string& key, const std::vector<std::string>& names,
                     std::optional<std::size_t> dflt);
  /// A nested mapping; `required` false → std::nullopt when absent.
  std::optional<MapReader> map(const std::string& key, std::vector<std::string> allowed,
                               bool required);
  /// A list of rows, each a list of exactly `columns.size()` finite numbers; each row's
  /// location is recorded as canon(key)[i]. An absent key gives no rows.
  Rows rows(const std::string& key, const std::vector<std::string>& columns, std::size_t min_rows);

 private:
  struct Entry {
    std::string key;
    YAML::Node key_node, value;
  };
  MapReader(YamlContext& ctx, const YAML::Node& node, const YAML::Mark& where, std::string canon,
            std::string display);
  static std::string join_path(const std::string& base, const std::string& key) {
    return base.empty() ? key : base + "." + key;
  }
  const Entry* find(const std::string& key) const;
  const Entry& present(const std::string& key) const;  ///< records the location
  void record(const Entry& e) const;

  YamlContext* ctx_;
  YAML::Mark where_;
  std::string canon_, display_;
  std::vector<Entry> entries_;
  std::unordered_map<std::string, std::size_t> index_;  ///< key → entries_ index (linear duplicate check)
};

/// Rows of `node` (table-level errors located at `where`, the key's mark); row i is
/// recorded as canon[i].
Rows read_rows(YamlContext& ctx, const YAML::Node& node, const YAML::Mark& where,
               const std::string& canon, const std::string& display,
               const std::vector<std::string>& columns, std::size_t min_rows);

}  // namespace balsim::detail
