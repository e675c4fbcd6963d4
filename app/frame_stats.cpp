#include "frame_stats.h"

#include <cstdio>

namespace glint::app {

namespace {

std::string number(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.4f", value);
    return text;
}

}  // namespace

double trace_mrays_per_second(const render::FrameTimings& t) {
    const double ms = t.cpu_ms[static_cast<std::size_t>(render::Stage::trace)];
    return ms > 0 ? static_cast<double>(t.reflection_rays) / (ms * 1e3) : 0.0;
}

std::string timings_json(const render::FrameTimings& t) {
    std::string json = "{\"frame\":" + std::to_string(t.frame) + ",\"frame_ms\":" + number(t.frame_ms) +
                       ",\"reflection_rays\":" + std::to_string(t.reflection_rays) +
                       ",\"reflection_hits\":" + std::to_string(t.reflection_hits) +
                       ",\"trace_mrays_per_s\":" + number(trace_mrays_per_second(t)) + ",\"cpu_ms\":{";
    for (std::size_t s = 0; s < render::kStageCount; ++s) {
        json += (s ? "," : "") + std::string("\"") + render::stage_name(static_cast<render::Stage>(s)) +
                "\":" + number(t.cpu_ms[s]);
    }
    json += "},\"gpu_ms\":{";
    bool first = true;
    for (std::size_t s = 0; s < render::kStageCount; ++s) {
        if (t.gpu_ms[s] < 0) continue;
        json += (first ? "" : ",") + std::string("\"") +
                render::stage_name(static_cast<render::Stage>(s)) + "\":" + number(t.gpu_ms[s]);
        first = false;
    }
    return json + "}}";
}

}  // namespace glint::app
