// balsim — the MPI plugin of the CLI (balsim-mpi.so): every MPI call of `balsim montecarlo`
// under mpirun, behind the C table of src/cli/mpi_plugin.hpp. Linked with Open MPI; the
// executable loads it only when started by mpirun (src/cli/mpi_world.cpp).
#include <mpi.h>

#include "../mpi_plugin.hpp"

namespace {

void init(int* rank, int* size) {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  MPI_Comm_size(MPI_COMM_WORLD, size);
}

void finalize() { MPI_Finalize(); }

void broadcast_count(unsigned long long* n) { MPI_Bcast(n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD); }

void broadcast_u64(std::uint64_t* v, int n) { MPI_Bcast(v, n, MPI_UINT64_T, 0, MPI_COMM_WORLD); }

void send(const char* data, int n, int tag) {
  MPI_Send(const_cast<char*>(data), n, MPI_CHAR, 0, tag, MPI_COMM_WORLD);
}

int probe(int block, int* source, int* tag, int* count) {
  MPI_Status st;
  int flag = 1;
  if (block) MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
  else MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return 0;
  MPI_Get_count(&st, MPI_CHAR, count);
  *source = st.MPI_SOURCE;
  *tag = st.MPI_TAG;
  return 1;
}

void receive(char* data, int count, int source, int tag) {
  MPI_Recv(data, count, MPI_CHAR, source, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
}

constexpr BalsimMpiApi kApi{kBalsimMpiAbi, init, finalize, broadcast_count, broadcast_u64, send, probe, receive};

}  // namespace

extern "C" __attribute__((visibility("default"))) const BalsimMpiApi* balsim_mpi_api() { return &kApi; }
