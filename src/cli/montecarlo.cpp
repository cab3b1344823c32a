// `balsim montecarlo`: a seeded, threaded (and with MPI distributed), resumable dispersion
// study: samples.csv, stats.json, footprint.png, histograms.png (docs/dispersion.md).
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <thread>

#include <nlohmann/json.hpp>

#include "balsim/cli/commands.hpp"
#include "option_checks.hpp"
#include "balsim/error.hpp"
#include "balsim/io/dispersion_yaml.hpp"
#include "balsim/io/output.hpp"
#include "balsim/studies/linear.hpp"
#include "balsim/studies/montecarlo.hpp"
#include "balsim/studies/report.hpp"
#include "mpi_world.hpp"
#include "progress.hpp"
#include "study_common.hpp"

namespace balsim::cli {

namespace fs = std::filesystem;
using namespace balsim::studies;

namespace {

struct McArgs {
  StudyInput in;
  long samples = 0;
  std::uint64_t seed = 1;
  int threads = 0;
  std::string output_dir, method = "montecarlo";
  bool resume = false;
  double confidence = 0.95;
};

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

int cmd_montecarlo(const McArgs& a) {
  MpiWorld& mpi = MpiWorld::get();
  const bool root = mpi.rank() == 0;
  // Everything is read and checked before anything is written (bad input: exit 2, no files).
  LoadedStudy ls = load_study(a.in);
  Study st;
  st.spec = std::move(ls.spec);
  st.nominal = std::move(ls.nominal);
  st.run = ls.run;
  st.seed = a.seed;
  st.samples = a.samples;
  st.formulation_note = resolve_formulation(st.nominal, st.spec);
  check_something_dispersed(st.spec);
  const fs::path dir = a.output_dir.empty() ? fs::path("out") / (fs::path(a.in.vehicle).stem().string() + "_mc")
                                            : fs::path(a.output_dir);
  const int threads = a.threads > 0 ? a.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::string header = samples_header(st);
  const fs::path csv = dir / "samples.csv", meta = dir / "run.json";
  const nlohmann::json run_meta = {{"seed", a.seed},
                                   {"samples", a.samples},
                                   {"fingerprint", fmt::format("{:016x}", fnv1a(ls.fingerprint))},
                                   {"vehicle", a.in.vehicle},
                                   {"dispersions", st.spec.source}};

  // Rank 0 owns the files; the pending list goes to every rank.
  std::vector<std::uint64_t> pending;
  std::FILE* out = nullptr;
  if (root) {
    if (a.resume) {
      if (!fs::exists(meta)) throw InputError(meta.string(), 0, 0, "", "--resume: no run.json here; expected a "
                                                                        "directory an earlier montecarlo run wrote");
      const auto old = nlohmann::json::parse(read_text_file(meta.string()));
      if (old["fingerprint"] != run_meta["fingerprint"] || old["seed"] != run_meta["seed"] ||
          old["samples"] != run_meta["samples"])
        throw InputError(meta.string(), 0, 0, "", "--resume: this directory holds a different study (vehicle, "
                                                  "dispersions, seed, samples or integrator settings differ)");
    }
    const Journal j = a.resume ? read_journal(csv, header, a.samples) : Journal{};
    fs::create_directories(dir);
    if (!a.resume) {
      std::error_code ec;
      for (const char* f : {"samples.csv", "stats.json", "footprint.png", "histograms.png", "linear.json"})
        fs::remove(dir / f, ec);
      write_file_atomic(meta, run_meta.dump(2) + "\n");
    }
    if (a.resume && fs::exists(csv)) fs::resize_file(csv, j.valid_bytes);  // drop a line a kill cut short
    out = std::fopen(csv.string().c_str(), "ab");
    if (!out) throw std::runtime_error("cannot open " + csv.string() + " for appending");
    if (!a.resume || j.valid_bytes == 0) std::fprintf(out, "%s\n", header.c_str());
    std::fflush(out);
    for (long i = 0; i < a.samples; ++i)
      if (!a.resume || j.lines[static_cast<std::size_t>(i)].empty()) pending.push_back(static_cast<std::uint64_t>(i));
    if (a.resume && !a.in.quiet)
      std::printf("resume: %ld of %ld samples present, %zu to fly\n", j.present, a.samples, pending.size());
  }
  mpi.broadcast(pending);
  std::vector<std::uint64_t> mine;
  for (std::size_t k = 0; k < pending.size(); ++k)
    if (static_cast<int>(k % static_cast<std::size_t>(mpi.size())) == mpi.rank()) mine.push_back(pending[k]);

  Progress progress("montecarlo", static_cast<long>(pending.size()), a.in.quiet || !root);
  const auto append = [&](const std::string& line) {
    std::fwrite(line.data(), 1, line.size(), out);
    std::fputc('\n', out);
    std::fflush(out);  // each finished sample is on disk before the next
    progress.done();
  };
  const auto t0 = std::chrono::steady_clock::now();
  RunnerOptions ro;
  ro.threads = threads;
  if (root) {
    ro.on_line = [&](std::uint64_t, const std::string& line) { append(line); };
    if (mpi.size() > 1) ro.poll = [&] { mpi.receive_lines(append); };
  } else {
    ro.on_line = [&](std::uint64_t, const std::string& line) { mpi.send_line(line); };
  }
  run_indices(st, mine, ro);
  if (!root) {
    mpi.send_done();
    return 0;
  }
  mpi.finish_receiving(append);
  progress.finish();
  std::fclose(out);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // The final file: every sample in index order, written atomically.
  const Journal j = read_journal(csv, header, a.samples);
  if (j.present != a.samples)
    throw std::runtime_error(fmt::format("samples.csv holds {} of {} samples after the run", j.present, a.samples));
  std::string text = header + "\n";
  for (const auto& l : j.lines) text += l + "\n";
  write_file_atomic(csv, text);

  nlohmann::json stats = montecarlo_stats(text, st, a.confidence, study_settings_json(a.in, st.run));
  if (a.method == "linear") {
    const FlightEngine engine(st.run, st.nominal.launch.psi0_rad);
    const LinearStudy lin = linear_study(st, engine);
    nlohmann::json lj = linear_json(lin, stats);
    write_file_atomic(dir / "linear.json", lj.dump(2) + "\n");
    stats["linear_comparison"] = lj["comparison"];
    if (!a.in.quiet) std::cout << linear_text(lj);
  }
  write_file_atomic(dir / "stats.json", stats.dump(2) + "\n");
  if (!a.in.quiet) {
    std::cout << stats_text(stats);
    std::cout << fmt::format("flew {} samples in {:.2f} s ({:.0f} samples/s, {} threads x {} ranks)\n",
                             pending.size(), seconds, seconds > 0 ? static_cast<double>(pending.size()) / seconds : 0.0,
                             threads, mpi.size());
  }
  if (!a.in.no_plots) {
    const std::string problem = run_python_script(a.in.python, footprint_script(a.in), {"montecarlo", dir.string()},
                                                  dir, {"footprint.png", "histograms.png"});
    if (!problem.empty()) {
      std::fprintf(stderr, "balsim: warning: no plots: %s\n", problem.c_str());
      return 1;
    }
  }
  if (!a.in.quiet) std::cout << "wrote " << dir.string() << "/{samples.csv, stats.json" << (a.in.no_plots ? "" : ", footprint.png, histograms.png")
                             << (a.method != "montecarlo" ? ", linear.json" : "") << "}\n";
  return 0;
}

}  // namespace

void register_montecarlo(CLI::App& app, Commands& out) {
  auto a = std::make_shared<McArgs>();
  CLI::App* cmd = app.add_subcommand("montecarlo", "Monte Carlo dispersion study (docs/dispersion.md)");
  add_study_options(*cmd, a->in);
  cmd->add_option("--samples,-n", a->samples, "number of samples")->required()->check(positive_number());
  cmd->add_option("--seed", a->seed, "seed (sample i's draws depend only on seed and i; default 1)");
  cmd->add_option("--threads,-j", a->threads, "worker threads (default: all cores)")->check(non_negative_number());
  cmd->add_option("--output-dir", a->output_dir, "where to write (default out/<file stem>_mc)");
  cmd->add_flag("--resume", a->resume, "fly only the samples missing from DIR/samples.csv (same study)");
  cmd->add_option("--method", a->method,
                  "montecarlo (default) | linear: linear adds the linearised cross-check "
                  "(central differences, J S J^T) to the Monte Carlo run: linear.json, ellipses in footprint.png")
      ->check(CLI::IsMember({"montecarlo", "linear"}));
  cmd->add_option("--confidence", a->confidence, "confidence of every interval (default 0.95)")
      ->check(number_range(0.5, 0.9999));
  cmd->footer("Writes DIR/samples.csv (appended as samples finish; sorted at the end), DIR/run.json,\n"
              "DIR/stats.json, DIR/footprint.png, DIR/histograms.png. With MPI: mpirun -np K balsim montecarlo ...\n"
              "(rank 0 writes). Exit 0 ok, 2 bad input (nothing written), 1 other errors.");
  out.push_back({cmd, [a] { return cmd_montecarlo(*a); }});
}

}  // namespace balsim::cli
