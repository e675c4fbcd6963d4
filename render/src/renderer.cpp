#include "glint/render/renderer.h"

#include <chrono>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "glint/camera_matrices.h"
#include "glint/flat_scene.h"
#include "glint/render/color_target.h"
#include "glint/render/gbuffer.h"
#include "glint/render/gbuffer_readback.h"
#include "glint/render/gl_error.h"
#include "glint/render/gpu_timer.h"
#include "glint/render/scene_geometry.h"
#include "glint/render/shader_program.h"
#include "glint/shading.h"

namespace glint::render {

void validate(const RenderOptions& o) {
    // Each test is written so that NaN fails it.
    if (!(o.gbuffer_scale >= 0.1f && o.gbuffer_scale <= 1.0f)) {
        throw std::invalid_argument("G-buffer scale must be in [0.1, 1], not " +
                                    std::to_string(o.gbuffer_scale));
    }
    if (o.interlace < 1) {
        throw std::invalid_argument("interlace must be at least 1, not " + std::to_string(o.interlace));
    }
    if (o.bounces < 0 || o.bounces > 8) {
        throw std::invalid_argument("bounces must be in [0, 8], not " + std::to_string(o.bounces));
    }
}

const char* stage_name(Stage stage) {
    static constexpr const char* kNames[kStageCount] = {
        "flatten", "scene_upload", "gbuffer", "readback", "ray_generation",
        "trace",   "packing",      "upload",  "rbuffer",  "final"};
    return kNames[static_cast<std::size_t>(stage)];
}

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

void set_matrix(GLint location, const Eigen::Matrix4f& m) {
    glUniformMatrix4fv(location, 1, GL_FALSE, m.data());  // Eigen is column-major, as GL
}

void set_vec3(GLint location, Vec3 v) { glUniform3f(location, v.x, v.y, v.z); }

// The material shader's uniforms (material.glsl), set before each draw of one material.
void set_material(const ShaderProgram& program, const Material& m, Vec3 light) {
    set_vec3(program.uniform("u_base_color"), m.base_color);
    glUniform1f(program.uniform("u_reflectivity"), m.reflectivity);
    set_vec3(program.uniform("u_light_position"), light);
}

int scaled(int size, float scale) {
    const long s = std::lround(static_cast<double>(size) * static_cast<double>(scale));
    return static_cast<int>(s < 1 ? 1 : s);
}

}  // namespace

struct Renderer::Impl {
    RenderOptions options;
    ShaderProgram gbuffer_program{"gbuffer",
                                  {{GL_VERTEX_SHADER, {"scene.vert"}},
                                   {GL_FRAGMENT_SHADER, {"material.glsl", gbuffer_output_declarations(),
                                                         "gbuffer.frag"}}}};
    ShaderProgram rbuffer_program{"rbuffer",
                                  {{GL_VERTEX_SHADER, {"rbuffer.vert"}},
                                   {GL_FRAGMENT_SHADER, {"material.glsl", "rbuffer.frag"}}}};
    ShaderProgram final_program{"final",
                                {{GL_VERTEX_SHADER, {"scene.vert"}},
                                 {GL_FRAGMENT_SHADER, {"material.glsl", "final.frag"}}}};

    FlatScene flat;
    SceneGeometry geometry;
    std::unique_ptr<GBuffer> gbuffer;
    std::unique_ptr<GBufferReadback> readback;
    std::vector<ColorTarget> rbuffers;  // one per bounce
    bool rbuffers_fresh = true;         // cleared once even when interlacing
    ColorTarget output;

    DacrtWorkspace workspace;
    std::vector<RayBatch> batches;  // per bounce
    std::vector<std::vector<Hit>> hits;
    std::vector<DrawRayBatch> draw_batches;
    Buffer draw_buffer;
    std::size_t draw_capacity = 0;  // records
    VertexArray draw_vertex_array = VertexArray::create();

    GpuStageTimer<kStageCount> gpu_timer;
    FrameTimings timings;
    std::uint64_t frame = 0;

    Impl() { describe_draw_rays(); }

    void describe_draw_rays() {
        const GLuint vao = draw_vertex_array.id();
        struct Attribute { GLint size; GLenum type; GLboolean normalized; GLuint offset; };
        const Attribute attributes[4] = {
            {3, GL_FLOAT, GL_FALSE, offsetof(DrawRay, origin)},
            {3, GL_FLOAT, GL_FALSE, offsetof(DrawRay, hit)},
            {4, GL_INT_2_10_10_10_REV, GL_TRUE, offsetof(DrawRay, normal)},
            {2, GL_HALF_FLOAT, GL_FALSE, offsetof(DrawRay, texcoord)},
        };
        for (GLuint i = 0; i < 4; ++i) {
            glEnableVertexArrayAttrib(vao, i);
            glVertexArrayAttribFormat(vao, i, attributes[i].size, attributes[i].type,
                                      attributes[i].normalized, attributes[i].offset);
            glVertexArrayAttribBinding(vao, i, 0);
        }
    }

    // (Re)allocates whatever the options and the output size need.
    void prepare_targets(const Camera& camera) {
        const int gw = scaled(camera.width, options.gbuffer_scale);
        const int gh = scaled(camera.height, options.gbuffer_scale);
        if (!gbuffer || gbuffer->width() != gw || gbuffer->height() != gh) {
            gbuffer = std::make_unique<GBuffer>(gw, gh);
            rbuffers.clear();
        }
        if (options.bounces == 0) {
            // Nothing is read back; drop the PBOs so that turning reflections on again never
            // traces a G-buffer left from before.
            readback.reset();
        } else if (!readback || readback->uses_pbo() != options.use_pbo) {
            readback = std::make_unique<GBufferReadback>(options.use_pbo);
        }
        const auto bounces = static_cast<std::size_t>(options.bounces);
        if (rbuffers.size() != bounces) {
            rbuffers.clear();
            for (std::size_t b = 0; b < bounces; ++b) {
                rbuffers.emplace_back("R-buffer " + std::to_string(b + 1), gw, gh, GL_SRGB8,
                                      false, GL_LINEAR);
            }
            rbuffers_fresh = true;
        }
        const std::size_t records = static_cast<std::size_t>(gw) * static_cast<std::size_t>(gh) *
                                    (bounces > 0 ? bounces : 1);
        if (draw_capacity != records) {
            // Preallocated to the G-buffer's pixel count per bounce: a frame never needs more.
            draw_buffer = Buffer::create();
            glNamedBufferStorage(draw_buffer.id(), static_cast<GLsizeiptr>(records * sizeof(DrawRay)),
                                 nullptr, GL_DYNAMIC_STORAGE_BIT);
            glVertexArrayVertexBuffer(draw_vertex_array.id(), 0, draw_buffer.id(), 0, sizeof(DrawRay));
            draw_capacity = records;
        }
        if (!output || output.width() != camera.width || output.height() != camera.height) {
            output = ColorTarget("output", camera.width, camera.height, GL_RGBA8, true, GL_NEAREST);
        }
        batches.resize(bounces);
        hits.resize(bounces);
        draw_batches.resize(bounces);
    }

    void draw_scene(const ShaderProgram& program, Vec3 light) {
        glBindVertexArray(geometry.vertex_array());
        for (const TriangleRun& run : geometry.runs()) {
            set_material(program, flat.materials[run.material], light);
            glDrawArrays(GL_TRIANGLES, static_cast<GLint>(run.first_vertex),
                         static_cast<GLsizei>(run.vertex_count));
        }
        glBindVertexArray(0);
    }

    void gbuffer_pass(const Scene& scene, const Camera& camera) {
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, gbuffer->framebuffer());
        glViewport(0, 0, gbuffer->width(), gbuffer->height());
        glDisable(GL_FRAMEBUFFER_SRGB);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        const float zero[4] = {0, 0, 0, 0};
        for (std::size_t i = 0; i < kGBufferChannels.size(); ++i) {
            glClearNamedFramebufferfv(gbuffer->framebuffer(), GL_COLOR, static_cast<GLint>(i), zero);
        }
        glClearNamedFramebufferfi(gbuffer->framebuffer(), GL_DEPTH_STENCIL, 0, 1.0f, 0);
        gbuffer_program.use();
        set_matrix(gbuffer_program.uniform("u_view"), view_matrix(camera));
        set_matrix(gbuffer_program.uniform("u_projection"), projection_matrix(camera));
        draw_scene(gbuffer_program, scene.light_position);
    }

    // R-buffers from the last bounce back to the first: each mixes in the one drawn before.
    void rbuffer_pass(const Scene& scene, const Camera& gbuffer_camera) {
        const bool clear = options.interlace == 1 || rbuffers_fresh;
        rbuffers_fresh = false;
        glDisable(GL_DEPTH_TEST);
        glEnable(GL_FRAMEBUFFER_SRGB);  // the R-buffers are GL_SRGB8: writes are encoded
        rbuffer_program.use();
        set_matrix(rbuffer_program.uniform("u_view_projection"),
                   projection_matrix(gbuffer_camera) * view_matrix(gbuffer_camera));
        glUniform1i(rbuffer_program.uniform("u_next_bounce"), 0);
        glBindVertexArray(draw_vertex_array.id());
        const std::size_t per_bounce =
            static_cast<std::size_t>(gbuffer->width()) * static_cast<std::size_t>(gbuffer->height());
        for (std::size_t b = rbuffers.size(); b-- > 0;) {
            const ColorTarget& target = rbuffers[b];
            glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target.framebuffer());
            glViewport(0, 0, target.width(), target.height());
            if (clear) {
                const Vec3 bg = scene.background;
                const float color[4] = {bg.x, bg.y, bg.z, 1.0f};
                glClearNamedFramebufferfv(target.framebuffer(), GL_COLOR, 0, color);
            }
            const bool has_next = b + 1 < rbuffers.size();
            glUniform1i(rbuffer_program.uniform("u_has_next_bounce"), has_next ? 1 : 0);
            glBindTextureUnit(0, has_next ? rbuffers[b + 1].texture() : 0);
            for (const MaterialRange& range : draw_batches[b].ranges) {
                set_material(rbuffer_program, flat.materials[range.material], scene.light_position);
                glDrawArrays(GL_POINTS, static_cast<GLint>(b * per_bounce + range.first),
                             static_cast<GLsizei>(range.count));
            }
        }
        glBindTextureUnit(0, 0);
        glBindVertexArray(0);
        glDisable(GL_FRAMEBUFFER_SRGB);
    }

    void final_pass(const Scene& scene, const Camera& camera) {
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, output.framebuffer());
        glViewport(0, 0, output.width(), output.height());
        glEnable(GL_DEPTH_TEST);
        // The output holds sRGB-encoded values in a plain RGBA8 texture (final.frag encodes).
        const Vec3 bg = scene.background;
        const float color[4] = {linear_to_srgb(bg.x), linear_to_srgb(bg.y), linear_to_srgb(bg.z), 1};
        glClearNamedFramebufferfv(output.framebuffer(), GL_COLOR, 0, color);
        glClearNamedFramebufferfi(output.framebuffer(), GL_DEPTH_STENCIL, 0, 1.0f, 0);
        final_program.use();
        set_matrix(final_program.uniform("u_view"), view_matrix(camera));
        set_matrix(final_program.uniform("u_projection"), projection_matrix(camera));
        set_vec3(final_program.uniform("u_eye"), camera.eye);
        glUniform2f(final_program.uniform("u_output_size"), static_cast<float>(output.width()),
                    static_cast<float>(output.height()));
        glUniform1i(final_program.uniform("u_reflection"), 0);
        glUniform1i(final_program.uniform("u_reflections"), rbuffers.empty() ? 0 : 1);
        glBindTextureUnit(0, rbuffers.empty() ? 0 : rbuffers[0].texture());
        draw_scene(final_program, scene.light_position);
        glBindTextureUnit(0, 0);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    }

    void render(const Scene& scene, const Camera& camera) {
        const Clock::time_point frame_start = Clock::now();
        FrameTimings t;
        t.frame = frame;
        const auto cpu = [&](Stage s) -> double& { return t.cpu_ms[static_cast<std::size_t>(s)]; };
        const auto gpu_begin = [&](Stage s) { gpu_timer.begin(static_cast<std::size_t>(s)); };
        const auto gpu_end = [&](Stage s) { gpu_timer.end(static_cast<std::size_t>(s)); };

        Clock::time_point start = Clock::now();
        flatten(scene, flat);
        cpu(Stage::flatten) = ms_since(start);

        start = Clock::now();
        prepare_targets(camera);
        geometry.upload(flat);
        cpu(Stage::scene_upload) = ms_since(start);

        start = Clock::now();
        gpu_begin(Stage::gbuffer);
        gbuffer_pass(scene, camera);
        gpu_end(Stage::gbuffer);
        cpu(Stage::gbuffer) = ms_since(start);

        if (options.bounces > 0) {
            start = Clock::now();
            gpu_begin(Stage::readback);
            const ReadbackFrame& read = readback->read(*gbuffer, camera);
            gpu_end(Stage::readback);
            const Camera gbuffer_camera = read.camera;
            cpu(Stage::readback) = ms_since(start);

            start = Clock::now();
            gbuffer_reflection_rays(read.view, read.camera,
                                    {options.interlace, static_cast<int>(frame % static_cast<std::uint64_t>(options.interlace))},
                                    batches[0]);
            readback->release();
            cpu(Stage::ray_generation) = ms_since(start);

            for (std::size_t b = 0; b < batches.size(); ++b) {
                if (b > 0) {
                    start = Clock::now();
                    next_bounce_rays(flat, batches[b - 1], hits[b - 1], batches[b]);
                    cpu(Stage::ray_generation) += ms_since(start);
                }
                start = Clock::now();
                hits[b].resize(batches[b].rays.size());
                trace_dacrt(flat, batches[b].rays, hits[b], options.tracer, workspace);
                cpu(Stage::trace) += ms_since(start);
                t.reflection_rays += batches[b].rays.size();

                start = Clock::now();
                pack_draw_rays(flat, batches[b], hits[b], draw_batches[b]);
                t.reflection_hits += draw_batches[b].records.size();
                cpu(Stage::packing) += ms_since(start);
            }

            start = Clock::now();
            const std::size_t per_bounce = static_cast<std::size_t>(gbuffer->width()) *
                                           static_cast<std::size_t>(gbuffer->height());
            for (std::size_t b = 0; b < draw_batches.size(); ++b) {
                const auto& records = draw_batches[b].records;
                if (records.empty()) continue;
                glNamedBufferSubData(draw_buffer.id(),
                                     static_cast<GLintptr>(b * per_bounce * sizeof(DrawRay)),
                                     static_cast<GLsizeiptr>(records.size() * sizeof(DrawRay)),
                                     records.data());
            }
            cpu(Stage::upload) = ms_since(start);

            start = Clock::now();
            gpu_begin(Stage::rbuffer);
            rbuffer_pass(scene, gbuffer_camera);
            gpu_end(Stage::rbuffer);
            cpu(Stage::rbuffer) = ms_since(start);
        }

        start = Clock::now();
        gpu_begin(Stage::final_pass);
        final_pass(scene, camera);
        gpu_end(Stage::final_pass);
        cpu(Stage::final_pass) = ms_since(start);
        check_gl("rendering a frame");

        t.gpu_ms = gpu_timer.collect();  // waits for the frame's GPU work
        t.frame_ms = ms_since(frame_start);
        timings = t;
        ++frame;
    }
};

Renderer::Renderer(const RenderOptions& options) : impl_(std::make_unique<Impl>()) {
    set_options(options);
}
Renderer::~Renderer() = default;

void Renderer::set_options(const RenderOptions& options) {
    validate(options);
    impl_->options = options;
}
const RenderOptions& Renderer::options() const { return impl_->options; }

void Renderer::render(const Scene& scene, const Camera& camera) { impl_->render(scene, camera); }

Image Renderer::read_image() const {
    if (!impl_->output) throw GlError("no frame has been rendered yet");
    Image image;
    image.width = impl_->output.width();
    image.height = impl_->output.height();
    image.rgb = impl_->output.read_rgb8();
    return image;
}

unsigned Renderer::output_framebuffer() const { return impl_->output.framebuffer(); }
int Renderer::output_width() const { return impl_->output.width(); }
int Renderer::output_height() const { return impl_->output.height(); }
const FrameTimings& Renderer::timings() const { return impl_->timings; }
int Renderer::gbuffer_width() const { return impl_->gbuffer ? impl_->gbuffer->width() : 0; }
int Renderer::gbuffer_height() const { return impl_->gbuffer ? impl_->gbuffer->height() : 0; }

std::vector<std::uint16_t> Renderer::read_gbuffer_channel(std::size_t channel) const {
    const GBuffer& g = *impl_->gbuffer;
    std::vector<std::uint16_t> data(channel_bytes(kGBufferChannels.at(channel), g.width(), g.height()) / 2);
    read_channel(g, channel, reinterpret_cast<std::uintptr_t>(data.data()));
    check_gl("reading a G-buffer channel");
    return data;
}

const DrawRayBatch& Renderer::draw_rays(std::size_t bounce) const {
    return impl_->draw_batches.at(bounce);
}

Image Renderer::read_rbuffer(std::size_t bounce) const {
    const ColorTarget& target = impl_->rbuffers.at(bounce);
    Image image;
    image.width = target.width();
    image.height = target.height();
    image.rgb = target.read_rgb8();
    return image;
}

}  // namespace glint::render
