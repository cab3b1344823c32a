// balsim — internal to the CLI: running a plot script with Debian's Python (converge,
// montecarlo, envelope).
#pragma once

#include <string>
#include <vector>

namespace balsim::cli {

/// Runs `python script args...` and waits; "" on success, else the reason (script missing,
/// cannot start, non-zero exit).
std::string run_python(const std::string& python, const std::string& script, const std::vector<std::string>& args);

}  // namespace balsim::cli
