// balsim — internal to the CLI: the MPI transport of `balsim montecarlo` (built when CMake
// finds MPI: BALSIM_HAVE_MPI). Initialised only when the process was started by mpirun
// (OMPI_COMM_WORLD_SIZE / PMI_SIZE set); otherwise, and without MPI, one rank of one. The MPI
// calls are in a plugin (balsim-mpi.so, src/cli/mpi_plugin.hpp) loaded only then, so that no
// other command loads Open MPI.
// Only the calling (main) thread uses MPI (MPI_THREAD_FUNNELED): rank 0 receives finished
// sample lines between its own results; the other ranks send theirs.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

struct BalsimMpiApi;

namespace balsim::cli {

class MpiWorld {
 public:
  static MpiWorld& get();  ///< initialises MPI on first use (when started by mpirun)
  ~MpiWorld();
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Rank 0's vector to every rank.
  void broadcast(std::vector<std::uint64_t>& v);
  void send_line(const std::string& line);  ///< rank > 0 → rank 0
  void send_done();                         ///< rank > 0: no more lines
  /// Rank 0: hands every line that has arrived to `sink` (non-blocking).
  void receive_lines(const std::function<void(const std::string&)>& sink);
  /// Rank 0: receives until every other rank sent done.
  void finish_receiving(const std::function<void(const std::string&)>& sink);

 private:
  MpiWorld();
  bool receive_one(const std::function<void(const std::string&)>& sink, bool block);
  int rank_ = 0, size_ = 1, done_ = 0;
  const BalsimMpiApi* api_ = nullptr;  ///< the plugin's calls, when MPI is initialised
};

}  // namespace balsim::cli
