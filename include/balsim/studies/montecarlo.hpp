// balsim — the Monte Carlo runner: samples.csv, resume, threads (docs/dispersion.md).
//
// samples.csv: one header line, then one line per sample:
//   sample, status, <drawn values (draw_columns)>, <outcomes (outcome_columns)>, reason
// numbers with 17 significant digits (they read back to the same doubles). While a run goes,
// each finished sample is appended and flushed in completion order; at the end the file is
// rewritten atomically in sample order, so that its final bytes do not depend on the thread
// count, the process count or interruptions. --resume reads what is there (dropping a last line
// that a kill cut short), flies only the missing samples and ends with the same file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "balsim/model/vehicle.hpp"
#include "balsim/sim/simulation.hpp"
#include "balsim/studies/dispersion.hpp"
#include "balsim/studies/flight_engine.hpp"

namespace balsim::studies {

struct Study {
  DispersionSpec spec;
  Vehicle nominal;        ///< the vehicle every sample perturbs (formulation already resolved)
  RunOptions run;         ///< integrator settings of every flight
  std::uint64_t seed = 1;
  long samples = 0;
  std::string formulation_note;  ///< non-empty when the formulation was changed (see fly_nominal)
};

/// The integrator of every flight of a study, as the options of `balsim montecarlo` and
/// `balsim envelope` (and balsim.montecarlo() in Python) give it; the defaults are the study
/// defaults of docs/dispersion.md, "Integrator settings".
struct StudyIntegrator {
  std::string integrator = "erk";       ///< erk | cvode | rk4
  std::string accuracy = "dispersion";  ///< cvode/erk preset (integrators/accuracy.hpp)
  std::string erk_table = "cash-karp-6-4-5";
  std::optional<double> rtol, atol, dt_burn, dt_coast;  ///< override the preset / the file's steps
};
/// The integrator settings of those options (InputError for an unknown preset or table).
RunOptions study_run_options(const StudyIntegrator& in);
/// Those settings as stats.json's "settings" (integrator, accuracy, table, rtol, atol, atol_groups).
nlohmann::json study_settings_json(const StudyIntegrator& in, const RunOptions& run);

/// Throws InputError (located at the section) when the spec disperses nothing.
void check_something_dispersed(const DispersionSpec& spec);

/// Resolves the formulation: an 'axisymmetric' / 'nonrolling' vehicle whose dispersions break
/// the symmetry flies every sample (and the nominal) with 'general' (the same equations with the
/// full inertia tensor, SM 1081 (2.3,16–17)); the returned note says so ("" when unchanged).
std::string resolve_formulation(Vehicle& nominal, const DispersionSpec& spec);

/// The header line of samples.csv (no newline).
std::string samples_header(const Study& s);
/// One line of samples.csv for sample i (no newline) into `line`: draws, flies and formats,
/// with the thread's workspace `ws` (built on s.nominal): the
/// draw, the vehicle, the outcome `o` and the line reuse their storage from one sample to the next.
void sample_line(const Study& s, const FlightEngine& engine, std::uint64_t i, SampleWorkspace& ws, Outcome& o,
                 std::string& line);
/// Sample i's line of samples.csv (no newline) from its draw and outcome, written into `line`
/// (cleared first; no allocation once its capacity holds a line of this study).
void format_sample_line(std::string& line, std::uint64_t i, const Draw& d, const Outcome& o);

/// Existing samples.csv content: lines by sample index (complete, well-formed lines only).
struct Journal {
  std::vector<std::string> lines;  ///< "" where missing; size = samples
  long present = 0;
  std::uintmax_t valid_bytes = 0;  ///< bytes up to the end of the last complete line
};
/// Reads `path` (which may not exist); InputError when its header differs from `header`.
Journal read_journal(const std::filesystem::path& path, const std::string& header, long samples);

struct RunnerOptions {
  int threads = 1;
  /// Called on the calling thread for every finished sample (its line, without newline).
  std::function<void(std::uint64_t, const std::string&)> on_line;
  /// Called on the calling thread between results (MPI polling); may be empty.
  std::function<void()> poll;
};

/// Flies `indices` with `threads` worker threads; results are handed to on_line on the calling
/// thread in completion order.
void run_indices(const Study& s, const std::vector<std::uint64_t>& indices, const RunnerOptions& o);

/// Every sample of the study flown in memory with `threads` workers: samples.csv's final text
/// (header, then one line per sample in index order) — the bytes `balsim montecarlo` writes.
std::string fly_samples(const Study& s, int threads);

/// A parsed samples.csv.
struct SampleTable {
  std::vector<std::string> columns;            ///< header names (with units)
  std::vector<std::vector<double>> values;     ///< per sample: every numeric column (status → 0/1 ok)
  std::vector<std::string> status, reason;
  std::size_t column(const std::string& name) const;  ///< std::out_of_range when absent
};
SampleTable parse_samples(const std::string& csv_text);

}  // namespace balsim::studies
