// balsim — MPI transport of `balsim montecarlo` (see mpi_world.hpp).
#include "mpi_world.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

#ifdef BALSIM_HAVE_MPI
#include <dlfcn.h>
#endif

#include "mpi_plugin.hpp"

namespace balsim::cli {

namespace {
[[maybe_unused]] constexpr int kLine = 1, kDone = 2;

#ifdef BALSIM_HAVE_MPI
/// The plugin next to the executable (the build tree: BUILD/balsim, BUILD/balsim-mpi.so), else
/// in PREFIX/<libdir>/balsim (installed: PREFIX/bin/balsim). RTLD_GLOBAL: Open MPI's own
/// components, which it dlopens in MPI_Init, resolve symbols of libmpi and libopen-pal.
const BalsimMpiApi* load_plugin() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
  const fs::path candidates[] = {dir / kBalsimMpiPlugin,
                                 dir.parent_path() / BALSIM_INSTALL_LIBDIR / "balsim" / kBalsimMpiPlugin};
  std::string tried;
  for (const fs::path& p : candidates) {
    if (!fs::exists(p, ec)) {
      tried += (tried.empty() ? "" : ", ") + p.string();
      continue;
    }
    void* h = dlopen(p.c_str(), RTLD_NOW | RTLD_GLOBAL);
    if (h == nullptr) throw std::runtime_error("cannot load the MPI plugin " + p.string() + ": " + dlerror());
    auto entry = reinterpret_cast<const BalsimMpiApi* (*)()>(dlsym(h, "balsim_mpi_api"));
    const BalsimMpiApi* api = entry != nullptr ? entry() : nullptr;
    if (api == nullptr || api->abi != kBalsimMpiAbi)
      throw std::runtime_error("the MPI plugin " + p.string() + " is not the one this balsim was built with");
    return api;
  }
  throw std::runtime_error("started by mpirun, but the MPI plugin " + std::string(kBalsimMpiPlugin) +
                           " is not installed (looked for " + tried + ")");
}
#endif
}  // namespace

MpiWorld& MpiWorld::get() {
  static MpiWorld w;
  return w;
}

MpiWorld::MpiWorld() {
#ifdef BALSIM_HAVE_MPI
  if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMI_SIZE")) return;
  const BalsimMpiApi* api = load_plugin();
  api->init(&rank_, &size_);
  api_ = api;
#endif
}

MpiWorld::~MpiWorld() {
  if (api_ != nullptr) api_->finalize();
}

void MpiWorld::broadcast(std::vector<std::uint64_t>& v) {
  if (size_ == 1) return;
  unsigned long long n = v.size();
  api_->broadcast_count(&n);
  v.resize(n);
  if (n > 0) api_->broadcast_u64(v.data(), static_cast<int>(n));
}

void MpiWorld::send_line(const std::string& line) {
  if (api_ != nullptr) api_->send(line.data(), static_cast<int>(line.size()), kLine);
}

void MpiWorld::send_done() {
  if (api_ != nullptr) api_->send(nullptr, 0, kDone);
}

bool MpiWorld::receive_one(const std::function<void(const std::string&)>& sink, bool block) {
  if (api_ == nullptr) return false;
  int source = 0, tag = 0, count = 0;
  if (!api_->probe(block ? 1 : 0, &source, &tag, &count)) return false;
  std::string buf(static_cast<std::size_t>(count), '\0');
  api_->receive(buf.data(), count, source, tag);
  if (tag == kDone) ++done_;
  else sink(buf);
  return true;
}

void MpiWorld::receive_lines(const std::function<void(const std::string&)>& sink) {
  if (size_ == 1) return;
  while (receive_one(sink, false)) {
  }
}

void MpiWorld::finish_receiving(const std::function<void(const std::string&)>& sink) {
  while (done_ < size_ - 1) receive_one(sink, true);
}

}  // namespace balsim::cli
