#pragma once
// A frame's stage timings as one JSON object, and the one-line summary the progress line and
// the overlay show.

#include <string>

#include "glint/render/renderer.h"

namespace glint::app {

/// {"frame":k,"frame_ms":...,"reflection_rays":...,"reflection_hits":...,
///  "cpu_ms":{"flatten":...,...},"gpu_ms":{"gbuffer":...,...}}; GPU entries only for the
/// stages GL timed.
std::string timings_json(const render::FrameTimings& timings);

/// Million reflection rays per second of trace time (0 when nothing was traced).
double trace_mrays_per_second(const render::FrameTimings& timings);

}  // namespace glint::app
