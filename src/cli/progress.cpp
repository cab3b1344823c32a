// balsim — the CLI's progress line (see progress.hpp).
#include "progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

namespace balsim::cli {

Progress::Progress(std::string what, long total, bool quiet)
    : what_(std::move(what)), total_(total), on_(!quiet && ::isatty(STDERR_FILENO) == 1),
      t0_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { finish(); }

void Progress::done(const std::string& item) {
  ++done_;
  draw(item, done_ == 1 || done_ == total_);
}

void Progress::starting(const std::string& item) { draw(item, done_ == 0); }

void Progress::draw(const std::string& item, bool force) {
  if (!on_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  const double s = std::chrono::duration<double>(now - t0_).count();
  std::string line = fmt::format("{}: {}", what_, done_);
  if (total_ > 0) line += fmt::format("/{}", total_);
  if (!item.empty()) line += " " + item;
  line += fmt::format(", {:.1f} s", s);
  if (total_ > 0 && done_ > 0 && done_ < total_) line += fmt::format(", ETA {:.0f} s", s / static_cast<double>(done_) * static_cast<double>(total_ - done_));
  // \r and clear to the end of the line (ANSI EL): a shorter line leaves no tail of the last.
  std::fprintf(stderr, "\r%s\x1b[K", line.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::clear() {
  if (!on_ || !drawn_) return;
  std::fprintf(stderr, "\r\x1b[K");
  std::fflush(stderr);
  drawn_ = false;
  last_ = {};
}

void Progress::finish() {
  if (on_ && drawn_) std::fprintf(stderr, "\n");
  on_ = false;
}

}  // namespace balsim::cli
