// balsim validation programs — the parts every check shares: writing its report (markdown for
// REPORT.md, JSON for the plots; atomically, like every balsim output) with the PASS/FAIL line,
// and the `--vehicle FILE --out DIR [--quiet]` command line of the single-vehicle checks.
#pragma once

#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "balsim/io/output.hpp"

namespace balsim::validation {

/// x with `digits` significant digits (printf %.*g), for the report tables.
inline std::string sig(double x, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, x);
  return b;
}

/// Writes OUT/STEM.md and OUT/STEM.json, prints the markdown unless quiet, then
/// "LABEL: PASS|FAIL"; returns the process exit status (0 pass, 1 fail).
inline int write_check_report(const std::filesystem::path& out, const std::string& stem, const std::string& md,
                              const nlohmann::json& j, bool pass, bool quiet, const std::string& label) {
  std::filesystem::create_directories(out);
  write_file_atomic(out / (stem + ".md"), md);
  write_file_atomic(out / (stem + ".json"), j.dump(1));
  if (!quiet) std::cout << md;
  std::cout << label << ": " << (pass ? "PASS" : "FAIL") << "\n";
  return pass ? 0 : 1;
}

/// main() of a check on one vehicle file: parses --vehicle, --out, --quiet and calls
/// run(file, out, quiet); usage errors and exceptions exit with status 2.
template <class Run>
int vehicle_check_main(int argc, char** argv, const std::string& name, Run run) {
  std::filesystem::path file, out = "validation-out";
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--vehicle" && i + 1 < argc) file = argv[++i];
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--quiet") quiet = true;
    else {
      std::cerr << "usage: " << name << " --vehicle FILE --out DIR [--quiet]\n";
      return 2;
    }
  }
  try {
    return run(file, out, quiet);
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  }
}

}  // namespace balsim::validation
