#include "glint/render/scene_geometry.h"

#include <cstddef>

#include <tbb/parallel_for.h>

#include "glint/render/gl_error.h"

namespace glint::render {

SceneGeometry::SceneGeometry() : vertex_array_(VertexArray::create()) {
    const GLuint vao = vertex_array_.id();
    const GLuint offsets[3] = {offsetof(SceneVertex, position), offsetof(SceneVertex, normal),
                               offsetof(SceneVertex, texcoord)};
    const GLint sizes[3] = {3, 3, 2};
    for (GLuint attribute = 0; attribute < 3; ++attribute) {
        glEnableVertexArrayAttrib(vao, attribute);
        glVertexArrayAttribFormat(vao, attribute, sizes[attribute], GL_FLOAT, GL_FALSE, offsets[attribute]);
        glVertexArrayAttribBinding(vao, attribute, 0);
    }
}

void SceneGeometry::upload(const FlatScene& scene) {
    const std::size_t triangles = scene.size();
    vertices_.resize(triangles * 3);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, triangles, 4096),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                          for (std::size_t i = range.begin(); i < range.end(); ++i) {
                              const FullTriangle t = scene.full(static_cast<std::uint32_t>(i));
                              vertices_[3 * i + 0] = {t.v0, t.n0, t.uv0};
                              vertices_[3 * i + 1] = {t.v1, t.n1, t.uv1};
                              vertices_[3 * i + 2] = {t.v2, t.n2, t.uv2};
                          }
                      });
    runs_.clear();
    for (std::size_t k = 0; k < scene.instances.size(); ++k) {
        const FlatInstance& instance = scene.instances[k];
        const std::size_t end =
            k + 1 < scene.instances.size() ? scene.instances[k + 1].first_id : triangles;
        if (end == instance.first_id) continue;
        if (runs_.empty() || runs_.back().material != instance.material) {
            runs_.push_back({instance.material, 3 * instance.first_id, 0});
        }
        runs_.back().vertex_count += static_cast<std::uint32_t>(3 * (end - instance.first_id));
    }

    const auto bytes = static_cast<GLsizeiptr>(vertices_.size() * sizeof(SceneVertex));
    if (vertices_.size() > capacity_ || !buffer_) {
        buffer_ = Buffer::create();
        // Storage must not be empty; a scene always has triangles (validate), but be safe.
        glNamedBufferStorage(buffer_.id(), bytes > 0 ? bytes : 1, nullptr, GL_DYNAMIC_STORAGE_BIT);
        capacity_ = vertices_.size();
        glVertexArrayVertexBuffer(vertex_array_.id(), 0, buffer_.id(), 0, sizeof(SceneVertex));
    }
    glNamedBufferSubData(buffer_.id(), 0, bytes, vertices_.data());
    check_gl("uploading the scene's triangles");
}

}  // namespace glint::render
