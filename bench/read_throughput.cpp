// Read throughput of the point readers: best of a few reads of each file given.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <tbb/global_control.h>

#include "peel/io/read_points.hpp"

// Times read_point_file on each argument (best of 3 wall and CPU seconds) and prints one row per file;
// "--threads N" first limits the TBB worker threads.
int main(int argc, char** argv) {
    int first = 1;
    std::unique_ptr<tbb::global_control> limit;
    if (argc > 2 && std::string(argv[1]) == "--threads") {
        limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      std::stoul(argv[2]));
        first = 3;
    }
    std::printf("%-12s %8s %10s %8s %8s %8s %10s\n", "file", "MiB", "points", "wall s", "cpu s", "MiB/s", "Mpoints/s");
    for (int i = first; i < argc; ++i) {
        const std::string path = argv[i];
        double best = 1e300, best_cpu = 1e300;  // wall and process CPU seconds (all threads)
        std::size_t n = 0;
        for (int run = 0; run < 3; ++run) {
            const auto t0 = std::chrono::steady_clock::now();
            const std::clock_t c0 = std::clock();
            n = peel::io::read_point_file(path).size();
            best_cpu = std::min(best_cpu, static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
            best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
        const double mib = static_cast<double>(std::filesystem::file_size(path)) / (1 << 20);
        std::printf("%-12s %8.1f %10zu %8.3f %8.3f %8.0f %10.1f\n", std::filesystem::path(path).filename().c_str(),
                    mib, n, best, best_cpu, mib / best, static_cast<double>(n) / best / 1e6);
    }
}
