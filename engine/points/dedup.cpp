// Duplicate removal by one parallel sort of (x, y, id).
#include "engine/points/dedup.hpp"

#include <algorithm>

#include <tbb/parallel_sort.h>

namespace peel::detail {
namespace {

struct Keyed {
    double x, y;
    PointId id;
};

// (x, y) then id: equal coordinates end up adjacent, smallest id first.
bool keyed_less(const Keyed& l, const Keyed& r) {
    if (l.x != r.x) return l.x < r.x;
    if (l.y != r.y) return l.y < r.y;
    return l.id < r.id;
}

}  // namespace

UniquePoints deduplicate(std::span<const Point> points) {
    std::vector<Keyed> keyed(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
        keyed[i] = Keyed{points[i].x, points[i].y, static_cast<PointId>(i)};
    tbb::parallel_sort(keyed.begin(), keyed.end(), keyed_less);

    UniquePoints unique;
    unique.representative.resize(points.size());
    std::vector<char> is_duplicate(points.size(), 0);
    std::size_t duplicate_count = 0;
    PointId group_first = keyed.empty() ? 0 : keyed[0].id;
    for (std::size_t i = 0; i < keyed.size(); ++i) {
        if (i > 0 && keyed[i].x == keyed[i - 1].x && keyed[i].y == keyed[i - 1].y) {
            is_duplicate[keyed[i].id] = 1;
            ++duplicate_count;
        } else {
            group_first = keyed[i].id;
        }
        unique.representative[keyed[i].id] = group_first;
    }
    unique.vertices.reserve(points.size() - duplicate_count);
    unique.duplicates.reserve(duplicate_count);
    for (std::size_t i = 0; i < points.size(); ++i)
        (is_duplicate[i] ? unique.duplicates : unique.vertices).push_back(static_cast<PointId>(i));
    return unique;
}

}  // namespace peel::detail
