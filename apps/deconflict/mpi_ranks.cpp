#include "mpi_ranks.hpp"

#if DECONFLICT_HAVE_MPI
#include <mpi.h>
#endif

#include <algorithm>
#include <cstdlib>
#include <vector>

namespace deconflict::app {

namespace {
#if DECONFLICT_HAVE_MPI
// Under mpirun (OpenMPI, or any PMI launcher) the rank environment is set; started by hand the binary never
// touches MPI, so it runs on machines and in containers where MPI singleton start-up would fail or hang.
bool launchedByMpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr ||
         std::getenv("PMIX_RANK") != nullptr;
}
#endif
}  // namespace

Ranks::Ranks() {
#if DECONFLICT_HAVE_MPI
  if (launchedByMpi()) {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    active_ = true;
  }
#endif
}

Ranks::~Ranks() {
#if DECONFLICT_HAVE_MPI
  if (active_) MPI_Finalize();
#endif
}

std::uint64_t Ranks::first(std::uint64_t n) const {
  const auto r = static_cast<std::uint64_t>(rank_);
  const auto k = static_cast<std::uint64_t>(size_);
  return n / k * r + std::min(r, n % k);
}

std::uint64_t Ranks::last(std::uint64_t n) const {
  const auto r = static_cast<std::uint64_t>(rank_);
  const auto k = static_cast<std::uint64_t>(size_);
  return first(n) + n / k + (r < n % k ? 1 : 0);
}

std::string Ranks::gather(const std::string& mine) const {
  if (!active_ || size_ == 1) return mine;
#if DECONFLICT_HAVE_MPI
  // Sizes first, then the bytes in chunks below INT_MAX (MPI counts are int).
  const unsigned long long n = mine.size();
  std::vector<unsigned long long> sizes(static_cast<std::size_t>(size_));
  MPI_Gather(&n, 1, MPI_UNSIGNED_LONG_LONG, sizes.data(), 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  constexpr std::size_t kChunk = 1u << 30;
  if (rank_ != 0) {
    for (std::size_t off = 0; off < mine.size(); off += kChunk) {
      const int len = static_cast<int>(std::min(kChunk, mine.size() - off));
      MPI_Send(mine.data() + off, len, MPI_CHAR, 0, 7, MPI_COMM_WORLD);
    }
    return {};
  }
  std::string all = mine;
  for (int r = 1; r < size_; ++r) {
    std::string part(sizes[static_cast<std::size_t>(r)], '\0');
    for (std::size_t off = 0; off < part.size(); off += kChunk) {
      const int len = static_cast<int>(std::min(kChunk, part.size() - off));
      MPI_Recv(part.data() + off, len, MPI_CHAR, r, 7, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
    all += part;
  }
  return all;
#else
  return mine;
#endif
}

bool Ranks::anyFailed(bool failed) const {
#if DECONFLICT_HAVE_MPI
  if (active_ && size_ > 1) {
    int mine = failed ? 1 : 0, any = 0;
    MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return any != 0;
  }
#endif
  return failed;
}

}  // namespace deconflict::app
