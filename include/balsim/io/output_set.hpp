// balsim — the files of one run as a set: a reader of the output directory sees the complete
// set of one run (trajectory.csv, events.csv, summary.json, tables.txt, cases.csv, one
// directory per case), never files of two runs side by side.
//
// The set is written into a hidden staging directory next to DIR (".NAME.balsim-new.PID"),
// then swapped with DIR in one rename (renameat2 RENAME_EXCHANGE; a plain rename when DIR does
// not exist yet) under an exclusive lock (flock on ".NAME.balsim-lock"), so concurrent runs
// commit one after the other and the last one wins whole. Entries of the old DIR that no run
// wrote (a `converge/` directory, the user's own files) are moved into the new DIR; the old
// set is deleted. Each set carries a manifest ".balsim-set" naming its entries.
//
// A failure before the commit (a full disk, an exception) deletes the staging directory and
// leaves DIR as it was; SIGINT and SIGTERM delete it too (install_cleanup_handlers()); SIGKILL
// can leave the hidden staging directory behind, but DIR itself still holds the old set.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace balsim {

/// On SIGINT or SIGTERM: delete every registered temporary (staging directories, the
/// temporaries of write_file_atomic), then die of the signal as usual. Idempotent.
void install_cleanup_handlers();

/// Temporaries deleted by the signal handlers (files and directories, deleted in reverse
/// order of registration). Both block SIGINT/SIGTERM while they change the registry.
void register_temporary(const std::string& path);
void unregister_temporary(const std::string& path);

class OutputSet {
 public:
  /// Prepares a new set for directory `dir` (created when missing; its parent too). Throws
  /// InputError (key "--output-dir") for a path that is a file or the current directory or
  /// one of its parents.
  explicit OutputSet(const std::filesystem::path& dir);
  ~OutputSet();  ///< deletes the staging directory unless committed
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  /// Writes one file of the set; `relative` is e.g. "summary.json" or "case1/summary.json".
  /// Throws std::runtime_error when the file cannot be written completely (e.g. a full disk).
  void write(const std::filesystem::path& relative, const std::string& content);
  /// Puts the set in place (see above). Throws std::runtime_error on failure (DIR unchanged).
  void commit();

  const std::filesystem::path& dir() const noexcept { return dir_; }
  const std::filesystem::path& staging() const noexcept { return staging_; }

 private:
  std::filesystem::path dir_, staging_;
  std::vector<std::string> entries_;  ///< top-level names written (the manifest)
  std::vector<std::string> created_;  ///< staging paths in creation order (for cleanup)
  bool committed_ = false;
};

/// The manifest's name inside a set.
inline constexpr const char* kSetManifest = ".balsim-set";

}  // namespace balsim
