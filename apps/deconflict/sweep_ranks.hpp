#pragma once
// A sweep flown across MPI ranks (mpi_ranks.hpp): each rank flies a contiguous slice of the encounters left and rank 0
// writes them all into the sweep's directory, in index order, so that any number of ranks writes the same bytes.
#include "mpi_ranks.hpp"

#include <deconflict/eval/sweep.hpp>
#include <deconflict/io/sweep.hpp>

#include <atomic>

namespace deconflict::app {

// Flies encounters [sweep.done, sweep.spec.encounters) on `threads` threads per rank, and rank 0 (the rank whose
// sweep.files is open) writes them: block by block as each is done when it is the only rank, else once all are
// gathered at the end. A stop (`stop` set) ends it with a whole prefix of the range written. When it fails on any
// rank it throws on every one (Ranks::together).
void flySweep(const Ranks& ranks, io::OpenedSweep& sweep, int threads, const eval::SweepProgress& progress,
              const std::atomic<bool>* stop);

}  // namespace deconflict::app
