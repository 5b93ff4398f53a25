// A TBB arena of a requested thread count around a run.
#pragma once

#include <cstddef>
#include <optional>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

namespace peel::detail {

// Runs f inside an arena of `threads` threads (0: the default arena, all cores).
// More threads than cores is allowed (oversubscription), as in the oneTBB examples.
template <class F>
auto run_in_arena(unsigned threads, F f) {
    if (threads == 0) return f();
    const int count = static_cast<int>(threads);
    std::optional<tbb::global_control> allow;
    if (count > tbb::this_task_arena::max_concurrency())
        allow.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(count));
    tbb::task_arena arena(count);
    return arena.execute(f);
}

}  // namespace peel::detail
