#pragma once
// Embree 3 as the peer, on the triangles and rays Glint traces: its frame alone at a thread
// count (embree-rebuild-low/, embree-refit/, embree-static-medium/), and Glint's frame and
// Embree's in turn (glint-vs-embree-low/, glint-vs-embree-refit/). Built only where
// Debian's libembree-dev is found.

#include "bench_scenes.h"

namespace glint::bench {

/// Registers the Embree cases of one scene and kind of rays: 1 to 2 x cores threads for the
/// frames alone, 1 to cores for the frames in turn.
void register_embree_cases(const char* scene, RayKind kind, int cores);

}  // namespace glint::bench
