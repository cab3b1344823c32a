// balsim — error types shared by every layer.
//   InputError  : bad input (file, line, column, key path, what was expected) → exit 2
//   SolverError : an integrator failed (call, flag, t, reason)                → exit 3
#pragma once

#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace balsim {

/// The key path of element i of a list: "key[i]" (InputError keys name list rows this way).
/// Built with append: GCC 12 warns falsely (-Wrestrict) on "[" + std::string&&.
inline std::string indexed_key(const std::string& key, std::size_t i) {
  std::string s = key;
  s.append("[").append(std::to_string(i)).append("]");
  return s;
}

/// A key path given as a string (literal) or as a callable that builds it, so that a check on
/// a hot path builds the key only when it throws (validate() and the models' checks allocate
/// nothing for a valid vehicle: the dispersion runner validates every sample).
template <class K>
std::string key_string(const K& key) {
  if constexpr (std::is_invocable_v<const K&>) return key();
  else return std::string(key);
}

/// A number in a message: `digits` significant digits (printf %.*g; 9 keeps a float's digits).
inline std::string message_number(double v, int digits = 9) {
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

inline constexpr const char* kLeftModelRange = " s left a model's range: ";

/// The reason of a run that ends because a step left a model's range (OutOfModelRange): a
/// fixed step (RK4, the legacy loop) cannot be retried smaller, an adaptive one could not get
/// past it. "METHOD: the step from t = T s left a model's range: WHY", T with 17 digits.
inline std::string step_left_model_range(const std::string& method, double t_step_s, const std::string& why) {
  char t[32];
  std::snprintf(t, sizeof t, "%.17g", t_step_s);
  std::string s = method;
  s.append(": the step from t = ").append(t).append(kLeftModelRange).append(why);
  return s;
}

/// Is `message` one of step_left_model_range's?
inline bool is_left_model_range(const std::string& message) {
  return message.find(kLeftModelRange) != std::string::npos;
}

/// Bad input. `what()` is the full message "file:line:col: key: problem (expected …)".
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, int column, std::string key, std::string problem)
      : std::runtime_error(format(file, line, column, key, problem)),
        file_(std::move(file)), line_(line), column_(column), key_(std::move(key)) {}
  /// Error without a source location (e.g. a check on a programmatically built Vehicle).
  InputError(std::string key, std::string problem)
      : InputError("", 0, 0, std::move(key), std::move(problem)) {}

  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }
  int column() const noexcept { return column_; }
  const std::string& key() const noexcept { return key_; }

 private:
  static std::string format(const std::string& file, int line, int column,
                            const std::string& key, const std::string& problem) {
    std::string s;
    if (!file.empty()) {
      s.append(file);
      if (line > 0) {
        s.append(":").append(std::to_string(line));
        s.append(":").append(std::to_string(column));
      }
      s.append(": ");
    }
    if (!key.empty()) s.append(key).append(": ");
    s.append(problem);
    return s;
  }
  std::string file_;
  int line_, column_;
  std::string key_;
};

/// A model was asked for a value outside the range where it is defined (e.g. the
/// atmosphere below −5 km or above 1000 km). Inside CVODE this is a *recoverable* rhs
/// failure (trial states of a too-large step can be out of range; CVODE retries with a
/// smaller step); anywhere else it ends the run with its message.
class OutOfModelRange : public std::domain_error {
 public:
  using std::domain_error::domain_error;
};

/// Integrator failure: names the call, the return flag and the time (all 17 digits: a failure
/// time must identify the step, e.g. 3.1000000000000001 vs 3.1).
class SolverError : public std::runtime_error {
 public:
  SolverError(std::string call, int flag, double t, const std::string& reason)
      : std::runtime_error(call + " failed with flag " + std::to_string(flag) + " at t = " + full_digits(t) +
                           " s: " + reason),
        call_(std::move(call)), flag_(flag), t_(t) {}
  const std::string& call() const noexcept { return call_; }
  int flag() const noexcept { return flag_; }
  double t() const noexcept { return t_; }
  static std::string full_digits(double t) {
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", t);
    return b;
  }

 private:
  std::string call_;
  int flag_;
  double t_;
};

}  // namespace balsim
