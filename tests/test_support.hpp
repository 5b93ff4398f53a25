// Shared test helpers: the reconstruction invariant check, shuffles, a process runner.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "peel/reconstruct.hpp"

namespace peel::testing {

// Checks every invariant of a reconstruction with Catch assertions: edges
// sorted and valid, degree <= 2, every edge a Delaunay edge, curves that cover
// exactly the edges, isolated points (outliers among them), orientation by depth, nesting, stats.
void verify_reconstruction(std::span<const Point> points, const Reconstruction& r);

// True when two reconstructions have the same edges, curves, isolated points,
// outliers, duplicates and counts (times and tiling counts aside).
bool same_result(const Reconstruction& a, const Reconstruction& b);

// The points of a generated scene.
std::vector<Point> scene(const char* kind, std::size_t n, std::uint64_t seed, double noise = 0, double outliers = 0);

// A random permutation of 0..n-1 (deterministic for a seed).
std::vector<PointId> permutation(std::size_t n, std::uint64_t seed);

// points[perm[i]] placed at position i.
std::vector<Point> permuted(std::span<const Point> points, std::span<const PointId> perm);

// Edges as coordinate pairs (lex-smaller end first), sorted: geometry without ids.
std::vector<std::pair<Point, Point>> edge_geometry(std::span<const Point> points, std::span<const Edge> edges);

// A path in this test process's own temp folder (emptied when the process ends).
std::string temp_path(const std::string& name);

// An emptied folder temp_path(name).
std::string fresh_folder(const std::string& name);

// A path "<folder>/<name>" in the emptied folder temp_path(name), for checks of
// what a write leaves beside its file.
std::string isolated_temp_path(const std::string& name);

// The names in a folder that look like peel temporaries (".peel-tmp-").
std::vector<std::string> temporaries_in(const std::string& dir);

// Writes bytes to temp_path(name) and returns that path.
std::string write_temp(const std::string& name, const std::string& bytes);

// Result of running a command.
struct ProcessResult {
    int exit_code = -1;
    std::string output;  // stdout and stderr together
};

// A path in single quotes, for the shell.
inline std::string shell_quoted(const std::string& path) { return "'" + path + "'"; }

// Runs the peel binary with the given shell-quoted argument string.
ProcessResult run_peel(const std::string& arguments);

// Reads a whole file; fails the test when it cannot be opened.
std::string read_file(const std::string& path);

// Writes a whole file.
void write_file(const std::string& path, const std::string& text);

// The lines of a text (a trailing newline does not start a line).
std::vector<std::string> lines_of(const std::string& text);

}  // namespace peel::testing
