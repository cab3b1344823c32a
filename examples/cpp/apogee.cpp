// Loads a vehicle file, sets its launch elevation (optional second argument, degrees), flies it
// with CVODE and prints the apogee. Built against the installed package (examples/cpp/CMakeLists.txt).
//   apogee VEHICLE.yaml [ELEVATION_DEG]
#include <balsim/balsim.hpp>

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s VEHICLE.yaml [ELEVATION_DEG]\n", argv[0]);
    return 2;
  }
  try {
    balsim::VehicleSpec spec = balsim::VehicleSpec::load(argv[1]);
    if (argc > 2) spec.set("launch.elevation_deg", std::stod(argv[2]));
    balsim::FlyOptions options;  // the options of `balsim run`; unset = the defaults / the file's
    options.rtol = 1e-10;
    const balsim::Flight f = balsim::fly(spec.vehicle(), options);
    if (!f.ok()) {
      std::fprintf(stderr, "solver failure: %s\n", f.summary["message"].get<std::string>().c_str());
      return 3;
    }
    std::printf("%s: apogee %.3f m at %.3f s, range %.3f m (balsim %s)\n", f.vehicle.name.c_str(),
                f.summary["apogee_m"].get<double>(), f.summary["apogee_time_s"].get<double>(),
                f.summary["range_m"].get<double>(), balsim::library_version());
    return 0;
  } catch (const balsim::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
