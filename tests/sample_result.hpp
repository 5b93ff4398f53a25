// A hand-built reconstruction the writer and picture tests share: its points,
// curves (with their kinds, depths, parents and components) and edges.
#pragma once

#include <vector>

#include "peel/reconstruct.hpp"

namespace peel::testing {

// Appends one curve (its ids and info) to curves; it is a component of its own.
inline void add_curve(Curves& curves, CurveKind kind, std::vector<PointId> ids, int depth, int parent) {
    curves.info.push_back(CurveInfo{kind, curves.ids.size(), ids.size(), depth, parent, curves.info.size()});
    curves.ids.insert(curves.ids.end(), ids.begin(), ids.end());
}

// Points and a hand-built result: an open path (curve 0), a 4x4 square (1) with a
// 2x2 square hole (2), a triangle (3), and two isolated points.
struct Sample {
    std::vector<Point> points{{5.1, 0.3}, {6.000000000000001, 1e-7}, {7, 0.5},      // open path
                              {0, 0},     {4, 0},                   {4, 4},   {0, 4},  // outer, CCW
                              {1, 1},     {1, 3},                   {3, 3},   {3, 1},  // hole, CW
                              {10, 10},   {-1.5, 2.25},                               // isolated
                              {20, 0},    {22, 0},                  {21, 1.5}};        // triangle, CCW
    Reconstruction result;
    Sample() {
        add_curve(result.curves, CurveKind::open, {0, 1, 2}, -1, -1);
        add_curve(result.curves, CurveKind::closed, {3, 4, 5, 6}, 0, -1);
        add_curve(result.curves, CurveKind::closed, {7, 8, 9, 10}, 1, 1);
        add_curve(result.curves, CurveKind::closed, {13, 14, 15}, 0, -1);
        result.edges = {{0, 1}, {1, 2}, {3, 4}, {3, 6}, {4, 5}, {5, 6},  {7, 8},
                        {7, 10}, {8, 9}, {9, 10}, {13, 14}, {13, 15}, {14, 15}};
        result.isolated = {11, 12};
    }
};

}  // namespace peel::testing
