#pragma once
// The byte stream the model-loading child sends its parent: a Scene's meshes, materials and
// instances, native-endian (both ends are the same binary). Decoding checks every length
// against the bytes received, so a short or garbled stream is an error, not a crash.

#include <vector>

#include "glint/scene.h"

namespace glint {

std::vector<unsigned char> encode_model_stream(const Scene& scene);

/// Throws std::runtime_error on a truncated or inconsistent stream.
Scene decode_model_stream(const std::vector<unsigned char>& bytes);

}  // namespace glint
