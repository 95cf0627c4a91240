#include "sweep_ranks.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace deconflict::app {

namespace {

// Each rank flew a prefix of its slice [first, last) (all of it unless stopped); rank 0 gets the part of their
// concatenation that is a prefix of the whole range, as the slice from its own `first`: after a rank that stopped
// early, the later ranks' work is dropped (and flown again on resume). Other ranks get an empty slice.
eval::SweepSlice gatherPrefix(const Ranks& ranks, std::uint64_t first, std::uint64_t last,
                              const eval::SweepSlice& slice, std::size_t strategies) {
  const std::vector<std::uint64_t> extents =
      ranks.gather(std::vector<std::uint64_t>{first, first + slice.done, last, slice.text.size()});
  eval::SweepSlice all;
  all.records = ranks.gather(slice.records);
  all.text = ranks.gather(slice.text);
  if (ranks.rank() != 0) return {};
  std::uint64_t to = first;
  std::size_t text_bytes = 0;
  for (std::size_t r = 0; r + 3 < extents.size(); r += 4) {
    if (extents[r] != to) break;
    to = extents[r + 1];
    text_bytes += extents[r + 3];
    if (extents[r + 1] != extents[r + 2]) break;  // this rank stopped early
  }
  all.done = to - first;
  all.records.resize(all.done * strategies);
  all.text.resize(text_bytes);
  return all;
}

}  // namespace

void flySweep(const Ranks& ranks, io::OpenedSweep& sweep, int threads, const eval::SweepProgress& progress,
              const std::atomic<bool>* stop) {
  const eval::SweepSpec& spec = sweep.spec;
  const std::uint64_t first = sweep.done + ranks.first(spec.encounters - sweep.done);
  const std::uint64_t last = sweep.done + ranks.last(spec.encounters - sweep.done);
  eval::SweepControl control{.stop = stop, .commit = {}};
  // One process writes each block as it is done; ranks gather at the end, and rank 0 writes then.
  if (ranks.size() == 1) {
    control.commit = [&](std::uint64_t, std::uint64_t to, std::span<const eval::SweepRecord> records,
                         const std::string& text) { sweep.files->append(to, records, text); };
  }
  eval::SweepSlice slice;
  ranks.together([&] {
    slice = eval::runSweep(spec, first, last, threads, io::encounterJsonLines(spec), progress, control);
  });
  if (ranks.size() == 1) return;
  const eval::SweepSlice all = gatherPrefix(ranks, first, last, slice, spec.strategies.size());
  if (ranks.rank() == 0) sweep.files->append(first + all.done, all.records, all.text);
}

}  // namespace deconflict::app
