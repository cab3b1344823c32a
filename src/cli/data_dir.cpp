// balsim CLI — where the data it ships with are: PREFIX/share/balsim (plotting scripts in
// scripts/, example vehicles in vehicles/), found relative to the running executable so that
// an installed balsim works from any directory with no source tree (no compiled-in path).
//   1. $BALSIM_DATA_DIR, if set;
//   2. EXE_DIR/../share/balsim   (installed: PREFIX/bin/balsim);
//   3. EXE_DIR/share/balsim      (the build tree: BUILD/balsim; CMake links BUILD/share/balsim/
//                                 scripts and vehicles to the source tree).
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "balsim/cli/commands.hpp"

namespace balsim::cli {

namespace fs = std::filesystem;

fs::path data_dir() {
  if (const char* env = std::getenv("BALSIM_DATA_DIR"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "share/balsim";
  const fs::path dir = exe.parent_path();
  for (const fs::path& c : {dir.parent_path() / "share" / "balsim", dir / "share" / "balsim"})
    if (fs::is_directory(c / "scripts", ec)) return c;
  return dir.parent_path() / "share" / "balsim";  // named in "not found" messages
}

fs::path script_path(const std::string& name) { return data_dir() / "scripts" / name; }

}  // namespace balsim::cli
