// `balsim plot OUTPUT_DIR` (and `balsim run … --plots`): trajectory.png (altitude vs downrange,
// ground track) and flight.png (speed and Mach, dynamic pressure, α/β, body rates vs time, events
// marked) of a run's trajectory.csv and events.csv, drawn by scripts/plot_run.py with Debian's
// /usr/bin/python3 and matplotlib. The script writes each PNG atomically (temporary file, then
// rename). A missing python3 or matplotlib is a clear message and exit status 1 of `plot`, never
// a failure of the run that asked for the plots.
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "balsim/cli/commands.hpp"
#include "balsim/error.hpp"

extern char** environ;

namespace balsim::cli {

namespace fs = std::filesystem;

std::string run_python_script(const std::string& python, const fs::path& script,
                              const std::vector<std::string>& args, const fs::path& dir,
                              const std::vector<std::string>& outputs) {
  if (!fs::exists(script)) return "plot script " + script.string() + " not found";
  if (!fs::exists(python)) return python + " is missing (apt-get install python3 python3-matplotlib)";
  for (const auto& p : outputs) {
    std::error_code ec;
    fs::remove(dir / p, ec);  // so that a stale plot is never reported as written
  }
  std::vector<std::string> all = {python, script.string()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : all) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ);
  if (rc != 0) return "cannot start " + python + ": " + std::strerror(rc);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return std::string("waitpid: ") + std::strerror(errno);
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == 3) return "python3-matplotlib is missing (apt-get install python3-matplotlib)";
  if (code != 0) return python + " " + script.string() + " exited with status " + std::to_string(code);
  for (const auto& p : outputs)
    if (!fs::exists(dir / p)) return "the plot script did not write " + p;
  return {};
}

std::string plot_run_dir(const fs::path& dir) {
  return run_python_script("/usr/bin/python3", script_path("plot_run.py"), {dir.string()}, dir,
                           {"trajectory.png", "flight.png"});
}

namespace {

int cmd_plot(const std::string& dir) {
  for (const char* f : {"trajectory.csv", "events.csv"})
    if (!fs::exists(fs::path(dir) / f))
      throw InputError(dir, std::string("no ") + f + " here; expected the output directory of `balsim run`");
  const std::string problem = plot_run_dir(dir);
  if (!problem.empty()) {
    std::cerr << "balsim: plot: plots not written: " << problem << "\n";
    return 1;
  }
  std::cout << "  wrote " << (fs::path(dir) / "trajectory.png").string() << ", flight.png\n";
  return 0;
}

}  // namespace

void register_plot(CLI::App& app, Commands& out) {
  auto dir = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("plot", "Draw trajectory.png and flight.png of a run's output directory");
  cmd->add_option("output_dir", *dir, "output directory of `balsim run` (trajectory.csv, events.csv)")->required();
  cmd->footer(
      "trajectory.png: altitude vs downrange and the ground track; flight.png: speed and Mach, dynamic\n"
      "pressure, angle of attack and sideslip, body rates vs time, events marked. Needs /usr/bin/python3 with\n"
      "matplotlib (Debian python3-matplotlib); scripts from PREFIX/share/balsim/scripts. Exit 0 written,\n"
      "2 not a run's directory, 1 the plots could not be drawn (the reason is printed).");
  out.push_back({cmd, [dir] { return cmd_plot(*dir); }});
}

}  // namespace balsim::cli
