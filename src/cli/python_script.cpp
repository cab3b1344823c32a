// balsim — running a plot script (see python_script.hpp).
#include "python_script.hpp"

#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

extern char** environ;

namespace balsim::cli {

std::string run_python(const std::string& python, const std::string& script, const std::vector<std::string>& args) {
  if (!std::filesystem::exists(script)) return "plot script " + script + " not found";
  std::vector<std::string> all = {python, script};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ);
  if (rc != 0) return "cannot start " + python + ": " + std::strerror(rc);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return std::string("waitpid: ") + std::strerror(errno);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return fmt::format("{} {} exited with status {}", python, script, WIFEXITED(status) ? WEXITSTATUS(status) : -1);
  return {};
}

}  // namespace balsim::cli
