#pragma once
// Model files, read with Assimp.
//
// Assimp 5.2.5 crashes on some corrupt files (a binary PLY cut short segfaults) and accepts
// some malformed ones, so Glint never runs it in its own process: load_model forks a child
// that imports the file and streams the meshes back through a pipe. A crash, a hang or an
// error in the child becomes a ModelError in the caller; what comes back is validated
// (indices in range, finite vertices, at least one triangle) before anyone uses it. The
// numbers of a text file (OBJ, OFF, ASCII PLY and STL) are the floats nearest their text,
// which Assimp's own parser does not always give (core/src/text_numbers.h).
//
// Triangle ids: Assimp's node tree is walked depth first (a node's meshes in order, then its
// children in order); every (node, mesh) pair becomes an instance with the node's world
// transform, and ids run through the instances in that order, faces in file order within
// each mesh. For a single-mesh file (the usual PLY, an OBJ with one material) the ids are the
// file's face order. Polygons are split into triangle fans in place (they stay in order);
// points and lines are skipped. No Assimp step that reorders, splits or drops faces is run.
// Vertex normals are computed (area-weighted, smooth) where the file has none.

#include <chrono>
#include <filesystem>
#include <stdexcept>

#include "glint/scene.h"

namespace glint {

class ModelError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct ModelLoadOptions {
    /// A child that has not finished by then is killed and the load fails. Zero: 30 s plus
    /// 3 s per MiB of file (Assimp imports the 33 MB full dragon in a few seconds).
    std::chrono::seconds timeout{0};
};

/// Extensions load_model accepts: .ply .obj .gltf .glb .stl .off (any case).
bool is_supported_model_extension(const std::filesystem::path& path);

/// Loads a model file as a scene with one instance per (node, mesh). Throws ModelError with
/// a message naming the file and the problem.
Scene load_model(const std::filesystem::path& path, const ModelLoadOptions& options = {});

}  // namespace glint
