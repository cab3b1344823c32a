// balsim — where each key of an input file is, so that an InputError raised after the file
// was read (Vehicle validation, the run limits, a launch state outside a model, a command-line
// override) is reported at the file, line and column of its key.
//
// Keys are the canonical paths validate() uses ("motors[0].isp_s", "launch.altitude_m");
// each is recorded with the line and column it came from and the path as the user wrote it
// ("motors.mk66.isp_s" in YAML, the variable name "SPIMP(1)" in a 1983 deck).
#pragma once

#include <map>
#include <optional>
#include <string>

#include "balsim/error.hpp"

namespace balsim {

/// A case of a multi-case YAML file: errors at lines inside the case entry get its key prefix.
struct CaseScope {
  std::string where;           ///< "cases[3]"
  std::string name;            ///< the case's name
  int first_line = 0;          ///< 1-based line of the entry's first key
  int first_column = 0;
  int last_line = 0;           ///< 1-based last line of the entry
};

class SourceMap {
 public:
  SourceMap() = default;
  explicit SourceMap(std::string file) : file_(std::move(file)) {}
  const std::string& file() const noexcept { return file_; }
  bool empty() const noexcept { return keys_.empty(); }

  /// `line`, `column` 1-based (0: unknown); `prefix` starts the problem text (a deck's
  /// "card 13, columns 1-10: ").
  void record(const std::string& canonical, int line, int column, std::string display,
              std::string prefix = "");
  void set_case(CaseScope scope) { case_ = std::move(scope); }

  /// An InputError without a file (validate(), the run limits, ...) moved to the recorded
  /// location of its key, or of the nearest recorded parent key ("stages[1].case_cg.x_m" →
  /// "stages[1]"); in a case, also given the case's key prefix and name. An error that
  /// already names a file is returned as it is.
  InputError locate(const InputError& e) const;
  /// A located error raised while reading a case's merged document: the case's prefix and
  /// name added (errors at the base part say that they arise with the case's overrides).
  InputError in_case(const InputError& e) const;

 private:
  struct Loc {
    int line = 0, column = 0;
    std::string display, prefix;
  };
  std::string file_;
  std::map<std::string, Loc> keys_;
  std::optional<CaseScope> case_;
};

/// The problem part of an InputError's message (without "file:line:col: " and "key: ").
std::string problem_of(const InputError& e);

}  // namespace balsim
