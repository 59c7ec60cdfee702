#include "suite/suite_mpi.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#ifdef RCMIK_HAVE_MPI
#include <mpi.h>
#endif

// Every MPI call below uses its PMPI_ name (the MPI standard's profiling
// interface, the same functions): Debian's sequential MUMPS, which Ipopt
// links, exports stubs named MPI_Init, MPI_Comm_rank and MPI_Finalize
// (libdmumps_seq), and they come before OpenMPI's in the symbol lookup
// order, so MPI_Comm_rank would answer 0 on every rank.

namespace rcmik::suite {

namespace {

// The world size announced by an MPI launcher's environment, 0 if none.
int LauncherSize() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE", "MPI_LOCALNRANKS"}) {
    if (const char* value = std::getenv(name); value && *value)
      return std::max(1, std::atoi(value));
  }
  // srun with PMIx sets PMIX_RANK (the size is then known only to MPI itself).
  if (std::getenv("PMIX_RANK") || std::getenv("PMI_RANK")) return 1;
  return 0;
}

}  // namespace

#ifdef RCMIK_HAVE_MPI

bool BuiltWithMpi() { return true; }

MpiSession::MpiSession() {
  if (LauncherSize() == 0) return;
  int already = 0;
  PMPI_Initialized(&already);
  if (!already) {
    int provided = 0;
    PMPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    initialised_ = true;
  }
  PMPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  PMPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (initialised_) PMPI_Finalize();
}

std::vector<std::string> MpiSession::Gather(const std::string& text) const {
  if (size_ == 1) return {text};
  // Wait for every rank without spinning: OpenMPI's blocking collectives
  // busy-poll, and a rank that finished first would take a core from the
  // ranks still working (measured: 2 ranks slower than 1 on 2 cores).
  MPI_Request request;
  PMPI_Ibarrier(MPI_COMM_WORLD, &request);
  for (int done = 0;;) {
    PMPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const int length = static_cast<int>(text.size());
  std::vector<int> lengths(static_cast<std::size_t>(size_), 0);
  PMPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> offsets(static_cast<std::size_t>(size_), 0);
  long long total = 0;
  for (int r = 0; r < size_; ++r) {
    offsets[static_cast<std::size_t>(r)] = static_cast<int>(total);
    total += lengths[static_cast<std::size_t>(r)];
  }
  if (rank_ == 0 && total > 2147483647LL) {
    throw std::runtime_error("MPI gather: the results exceed 2 GB");
  }
  std::string all(rank_ == 0 ? static_cast<std::size_t>(total) : 0, '\0');
  PMPI_Gatherv(text.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR,
               0, MPI_COMM_WORLD);
  std::vector<std::string> parts;
  if (rank_ != 0) return parts;
  for (int r = 0; r < size_; ++r) {
    parts.push_back(all.substr(static_cast<std::size_t>(offsets[static_cast<std::size_t>(r)]),
                               static_cast<std::size_t>(lengths[static_cast<std::size_t>(r)])));
  }
  return parts;
}

int MpiSession::Broadcast(int value) const {
  if (size_ > 1) PMPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return value;
}

#else

bool BuiltWithMpi() { return false; }

MpiSession::MpiSession() {
  if (LauncherSize() > 1) {
    throw std::runtime_error(
        "started by an MPI launcher with several ranks, but this rcmik was built without MPI "
        "(CMake option RCMIK_WITH_MPI; install libopenmpi-dev and reconfigure): every rank would "
        "run the whole suite");
  }
}

MpiSession::~MpiSession() = default;

std::vector<std::string> MpiSession::Gather(const std::string& text) const { return {text}; }

int MpiSession::Broadcast(int value) const { return value; }

#endif

}  // namespace rcmik::suite
