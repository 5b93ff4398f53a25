// Runs of final edges and their merge.
#include "engine/stream/edge_runs.hpp"

#include <algorithm>
#include <numeric>
#include <utility>

#include <tbb/parallel_pipeline.h>

#include "engine/prune/edge_sort.hpp"

namespace peel::detail::stream {

EdgeRuns::EdgeRuns(const std::string& folder, std::size_t points)
    : file_(folder), points_(points), slices_(std::max<std::size_t>(1, (points + kSliceIds - 1) / kSliceIds)) {}

// Appends edges (in any order) as a run, grouped by slice (a counting sort, stable).
void EdgeRuns::add(const std::vector<Edge>& edges) {
    if (edges.empty()) return;
    Run run{0, std::vector<std::size_t>(slices_ + 1, 0)};
    std::vector<std::uint32_t> slice(edges.size());
    for (std::size_t i = 0; i < edges.size(); ++i) {
        slice[i] = slice_of(edges[i].a);
        ++run.cuts[slice[i] + 1];
    }
    std::partial_sum(run.cuts.begin(), run.cuts.end(), run.cuts.begin());
    std::vector<std::size_t> next(run.cuts.begin(), run.cuts.end() - 1);
    std::vector<Edge> grouped(edges.size());
    for (std::size_t i = 0; i < edges.size(); ++i) grouped[next[slice[i]]++] = edges[i];
    run.offset = file_.append(grouped.data(), grouped.size() * sizeof(Edge));
    runs_.push_back(std::move(run));
    total_ += edges.size();
}

// Hands every edge to sink in ascending order, a slice at a time.
void EdgeRuns::merge(const EdgeSink& sink) const {
    using Slice = std::pair<std::size_t, std::vector<Edge>>;
    std::size_t next = 0;
    tbb::parallel_pipeline(
        4,
        tbb::make_filter<void, Slice>(tbb::filter_mode::serial_in_order,
                                      [&](tbb::flow_control& control) {
                                          if (next == slices_) {
                                              control.stop();
                                              return Slice{};
                                          }
                                          const std::size_t j = next++;
                                          return Slice{j, slice(j)};
                                      }) &
            tbb::make_filter<Slice, std::vector<Edge>>(tbb::filter_mode::parallel,
                                                       [&](Slice edges) {
                                                           sort_edges_by_smaller(edges.second, first_id(edges.first),
                                                                                 first_id(edges.first + 1));
                                                           return std::move(edges.second);
                                                       }) &
            tbb::make_filter<std::vector<Edge>, void>(tbb::filter_mode::serial_in_order, [&](const std::vector<Edge>& edges) {
                if (!edges.empty()) sink(edges);
            }));
}

// The slice holding id a.
std::uint32_t EdgeRuns::slice_of(PointId a) const {
    auto j = static_cast<std::size_t>(std::uint64_t(a) * slices_ / std::max<std::size_t>(1, points_));
    j = std::min(j, slices_ - 1);
    while (j + 1 < slices_ && first_id(j + 1) <= a) ++j;
    while (j > 0 && first_id(j) > a) --j;
    return static_cast<std::uint32_t>(j);
}

// Slice j of every run, unsorted.
std::vector<Edge> EdgeRuns::slice(std::size_t j) const {
    std::size_t count = 0;
    for (const Run& r : runs_) count += r.cuts[j + 1] - r.cuts[j];
    std::vector<Edge> edges(count);
    Edge* at = edges.data();
    for (const Run& r : runs_) {
        const std::size_t n = r.cuts[j + 1] - r.cuts[j];
        if (n) file_.read(r.offset + r.cuts[j] * sizeof(Edge), at, n * sizeof(Edge));
        at += n;
    }
    return edges;
}

}  // namespace peel::detail::stream
