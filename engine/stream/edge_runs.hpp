// Runs of final edges, one per block, merged into ascending order at the end
// of a streaming run.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/stream/spill.hpp"
#include "peel/stream.hpp"
#include "peel/types.hpp"

namespace peel::detail::stream {

// Runs of final edges, one per block, in one spill file, each grouped into
// slices by the smaller id: slice j of every run holds the edges whose
// smaller id is in the j-th of equal id ranges. The merge sorts each slice
// whole, so a run is only grouped, not sorted.
class EdgeRuns {
public:
    // Runs of edges between ids below points.
    EdgeRuns(const std::string& folder, std::size_t points);

    // Appends edges (in any order) as a run, grouped by slice (a counting sort, stable).
    void add(const std::vector<Edge>& edges);

    // Hands every edge to sink in ascending order, a slice at a time: the
    // slices of all runs are read in order, sorted in parallel (a counting
    // sort on the slice's ids, far cheaper than a k-way merge of the runs),
    // and handed on in order.
    void merge(const EdgeSink& sink) const;

    std::size_t total() const { return total_; }
    std::uint64_t bytes() const { return file_.size(); }

private:
    static constexpr std::size_t kSliceIds = std::size_t{1} << 20;  // ids per slice: about as many edges

    struct Run {
        std::uint64_t offset;
        std::vector<std::size_t> cuts;  // slice j is [cuts[j], cuts[j + 1])
    };

    // The smallest id of slice j (points_ for j == slices_).
    PointId first_id(std::size_t j) const { return static_cast<PointId>(std::uint64_t(points_) * j / slices_); }
    // The slice holding id a: the last j with first_id(j) <= a (the estimate is off by at most one).
    std::uint32_t slice_of(PointId a) const;
    // Slice j of every run, unsorted.
    std::vector<Edge> slice(std::size_t j) const;

    SpillFile file_;
    std::size_t points_;
    std::size_t slices_;
    std::vector<Run> runs_;
    std::size_t total_ = 0;
};

}  // namespace peel::detail::stream
