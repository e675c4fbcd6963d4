#pragma once
// Moving scenes: every frame the triangles change, so nothing about them can be kept from
// one frame to the next (the point of tracing without an acceleration structure).

#include <optional>
#include <string>
#include <string_view>

#include "glint/scene.h"

namespace glint {

enum class Animation {
    none,
    turn,  // every object (all but the room) turns about the vertical axis through its centre
    wave,  // a travelling wave moves the vertices of every object along their normals
    orbit, // every object travels around the room on a circle, bobbing up and down
};

std::optional<Animation> parse_animation(std::string_view name);
std::string_view to_string(Animation animation);
/// "none, turn, wave, orbit", for help texts.
std::string animation_names();

/// Writes into `out` the scene `base` at `seconds` of `animation`. `out` may hold the result
/// of an earlier call with the same base and animation: then only what moves is rewritten. The room's
/// walls (meshes named "room-...") never move.
void animate(const Scene& base, Animation animation, double seconds, Scene& out);

}  // namespace glint
