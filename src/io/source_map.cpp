// balsim — key locations of an input file (see balsim/io/source_map.hpp).
#include "balsim/io/source_map.hpp"

namespace balsim {

std::string problem_of(const InputError& e) {
  std::string s = e.what();
  if (!e.file().empty()) {
    std::string prefix = e.file();
    if (e.line() > 0) prefix += ":" + std::to_string(e.line()) + ":" + std::to_string(e.column());
    prefix += ": ";
    if (s.rfind(prefix, 0) == 0) s.erase(0, prefix.size());
  }
  if (!e.key().empty() && s.rfind(e.key() + ": ", 0) == 0) s.erase(0, e.key().size() + 2);
  return s;
}

void SourceMap::record(const std::string& canonical, int line, int column, std::string display,
                       std::string prefix) {
  keys_[canonical] = Loc{line, column, std::move(display), std::move(prefix)};
}

InputError SourceMap::locate(const InputError& e) const {
  if (!e.file().empty()) return e;
  const std::string problem = problem_of(e);
  std::string path = e.key();
  std::string suffix;
  while (!path.empty()) {
    if (const auto it = keys_.find(path); it != keys_.end()) {
      const Loc& l = it->second;
      const InputError located(file_, l.line, l.column, l.display + suffix, l.prefix + problem);
      return case_ ? in_case(located) : located;
    }
    const auto cut = path.find_last_of(".[");
    if (cut == std::string::npos) break;
    suffix = path.substr(cut) + suffix;
    path.erase(cut);
  }
  const InputError unlocated(file_, 0, 0, e.key(), problem);
  return case_ ? in_case(unlocated) : unlocated;
}

InputError SourceMap::in_case(const InputError& e) const {
  if (!case_) return e;
  const CaseScope& c = *case_;
  const std::string problem = problem_of(e);
  const std::string note = " (case '" + c.name + "')";
  const std::string with = " (with the overrides of case '" + c.name + "', " + c.where + " at line " +
                           std::to_string(c.first_line) + ")";
  if (e.file() != file_ || e.line() <= 0) {
    if (e.file() == file_ || e.file().empty())  // not located: point at the case
      return InputError(file_, c.first_line, c.first_column,
                        e.key().empty() ? c.where : c.where + ": " + e.key(), problem + note);
    return InputError(e.file(), e.line(), e.column(), e.key(), problem + with);  // inside a thrust file
  }
  if (e.line() >= c.first_line && e.line() <= c.last_line)  // at a key the case gives
    return InputError(e.file(), e.line(), e.column(), e.key().empty() ? c.where : c.where + "." + e.key(),
                      problem + note);
  return InputError(e.file(), e.line(), e.column(), e.key(), problem + with);  // a base key, with the case
}

}  // namespace balsim
