// ProgressLine: 41 ticks, 0 to 40, tick k standing for k * 2.5%.
#include "progress.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace peel::cli {

namespace {
constexpr int kTicks = 40;
}  // namespace

// Ends a line cut short (by an error), so the message after it starts on its own line.
ProgressLine::~ProgressLine() {
    if (out_ != nullptr && printed_ >= 0 && !done_) std::fputc('\n', out_);
}

// "10", "20", ... on every fourth tick, "." between; flushed at once.
void ProgressLine::update(double fraction) {
    if (out_ == nullptr || done_) return;
    const int target = static_cast<int>(std::floor(std::clamp(fraction, 0.0, 1.0) * kTicks));
    for (int k = printed_ + 1; k <= target; ++k) {
        const std::string tick = k % 4 == 0 ? std::to_string(k / 4 * 10) : ".";
        std::fputs(tick.c_str(), out_);
    }
    printed_ = std::max(printed_, target);
    std::fflush(out_);
}

// All ticks, then the closing words.
void ProgressLine::finish() {
    if (out_ == nullptr || done_) return;
    update(1.0);
    std::fputs(" - done.\n", out_);
    std::fflush(out_);
    done_ = true;
}

}  // namespace peel::cli
