// balsim — internal to the CLI: the progress line of the commands that fly many flights
// (run with cases, converge, montecarlo, envelope). On a terminal (stderr is a tty and -q not
// given) one line is redrawn in place, at most five times a second and always for the first
// and the last item:
//   converge: 7/24 cvode rtol 1e-05 atol 1e-03, 3.2 s, ETA 8 s
// Otherwise nothing is written, so logs and test output stay clean.
#pragma once

#include <chrono>
#include <string>

namespace balsim::cli {

class Progress {
 public:
  /// `what`: the command ("converge"); `total`: the expected number of items (0: unknown, no
  /// ETA); `quiet`: -q given. Draws only when !quiet and stderr is a terminal.
  Progress(std::string what, long total, bool quiet);
  ~Progress();  ///< ends the line (finish())
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// One more item done; `item` says what it was (or, with starting(), what runs now).
  void done(const std::string& item = "");
  /// Item `done_count()+1` starts: shows it (the count stays).
  void starting(const std::string& item);
  void set_total(long total) { total_ = total; }
  long done_count() const { return done_; }
  bool on() const { return on_; }
  /// Erases the line, before other output to the terminal; the next item redraws it.
  void clear();
  /// Ends the line (a newline after the last redraw); later calls draw nothing.
  void finish();

 private:
  void draw(const std::string& item, bool force);
  std::string what_;
  long total_, done_ = 0;
  bool on_, drawn_ = false;
  std::chrono::steady_clock::time_point t0_, last_{};
};

}  // namespace balsim::cli
