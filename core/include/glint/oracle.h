#pragma once

#include <span>

#include "glint/flat_scene.h"
#include "glint/ray.h"

namespace glint {

/// Brute force: every ray against every triangle with the shared Moeller-Trumbore test.
/// The reference every other tracer is compared against. hits.size() must equal rays.size().
void trace_oracle(const FlatScene& scene, std::span<const Ray> rays, std::span<Hit> hits);

/// One ray against every triangle.
Hit trace_oracle_one(const FlatScene& scene, const Ray& ray);

}  // namespace glint
