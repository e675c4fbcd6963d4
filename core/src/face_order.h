#pragma once
// The order in which flatten lays out a mesh's triangles: its faces sorted by the Morton code
// of their centroids (docs/tracer.md, "Records in a spatial order").

#include <cstdint>
#include <vector>

#include "glint/scene.h"

namespace glint {

/// The mesh's face indices, each once, ordered by the Morton code of the face's centroid in
/// the box of the mesh's positions (21 bits an axis), ties by face index: the same order on
/// every machine and thread count. A face with a corner that is not finite comes last.
std::vector<std::uint32_t> spatial_face_order(const Mesh& mesh);

}  // namespace glint
