// Helpers for tests that run the `balsim` executable as a user would.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace balsim::testing {

/// Runs `balsim ARGS` with stdout and stderr to `log`; returns the exit status (−1 if killed).
inline int run_balsim(const std::string& args, const std::filesystem::path& log) {
  std::string cmd;  // built with append: GCC 12 warns (-Wrestrict, a false positive) on "'" + std::string
  cmd.append("'").append(BALSIM_BINARY).append("' ").append(args).append(" >'").append(log.string()).append("' 2>&1");
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/// The whole content of a file ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// An empty, existing scratch directory unique to this test process.
inline std::filesystem::path fresh_dir(const std::string& tag, const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("balsim_" + tag + "_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace balsim::testing
