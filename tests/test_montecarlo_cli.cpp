// `balsim montecarlo` and `balsim envelope` as a user runs them: byte-identical samples.csv and
// stats.json for 1 and 2 threads and (when built with MPI) 2 MPI ranks; kill -9 in the middle
// and --resume giving the same files; bad input → exit 2 with nothing written; the envelope;
// MPI as a plugin (the executable does not link it; without the plugin, mpirun fails clearly).
#define BOOST_TEST_MODULE montecarlo_cli
#include <boost/test/unit_test.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_helpers.hpp"

using namespace balsim::testing;
namespace fs = std::filesystem;

namespace {

const std::string kVehicle = std::string(BALSIM_SOURCE_DIR) + "/vehicles/mk66_dispersion.yaml";
// Loose tolerances keep the test fast; the files' identity does not depend on them.
const std::string kStudy = "montecarlo '" + kVehicle + "' --samples 60 --seed 5 --rtol 1e-6 --atol 1e-4 --no-plots -q";

std::size_t lines_of(const fs::path& p) {
  const std::string s = slurp(p);
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

}  // namespace

BOOST_AUTO_TEST_CASE(threads_ranks_and_resume_give_identical_files) {
  const fs::path d = fresh_dir("mc", "repro");
  BOOST_TEST_REQUIRE(run_balsim(kStudy + " --threads 1 --output-dir '" + (d / "t1").string() + "'", d / "t1.log") == 0);
  BOOST_TEST_REQUIRE(run_balsim(kStudy + " --threads 2 --output-dir '" + (d / "t2").string() + "'", d / "t2.log") == 0);
  const std::string ref = slurp(d / "t1" / "samples.csv");
  BOOST_TEST(lines_of(d / "t1" / "samples.csv") == 61u);  // header + 60 samples
  BOOST_TEST(ref == slurp(d / "t2" / "samples.csv"));
  BOOST_TEST(slurp(d / "t1" / "stats.json") == slurp(d / "t2" / "stats.json"));
  const auto st = nlohmann::json::parse(slurp(d / "t1" / "stats.json"));
  BOOST_TEST(st["counts"]["ok"].get<long>() == 60);
  BOOST_TEST(st["impact"]["ellipses"].size() == 4u);
  BOOST_TEST(st.contains("formulation_note"));  // mk66 is axisymmetric; its dispersions are not

  // kill -9 while samples are being appended, then --resume: the same final files.
  const fs::path k = d / "killed";
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string cmd = "exec '" + std::string(BALSIM_BINARY) + "' " + kStudy + " --threads 2 --output-dir '" +
                            k.string() + "' > /dev/null 2>&1";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  std::size_t seen = 0;
  for (int i = 0; i < 3000 && (seen = lines_of(k / "samples.csv")) < 12; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  BOOST_TEST(WIFSIGNALED(status));  // really killed, not finished
  const std::size_t before = lines_of(k / "samples.csv");
  BOOST_TEST(before >= 12u);
  BOOST_TEST(before < 61u);
  BOOST_TEST_REQUIRE(run_balsim(kStudy + " --threads 1 --resume --output-dir '" + k.string() + "'", d / "r.log") == 0);
  BOOST_TEST(ref == slurp(k / "samples.csv"));
  BOOST_TEST(slurp(d / "t1" / "stats.json") == slurp(k / "stats.json"));
  // A second --resume has nothing to fly and changes nothing.
  BOOST_TEST_REQUIRE(run_balsim(kStudy + " --resume --output-dir '" + k.string() + "'", d / "r2.log") == 0);
  BOOST_TEST(ref == slurp(k / "samples.csv"));

#ifdef BALSIM_HAVE_MPI
  const std::string mpi = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -np 2 --oversubscribe '" +
                          std::string(BALSIM_BINARY) + "' " + kStudy + " --threads 1 --output-dir '" +
                          (d / "mpi").string() + "' > '" + (d / "mpi.log").string() + "' 2>&1";
  BOOST_TEST_REQUIRE(std::system(mpi.c_str()) == 0);
  BOOST_TEST(ref == slurp(d / "mpi" / "samples.csv"));
  BOOST_TEST(slurp(d / "t1" / "stats.json") == slurp(d / "mpi" / "stats.json"));
#endif
  fs::remove_all(d);
}

#ifdef BALSIM_HAVE_MPI
BOOST_AUTO_TEST_CASE(mpi_is_a_plugin_loaded_only_under_mpirun) {
  // The executable does not link Open MPI (CMakeLists.txt: balsim-mpi.so), so that a plain
  // `balsim run` does not load it; the mpirun test above shows the plugin is found and works.
  const fs::path d = fresh_dir("mc", "plugin");
  BOOST_TEST_REQUIRE(std::system(("readelf -d '" + std::string(BALSIM_BINARY) + "' > '" + (d / "dyn").string() +
                                  "'").c_str()) == 0);
  const std::string dyn = slurp(d / "dyn");
  BOOST_TEST(dyn.find("(NEEDED)") != std::string::npos);  // the listing is real: libc at least
  BOOST_TEST(dyn.find("libmpi") == std::string::npos);
  BOOST_TEST(dyn.find("libopen-") == std::string::npos);
  // A copy of the executable without its plugin, started as mpirun starts a rank: a clear
  // error naming the plugin (status 1), not each rank flying the whole study on its own.
  fs::copy_file(BALSIM_BINARY, d / "balsim");
  fs::permissions(d / "balsim", fs::perms::owner_exec, fs::perm_options::add);
  const std::string cmd = "OMPI_COMM_WORLD_SIZE=2 '" + (d / "balsim").string() + "' " + kStudy +
                          " --output-dir '" + (d / "o").string() + "' > '" + (d / "log").string() + "' 2>&1";
  const int st = std::system(cmd.c_str());
  BOOST_TEST(WIFEXITED(st));
  BOOST_TEST(WEXITSTATUS(st) == 1);
  BOOST_TEST(slurp(d / "log").find("MPI plugin balsim-mpi.so is not installed") != std::string::npos);
  BOOST_TEST(!fs::exists(d / "o" / "samples.csv"));
  fs::remove_all(d);
}
#endif

BOOST_AUTO_TEST_CASE(bad_dispersion_input_exits_2_and_writes_nothing) {
  const fs::path d = fresh_dir("mc", "bad");
  const fs::path bad = d / "bad.yaml";
  std::ofstream(bad) << "dispersions:\n  parameters:\n    - {path: launch.elevation_deg, normal: {sigma: -0.1}}\n";
  const fs::path out = d / "out";
  BOOST_TEST(run_balsim("montecarlo '" + kVehicle + "' -n 10 --dispersions '" + bad.string() + "' --output-dir '" +
                            out.string() + "'", d / "log") == 2);
  const std::string log = slurp(d / "log");
  BOOST_TEST(log.find(bad.string() + ":3:") != std::string::npos);
  BOOST_TEST(log.find("dispersions.parameters[0].normal.sigma") != std::string::npos);
  BOOST_TEST(!fs::exists(out));
  fs::remove_all(d);
}

BOOST_AUTO_TEST_CASE(failed_samples_are_recorded_and_excluded) {
  // A thrust point radius drawn about 0 with a normal goes negative in about half the samples:
  // those vehicles are invalid, recorded with the reason, counted and left out of the statistics.
  const fs::path d = fresh_dir("mc", "invalid");
  const fs::path f = d / "r.yaml";
  std::ofstream(f) << "dispersions:\n  parameters:\n    - {path: \"stages[0].thrust_point.r_m\", normal: {sigma: 0.001}}\n";
  BOOST_TEST_REQUIRE(run_balsim("montecarlo '" + kVehicle + "' -n 20 --rtol 1e-6 --atol 1e-4 --no-plots -q --dispersions '" +
                                    f.string() + "' --output-dir '" + (d / "o").string() + "'", d / "log") == 0);
  const auto st = nlohmann::json::parse(slurp(d / "o" / "stats.json"));
  const long ok = st["counts"]["ok"].get<long>(), bad = st["counts"]["excluded"].get<long>();
  BOOST_TEST(ok + bad == 20);
  BOOST_TEST(bad > 0);
  BOOST_TEST(st["outcomes"]["apogee [m]"]["n"].get<long>() == ok);
  const std::string csv = slurp(d / "o" / "samples.csv");
  BOOST_TEST(csv.find("invalid") != std::string::npos);
  BOOST_TEST(csv.find("expected a radius >= 0") != std::string::npos);
  fs::remove_all(d);
}

BOOST_AUTO_TEST_CASE(envelope_finds_the_maximum_range) {
  // The Mk66's maximum range: near 39 deg (the validation note finds 7.88 km at 38.98 deg with
  // the full tolerance); here the search must return a bracket no wider than its tolerance and a
  // range no smaller than the 30 deg (nominal) and 45 deg flights.
  const fs::path d = fresh_dir("mc", "env");
  BOOST_TEST_REQUIRE(run_balsim("envelope '" + std::string(BALSIM_SOURCE_DIR) +
                                    "/vehicles/mk66.yaml' --tolerance 0.05 --rtol 1e-6 --atol 1e-4 --no-plots -q "
                                    "--output-dir '" + d.string() + "'", d / "log") == 0);
  const auto e = nlohmann::json::parse(slurp(d / "envelope.json"));
  const auto& m = e["max_range"];
  BOOST_TEST(m["elevation_bracket_deg"][1].get<double>() - m["elevation_bracket_deg"][0].get<double>() <= 0.05);
  BOOST_TEST(m["elevation_deg"].get<double>() > 35.0);
  BOOST_TEST(m["elevation_deg"].get<double>() < 43.0);
  BOOST_TEST(m["ground_range_m"].get<double>() >= e["nominal"]["ground_range_m"].get<double>());
  BOOST_TEST(e["failure_modes"].size() == 5u);  // one stage: no ignition, burnout at 0/25/50/75 %
  // Burning longer goes farther: 25 % < 50 % < 75 % < nominal ground range.
  const auto gr = [&](int k) { return e["failure_modes"][k]["ground_range_m"].get<double>(); };
  BOOST_TEST(gr(2) < gr(3));
  BOOST_TEST(gr(3) < gr(4));
  BOOST_TEST(gr(4) < e["nominal"]["ground_range_m"].get<double>());
  fs::remove_all(d);
}

BOOST_AUTO_TEST_CASE(linear_method_matches_the_closed_form_of_an_azimuth_rotation) {
  // On the flat, still Earth (the Mk 66 file has no wind) turning the launcher by Δ about z_I
  // turns the whole flight rigidly, so the impact moves on a circle of the nominal ground range
  // R about the launcher: (down, cross) = R (cos(φ0 + Δ), sin(φ0 + Δ)), φ0 the nominal impact's
  // bearing. The central difference at ±σ is then exactly
  //   σ ∂(down, cross)/∂Δ = R sin σ (−sin φ0, cos φ0)   (σ in radians),
  // and the apogee does not move. A second, independent input (elevation) checks that the
  // covariance is assembled as Σ_k σ_k² J_k J_kᵀ from the per-input terms.
  const fs::path d = fresh_dir("mc", "linear");
  const fs::path f = d / "az.yaml";
  std::ofstream(f) << "dispersions:\n  parameters:\n"
                      "    - {path: launch.azimuth_deg, normal: {sigma: 1.0}}\n"
                      "    - {path: launch.elevation_deg, normal: {sigma: 0.2}}\n";
  BOOST_TEST_REQUIRE(run_balsim("montecarlo '" + kVehicle + "' -n 8 --integrator cvode --accuracy reference --method linear "
                                    "--no-plots -q --dispersions '" + f.string() + "' --output-dir '" +
                                    (d / "o").string() + "'", d / "log") == 0);
  const auto l = nlohmann::json::parse(slurp(d / "o" / "linear.json"));
  const double down0 = l["center"]["downrange_m"].get<double>(), cross0 = l["center"]["crossrange_m"].get<double>();
  const double R = std::hypot(down0, cross0), phi0 = std::atan2(cross0, down0);
  const double sigma_rad = 1.0 * M_PI / 180.0;
  BOOST_TEST_REQUIRE(l["terms"].size() == 2u);
  const auto& az = l["terms"][0];
  BOOST_TEST_REQUIRE(az["parameter"].get<std::string>() == "launch.azimuth_deg");
  const double s_az = az["sigma"].get<double>();
  // The reference preset's position error is below 1 mm (docs/integrators.md); each difference
  // quotient times σ carries about that error, so 1 cm is a tenfold margin on 134 m.
  BOOST_TEST(std::abs(az["d_crossrange"].get<double>() * s_az - R * std::sin(sigma_rad) * std::cos(phi0)) < 0.01);
  BOOST_TEST(std::abs(az["d_downrange"].get<double>() * s_az + R * std::sin(sigma_rad) * std::sin(phi0)) < 0.01);
  BOOST_TEST(std::abs(az["d_apogee"].get<double>() * s_az) < 0.01);
  // Assembly: C = Σ_k σ_k² J_k J_kᵀ over the two independent inputs (round-off only: 1e-12 relative).
  double cxx = 0, cxy = 0, cyy = 0, vcross = 0;
  for (const auto& t : l["terms"]) {
    const double s2 = t["sigma"].get<double>() * t["sigma"].get<double>();
    const double jx = t["d_impact_x"].get<double>(), jy = t["d_impact_y"].get<double>();
    cxx += s2 * jx * jx;
    cxy += s2 * jx * jy;
    cyy += s2 * jy * jy;
    vcross += s2 * t["d_crossrange"].get<double>() * t["d_crossrange"].get<double>();
  }
  const auto& C = l["covariance_m2"];
  BOOST_TEST(C[0][0].get<double>() == cxx, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(C[0][1].get<double>() == cxy, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(C[1][1].get<double>() == cyy, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(l["sd_m"]["crossrange"].get<double>() == std::sqrt(vcross), boost::test_tools::tolerance(1e-12));
  fs::remove_all(d);
}
