#pragma once
// The threads a benchmark case runs at (its range(0)), made real. TBB caps its workers at
// the machine's cores unless told otherwise, so an arena of more threads than cores would
// run on fewer: a tbb::global_control held for the whole case (as glint's main holds one
// for its whole run) raises the cap, and the case's arena then has the threads it names.

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <cstddef>
#include <utility>

namespace glint::bench {

class CaseThreads {
public:
    explicit CaseThreads(int threads)
        : count_(threads),
          limit_(tbb::global_control::max_allowed_parallelism,
                 static_cast<std::size_t>(threads)),
          arena_(threads) {}

    int count() const { return count_; }

    /// Runs f in the case's arena.
    template <typename F>
    void run(F&& f) {
        arena_.execute(std::forward<F>(f));
    }

private:
    int count_;
    tbb::global_control limit_;
    tbb::task_arena arena_;
};

}  // namespace glint::bench
