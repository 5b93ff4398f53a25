// Samples two nested circles, reconstructs them with peel and writes a GeoJSON:
// the library's three calls (points in, reconstruct, write) and what comes back.
#include <cmath>
#include <cstdio>
#include <vector>

#include "peel/errors.hpp"
#include "peel/io/writers.hpp"
#include "peel/reconstruct.hpp"

// Reconstructs the rings into output; the same calls a program would make on its own points.
int run(const char* output) {
    std::vector<peel::Point> points;
    const double pi = std::acos(-1.0);
    for (const double radius : {10.0, 4.0})
        for (int k = 0; k < 400; ++k)
            points.push_back({radius * std::cos(2 * pi * k / 400), radius * std::sin(2 * pi * k / 400)});

    peel::Options options;      // the paper's Algorithm 1; set options.mu, options.theta for noise and crossings
    const peel::Reconstruction r = peel::reconstruct(points, options);
    peel::io::write_result(output, peel::io::Format::geojson, points, r);

    std::printf("%zu edges, %zu closed curves (%zu holes), %zu isolated points; wrote %s\n", r.edges.size(),
                r.stats.curves.closed, r.stats.curves.holes, r.isolated.size(), output);
    // Two closed curves, the inner one a hole of the outer: one polygon with a hole.
    return r.stats.curves.closed == 2 && r.stats.curves.holes == 1 ? 0 : 1;
}

int main(int argc, char** argv) {
    try {
        return run(argc > 1 ? argv[1] : "rings.geojson");
    } catch (const peel::Error& e) {  // bad options, too many points, a file that cannot be written (peel/errors.hpp)
        std::fprintf(stderr, "rings: %s\n", e.what());
        return 2;
    }
}
