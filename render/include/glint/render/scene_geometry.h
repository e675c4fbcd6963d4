#pragma once
// The flattened scene as a vertex buffer, refilled every frame (the scene may move in any
// way; nothing is kept from the last frame but the buffer's storage).

#include <cstdint>
#include <vector>

#include "glint/flat_scene.h"
#include "glint/render/gl_object.h"

namespace glint::render {

/// One vertex of the rasterized passes: 32 bytes.
struct SceneVertex {
    Vec3 position;  // 12 B, world space
    Vec3 normal;    // 12 B, world space
    Vec2 texcoord;  //  8 B
};
static_assert(sizeof(SceneVertex) == 32, "SceneVertex: position, normal, texcoord");

/// Consecutive triangles of one material: one draw call.
struct TriangleRun {
    std::uint32_t material = 0;
    std::uint32_t first_vertex = 0;
    std::uint32_t vertex_count = 0;
};

class SceneGeometry {
public:
    SceneGeometry();
    /// Fills the vertex buffer from `scene` (three vertices per triangle, in triangle order).
    void upload(const FlatScene& scene);

    GLuint vertex_array() const { return vertex_array_.id(); }
    const std::vector<TriangleRun>& runs() const { return runs_; }

private:
    Buffer buffer_;
    std::size_t capacity_ = 0;  // vertices
    VertexArray vertex_array_;
    std::vector<SceneVertex> vertices_;
    std::vector<TriangleRun> runs_;
};

}  // namespace glint::render
