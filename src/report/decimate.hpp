#pragma once
// Decimation of long traces for plotting. The full trace stays in the CSV; the report plots at most a fixed
// number of samples per UAV, always including the samples that carry meaning.

#include <cstddef>
#include <vector>

namespace deconflict::report {

/// Chooses sample indices in [0, n) to plot, sorted and unique.
/// - Every index when n <= max_points.
/// - Otherwise: 0, n-1 and every index of `must` (the report passes phase changes and minimum-distance samples)
///   always; indices of `changes` (the report passes recovery-stage, mode and status changes) as long as they take
///   at most half of the remaining budget, else an even subset of them; the rest evenly spaced over the run.
///   Indices >= n are ignored.
/// The result has at most max(max_points, 2 + must.size()) indices.
std::vector<std::size_t> decimateIndices(std::size_t n, const std::vector<std::size_t>& must,
                                         const std::vector<std::size_t>& changes, std::size_t max_points);

}  // namespace deconflict::report
