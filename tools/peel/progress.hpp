// A GDAL-style progress line: "0...10...20...30...40...50...60...70...80...90...100 - done."
#pragma once

#include <cstdio>

namespace peel::cli {

// Prints ticks (every 2.5%, numbers every 10%) to a stream as a run advances;
// a null stream makes it silent. An unfinished line is ended on destruction.
class ProgressLine {
public:
    explicit ProgressLine(std::FILE* out) : out_(out) {}
    ~ProgressLine();
    ProgressLine(const ProgressLine&) = delete;
    ProgressLine& operator=(const ProgressLine&) = delete;

    // Prints the ticks up to fraction (0..1) not printed yet.
    void update(double fraction);
    // Completes the line with " - done.".
    void finish();

private:
    std::FILE* out_;
    int printed_ = -1;  // last tick printed, 0..40
    bool done_ = false;
};

}  // namespace peel::cli
