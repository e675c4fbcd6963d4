#include "frame_flags.h"

#include "glint/builtin_scenes.h"
#include "glint/isa.h"
#include "glint/splitmix.h"

namespace glint::app {

void FrameFlags::add_to(CLI::App& cmd) {
    cmd.add_option("scene,--scene", scene,
                   "built-in scene (" + builtin_scene_names() + ") or model file")
        ->capture_default_str();
    camera.add_to(cmd);
    cmd.add_option("--threads", threads, "tracer threads (0 = all cores)")->check(CLI::Range(0, 4096));
    cmd.add_option("--gbuffer-scale", gbuffer_scale,
                   "G-buffer and R-buffer size as a fraction of the image (mixed resolution)")
        ->check(CLI::Range(0.1f, 1.0f))
        ->capture_default_str();
    cmd.add_option("--interlace", interlace, "trace each reflective pixel every n-th frame")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();
    cmd.add_option("--bounces", bounces, "reflection bounces (0 = no reflections)")
        ->check(CLI::Range(0, 8))
        ->capture_default_str();
    cmd.add_flag("--no-pbo", no_pbo,
                 "read the G-buffer back blocking instead of through two pixel buffers");
    cmd.add_option("--isa", isa, "SIMD path of the tracer: auto, scalar, sse4, avx2, avx512")
        ->check(CLI::IsMember({"auto", "scalar", "sse4", "avx2", "avx512"}))
        ->capture_default_str();
    cmd.add_option("--seed", seed, "start the animation at a time drawn from this seed (0: t = 0)");
    cmd.add_option("--animate", animate, "moving scene: " + animation_names())
        ->check(CLI::IsMember({"none", "turn", "wave", "orbit"}))
        ->capture_default_str();
    cmd.add_option("--fps", fps, "animation frames per second of scene time")
        ->check(CLI::Range(0.1, 1000.0))
        ->capture_default_str();
}

render::RenderOptions FrameFlags::render_options() const {
    render::RenderOptions o;
    o.gbuffer_scale = gbuffer_scale;
    o.interlace = interlace;
    o.bounces = bounces;
    o.use_pbo = !no_pbo;
    o.tracer.isa = *parse_isa(isa);  // CLI11 has checked the name
    if (!isa_supported(o.tracer.isa)) throw UsageError("--isa " + isa + ": this CPU does not support it");
    return o;
}

Animation FrameFlags::animation() const { return *parse_animation(animate); }

double FrameFlags::seconds(std::uint64_t frame) const {
    // A start time in [0, 60) s drawn from the seed.
    std::uint64_t state = seed;
    const double start =
        seed == 0 ? 0.0 : static_cast<double>(splitmix64(state) >> 11) * 0x1p-53 * 60.0;
    return start + static_cast<double>(frame) / fps;
}

std::unique_ptr<tbb::global_control> FrameFlags::thread_limit() const {
    if (threads <= 0) return nullptr;
    return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                 static_cast<std::size_t>(threads));
}

}  // namespace glint::app
