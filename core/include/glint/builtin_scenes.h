#pragma once
// Scenes that need no model file (default) or only the fetched dragons (dragon-room:N), and
// the one entry point that turns a scene argument (built-in name or file path) into a Scene.

#include <filesystem>
#include <string>

#include "glint/scene.h"

namespace glint {

/// A reflective (2,3) torus knot of a few thousand triangles in the 12-triangle room.
Scene make_default_scene();

/// The room of the thesis: an 8 x 5 x 8 box, floor at y = 0, with coloured walls. Its twelve
/// triangles, in this order: floor, ceiling, back, front, left, right (two each).
void append_room(Scene& scene);

/// dragon-room:N, N = 1 (871,414 triangles) .. 4 (11,102): the dragon scaled to a height
/// of two units standing on the room's floor, then the room. Throws std::runtime_error if
/// the model is missing (run scripts/fetch-models).
Scene make_dragon_room(int resolution, const std::filesystem::path& models_dir);

/// The folder of fetched models: $GLINT_MODELS if set, else the source tree's models/.
std::filesystem::path default_models_dir();

/// The built-in names, for help texts.
std::string builtin_scene_names();

/// "default", "dragon-room:N", or a model file path. Throws std::runtime_error (ModelError
/// for files) with a message that says what was expected.
Scene load_scene(const std::string& spec);

}  // namespace glint
