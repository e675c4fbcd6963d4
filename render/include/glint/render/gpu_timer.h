#pragma once
// GPU time of each pass, from pairs of GL_TIMESTAMP queries (a pass's start and end are
// recorded in the command stream; results are read once the frame's commands are done).

#include <array>
#include <cstddef>

#include "glint/render/gl_object.h"

namespace glint::render {

template <std::size_t Stages>
class GpuStageTimer {
public:
    GpuStageTimer() {
        for (auto& pair : queries_) {
            pair[0] = TimestampQuery::create();
            pair[1] = TimestampQuery::create();
        }
    }
    void begin(std::size_t stage) { glQueryCounter(queries_[stage][0].id(), GL_TIMESTAMP); used_[stage] = true; }
    void end(std::size_t stage) { glQueryCounter(queries_[stage][1].id(), GL_TIMESTAMP); }
    /// Milliseconds per stage since the last collect (waits for the results); -1 for
    /// stages not timed.
    std::array<double, Stages> collect() {
        std::array<double, Stages> ms{};
        for (std::size_t s = 0; s < Stages; ++s) {
            ms[s] = -1.0;
            if (!used_[s]) continue;
            GLuint64 start = 0, end = 0;
            glGetQueryObjectui64v(queries_[s][0].id(), GL_QUERY_RESULT, &start);
            glGetQueryObjectui64v(queries_[s][1].id(), GL_QUERY_RESULT, &end);
            ms[s] = end >= start ? static_cast<double>(end - start) * 1e-6 : 0.0;
            used_[s] = false;
        }
        return ms;
    }

private:
    std::array<std::array<TimestampQuery, 2>, Stages> queries_;
    std::array<bool, Stages> used_{};
};

}  // namespace glint::render
