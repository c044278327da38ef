#include "mpi.hpp"

#include <cstdlib>

#include "nhdiff/geometry/types.hpp"

#ifdef NHDIFF_HAVE_MPI
#include <mpi.h>
#endif

namespace nhdiff::cli::mpi {
namespace {
World g_world;
}

bool launched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

bool available() {
#ifdef NHDIFF_HAVE_MPI
  return true;
#else
  return false;
#endif
}

const World& world() { return g_world; }

Session::Session() {
  if (!launched()) return;
#ifdef NHDIFF_HAVE_MPI
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  initialised_ = true;
  MPI_Comm_size(MPI_COMM_WORLD, &g_world.size);
  MPI_Comm_rank(MPI_COMM_WORLD, &g_world.rank);
#else
  throw InputError(
      "started by an MPI launcher (mpirun), but this nhdiff was built without MPI: run it without "
      "mpirun, or install libopenmpi-dev and rebuild");
#endif
}

Session::~Session() {
#ifdef NHDIFF_HAVE_MPI
  if (initialised_) MPI_Finalize();
#endif
  g_world = World{};
}

std::vector<std::string> gather_to_root(const std::string& mine) {
  if (g_world.size == 1) return {mine};
#ifdef NHDIFF_HAVE_MPI
  const int n = static_cast<int>(mine.size());
  std::vector<int> sizes(g_world.rank == 0 ? g_world.size : 0);
  MPI_Gather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> offsets;
  std::vector<char> all;
  if (g_world.rank == 0) {
    offsets.resize(g_world.size);
    long total = 0;
    for (int r = 0; r < g_world.size; ++r) {
      offsets[r] = static_cast<int>(total);
      total += sizes[r];
    }
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(mine.data(), n, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, 0,
              MPI_COMM_WORLD);
  if (g_world.rank != 0) return {};
  std::vector<std::string> out;
  for (int r = 0; r < g_world.size; ++r) out.emplace_back(all.data() + offsets[r], sizes[r]);
  return out;
#else
  return {mine};
#endif
}

}  // namespace nhdiff::cli::mpi
