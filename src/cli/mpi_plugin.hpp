// balsim — internal to the CLI: the C interface of the MPI plugin (src/cli/mpi/mpi_plugin.cpp,
// built as balsim-mpi.so when CMake finds MPI). The executable does not link Open MPI: a
// `balsim run` would otherwise pay for loading and relocating libmpi, libopen-pal, libopen-rte,
// libhwloc, libevent and libudev at every start (docs/performance.md §9). MpiWorld dlopens the
// plugin only when the process was started by mpirun; the plugin holds every MPI call.
#pragma once

#include <cstdint>

extern "C" {

struct BalsimMpiApi {
  int abi;                                           ///< kBalsimMpiAbi of the plugin's build
  void (*init)(int* rank, int* size);                ///< MPI_Init_thread (FUNNELED), rank, size
  void (*finalize)();                                ///< MPI_Finalize
  void (*broadcast_count)(unsigned long long* n);    ///< MPI_Bcast of one count from rank 0
  void (*broadcast_u64)(std::uint64_t* v, int n);    ///< MPI_Bcast of n words from rank 0
  void (*send)(const char* data, int n, int tag);    ///< MPI_Send to rank 0
  /// MPI_Probe (block) or MPI_Iprobe: returns 0 when nothing has arrived; else the message's
  /// source, tag and length in chars.
  int (*probe)(int block, int* source, int* tag, int* count);
  void (*receive)(char* data, int count, int source, int tag);  ///< MPI_Recv of a probed message
};

/// The plugin's one exported symbol.
const BalsimMpiApi* balsim_mpi_api();
}

/// Changed whenever BalsimMpiApi changes: a stale plugin is refused, not called.
inline constexpr int kBalsimMpiAbi = 1;
/// The plugin's file name; looked for next to the executable (the build tree) and in
/// PREFIX/<libdir>/balsim (installed).
inline constexpr const char* kBalsimMpiPlugin = "balsim-mpi.so";
