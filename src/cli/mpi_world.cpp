// balsim — MPI transport of `balsim montecarlo` (see mpi_world.hpp).
#include "mpi_world.hpp"

#include <cstdlib>

#ifdef BALSIM_HAVE_MPI
#include <mpi.h>
#endif

namespace balsim::cli {

namespace {
[[maybe_unused]] constexpr int kLine = 1, kDone = 2;
}

MpiWorld& MpiWorld::get() {
  static MpiWorld w;
  return w;
}

MpiWorld::MpiWorld() {
#ifdef BALSIM_HAVE_MPI
  if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMI_SIZE")) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#endif
}

MpiWorld::~MpiWorld() {
#ifdef BALSIM_HAVE_MPI
  if (active_) MPI_Finalize();
#endif
}

void MpiWorld::broadcast([[maybe_unused]] std::vector<std::uint64_t>& v) {
#ifdef BALSIM_HAVE_MPI
  if (size_ == 1) return;
  unsigned long long n = v.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  v.resize(n);
  if (n > 0) MPI_Bcast(v.data(), static_cast<int>(n), MPI_UINT64_T, 0, MPI_COMM_WORLD);
#endif
}

void MpiWorld::send_line([[maybe_unused]] const std::string& line) {
#ifdef BALSIM_HAVE_MPI
  MPI_Send(line.data(), static_cast<int>(line.size()), MPI_CHAR, 0, kLine, MPI_COMM_WORLD);
#endif
}

void MpiWorld::send_done() {
#ifdef BALSIM_HAVE_MPI
  MPI_Send(nullptr, 0, MPI_CHAR, 0, kDone, MPI_COMM_WORLD);
#endif
}

bool MpiWorld::receive_one([[maybe_unused]] const std::function<void(const std::string&)>& sink,
                           [[maybe_unused]] bool block) {
#ifdef BALSIM_HAVE_MPI
  MPI_Status st;
  int flag = 1;
  if (block) MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
  else MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return false;
  int count = 0;
  MPI_Get_count(&st, MPI_CHAR, &count);
  std::string buf(static_cast<std::size_t>(count), '\0');
  MPI_Recv(buf.data(), count, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (st.MPI_TAG == kDone) ++done_;
  else sink(buf);
  return true;
#else
  return false;
#endif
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
