// A padded circumdisk and the conservative test of whether it reaches a point or a box.
#pragma once

#include <algorithm>
#include <cmath>

namespace peel::detail {

// A circumdisk: centre and radius, padded by a bound on its rounding error.
struct Disk {
    double cx, cy, r;
};

// False when the offset (dx, dy) from the disk's centre surely lies outside
// the padded disk. Far from 1 the offset and the radius are scaled by a
// power of two first, so that squares neither underflow nor overflow.
inline bool disk_reaches(const Disk& d, double dx, double dy) {
    double r = d.r;
    if (!(r > 1e-140 && r < 1e140)) {
        if (!(r > 0)) return true;
        const int e = std::ilogb(r);
        dx = std::scalbn(dx, -e);
        dy = std::scalbn(dy, -e);
        r = std::scalbn(r, -e);
    }
    return dx * dx + dy * dy <= r * r * (1 + 1e-9);
}

// False when the box [min_x, max_x] x [min_y, max_y] (bounds may be infinite) surely misses the padded disk.
inline bool disk_reaches_box(const Disk& d, double min_x, double min_y, double max_x, double max_y) {
    return disk_reaches(d, std::max({0.0, min_x - d.cx, d.cx - max_x}), std::max({0.0, min_y - d.cy, d.cy - max_y}));
}

}  // namespace peel::detail
