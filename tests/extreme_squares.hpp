// Squares whose coordinates push a picture's mapping to its limits (the
// pictures' tests draw each and check it fills the plot).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "peel/types.hpp"

namespace peel::testing {

// (what it is, its four corners counter-clockwise): the whole double range
// (its width overflows), side 1e290 around 1e300, side 1e-300, and a side of
// a few subnormals.
inline std::vector<std::pair<std::string, std::vector<Point>>> extreme_squares() {
    const auto corners = [](double x0, double y0, double side) {
        return std::vector<Point>{{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}};
    };
    return {{"the whole double range", {{-1.7e308, -1.7e308}, {1.7e308, -1.7e308}, {1.7e308, 1.7e308}, {-1.7e308, 1.7e308}}},
            {"side 1e290 around 1e300", corners(1e300, 1e300, 1e290)},
            {"side 1e-300", corners(1e-300, 0.0, 1e-300)},
            {"side of a few subnormals", corners(0.0, 0.0, 4e-323)}};
}

}  // namespace peel::testing
