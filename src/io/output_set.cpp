// balsim — a run's output files as one set (see balsim/io/output_set.hpp).
#include "balsim/io/output_set.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <mutex>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <stdexcept>

#include "balsim/error.hpp"

namespace balsim {

namespace fs = std::filesystem;

// ---- temporaries deleted on SIGINT / SIGTERM ------------------------------------------------

namespace {

std::vector<std::string>& registry() {
  static std::vector<std::string> r;
  return r;
}

/// Blocks SIGINT and SIGTERM for its lifetime (the handler never sees a registry in change).
class SignalBlock {
 public:
  SignalBlock() {
    sigset_t s;
    sigemptyset(&s);
    sigaddset(&s, SIGINT);
    sigaddset(&s, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &s, &old_);
  }
  ~SignalBlock() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }

 private:
  sigset_t old_;
};

extern "C" void cleanup_and_die(int sig) {
  // Only async-signal-safe calls: unlink, rmdir, signal, raise.
  const auto& r = registry();
  for (auto it = r.rbegin(); it != r.rend(); ++it)
    if (::unlink(it->c_str()) != 0) ::rmdir(it->c_str());
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

[[noreturn]] void fail_errno(const std::string& what, const fs::path& p, int err) {
  throw std::runtime_error(what + " " + p.string() + ": " + std::strerror(err));
}

/// Writes `content` to a new file `p` (O_EXCL: never follows or reuses an existing path).
void write_new_file(const fs::path& p, const std::string& content) {
  const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) fail_errno("cannot create", p, errno);
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : ENOSPC;
      ::close(fd);
      fail_errno("cannot write", p, err);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) fail_errno("cannot write", p, errno);
}

/// Names of a directory's entries that an earlier run wrote: its manifest's lines, or, for a
/// set written before manifests existed, the run's file names and directories that hold a
/// summary.json (its cases).
std::set<std::string> set_entries(const fs::path& d) {
  std::set<std::string> out{kSetManifest};
  std::ifstream m(d / kSetManifest);
  if (m) {
    for (std::string line; std::getline(m, line);)
      if (!line.empty()) out.insert(line);
    return out;
  }
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(d, ec)) {
    const std::string n = e.path().filename().string();
    if (n == "trajectory.csv" || n == "events.csv" || n == "summary.json" || n == "tables.txt" || n == "cases.csv" ||
        (e.is_directory(ec) && fs::exists(e.path() / "summary.json", ec)))
      out.insert(n);
  }
  return out;
}

/// ".NAME" + suffix, next to `dir` (built with append: GCC 12 warns falsely, -Wrestrict, on "." + s).
fs::path hidden_sibling(const fs::path& dir, const std::string& suffix) {
  std::string n = ".";
  n.append(dir.filename().string()).append(suffix);
  return dir.parent_path() / n;
}

}  // namespace

void install_cleanup_handlers() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  struct sigaction sa {};
  sa.sa_handler = cleanup_and_die;
  sigemptyset(&sa.sa_mask);
  sigaddset(&sa.sa_mask, SIGINT);
  sigaddset(&sa.sa_mask, SIGTERM);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// Threads of one study may write files at once: the registry is guarded by a mutex (the signal
// handler only reads it, with the signals blocked while a thread changes it).
std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}

void register_temporary(const std::string& path) {
  const SignalBlock block;
  const std::lock_guard lock(registry_mutex());
  registry().push_back(path);
}

void unregister_temporary(const std::string& path) {
  const SignalBlock block;
  const std::lock_guard lock(registry_mutex());
  auto& r = registry();
  const auto it = std::find(r.rbegin(), r.rend(), path);
  if (it != r.rend()) r.erase(std::next(it).base());
}

// ---- OutputSet ---------------------------------------------------------------------------------

OutputSet::OutputSet(const fs::path& dir) {
  fs::path d = fs::absolute(dir).lexically_normal();
  if (d.filename().empty()) d = d.parent_path();  // "out/x/" → "out/x"
  dir_ = d;
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  const auto [mis, _] = std::mismatch(dir_.begin(), dir_.end(), cwd.begin(), cwd.end());
  if (!ec && mis == dir_.end())
    throw InputError("--output-dir", "'" + dir.string() + "' is the current directory or contains it; expected "
                                     "a directory for the run's files (it is replaced as a whole)");
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec))
    throw InputError("--output-dir", "'" + dir.string() + "' exists and is not a directory; expected a directory");
  fs::create_directories(dir_.parent_path());
  staging_ = hidden_sibling(dir_, ".balsim-new." + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);  // a leftover of an earlier process with our pid
  {
    const SignalBlock block;
    if (::mkdir(staging_.c_str(), 0755) != 0) fail_errno("cannot create", staging_, errno);
    created_.push_back(staging_.string());
    registry().push_back(staging_.string());
  }
}

OutputSet::~OutputSet() {
  if (committed_) return;
  const SignalBlock block;
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) {
    if (::unlink(it->c_str()) != 0) ::rmdir(it->c_str());
    auto& r = registry();
    const auto jt = std::find(r.rbegin(), r.rend(), *it);
    if (jt != r.rend()) r.erase(std::next(jt).base());
  }
}

void OutputSet::write(const fs::path& relative, const std::string& content) {
  if (committed_) throw std::logic_error("OutputSet::write after commit");
  fs::path at = staging_;
  const fs::path parent = relative.parent_path();
  for (const fs::path& part : parent) {  // each directory of the set once, registered for cleanup
    at /= part;
    const SignalBlock block;
    if (::mkdir(at.c_str(), 0755) == 0) {
      created_.push_back(at.string());
      registry().push_back(at.string());
    } else if (errno != EEXIST) {
      fail_errno("cannot create", at, errno);
    }
  }
  const fs::path file = staging_ / relative;
  {
    const SignalBlock block;
    created_.push_back(file.string());
    registry().push_back(file.string());
  }
  write_new_file(file, content);
  const std::string top = relative.begin()->string();
  if (std::find(entries_.begin(), entries_.end(), top) == entries_.end()) entries_.push_back(top);
}

void OutputSet::commit() {
  if (committed_) return;
  std::string manifest;
  for (const auto& e : entries_) manifest += e + "\n";
  write(kSetManifest, manifest);

  const SignalBlock block;  // the swap and the clean-up of the old set run to their end
  const fs::path lock_path = hidden_sibling(dir_, ".balsim-lock");
  const int lock = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock < 0) fail_errno("cannot create the lock file", lock_path, errno);
  while (::flock(lock, LOCK_EX) != 0 && errno == EINTR) {
  }
  struct Unlock {
    int fd;
    ~Unlock() { ::close(fd); }  // releases the flock
  } unlock{lock};

  std::error_code ec;
  if (!fs::exists(dir_, ec)) {
    if (::rename(staging_.c_str(), dir_.c_str()) != 0) fail_errno("cannot rename the new set to", dir_, errno);
  } else {
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE) != 0) {
      if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP)
        fail_errno("cannot swap the new set into", dir_, errno);
      // A file system without RENAME_EXCHANGE: two renames (DIR is briefly absent, never mixed).
      const fs::path old = staging_.string() + ".old";
      if (::rename(dir_.c_str(), old.c_str()) != 0) fail_errno("cannot move the old set from", dir_, errno);
      if (::rename(staging_.c_str(), dir_.c_str()) != 0) {
        const int err = errno;
        ::rename(old.c_str(), dir_.c_str());
        fail_errno("cannot rename the new set to", dir_, err);
      }
      ::rename(old.c_str(), staging_.c_str());
    }
    // staging_ now holds the old DIR: keep what no run wrote, delete the old set.
    const std::set<std::string> old_set = set_entries(staging_);
    for (const auto& e : fs::directory_iterator(staging_, ec)) {
      const std::string n = e.path().filename().string();
      if (old_set.count(n) || std::find(entries_.begin(), entries_.end(), n) != entries_.end()) continue;
      std::error_code mv;
      fs::rename(e.path(), dir_ / n, mv);
    }
    fs::remove_all(staging_, ec);
  }
  committed_ = true;
  auto& r = registry();
  for (const auto& c : created_) {
    const auto jt = std::find(r.rbegin(), r.rend(), c);
    if (jt != r.rend()) r.erase(std::next(jt).base());
  }
}

}  // namespace balsim
