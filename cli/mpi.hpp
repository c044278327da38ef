#pragma once
// Runs under `mpirun -np K nhdiff ...` (issue #12 item 4).  MPI is
// initialised only when the process was started by an MPI launcher (Open
// MPI's OMPI_COMM_WORLD_SIZE, PMIx's PMIX_RANK, MPICH/Hydra's PMI_SIZE in
// the environment); a build without MPI started that way refuses in one
// line.  `simulate` splits its blocks over the ranks and merges them on
// rank 0 in the engine's fixed tree (bitwise the numbers of one rank);
// ranks other than 0 write nothing, and other subcommands run on rank 0
// only.
#include <string>
#include <vector>

namespace nhdiff::cli::mpi {

/// True when an MPI launcher started this process.
bool launched();
/// True when this nhdiff was built with MPI.
bool available();

struct World {
  int size = 1;
  int rank = 0;
};
/// The communicator of this run (size 1, rank 0 without mpirun).
const World& world();

/// Initialises MPI for the lifetime of the object when launched; throws
/// InputError (one line) when launched but built without MPI.
class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

 private:
  bool initialised_ = false;
};

/// Gather every rank's string on rank 0 (in rank order); others get {}.
std::vector<std::string> gather_to_root(const std::string& mine);

}  // namespace nhdiff::cli::mpi
