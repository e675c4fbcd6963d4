#include <iostream>
#include <memory>
#include <string>

#include "cli_common.h"
#include "commands.h"
#include "glint/builtin_scenes.h"
#include "glint/camera_rays.h"
#include "glint/dacrt.h"
#include "glint/flat_scene.h"
#include "glint/ray_file.h"

namespace glint::app {

namespace {

struct RaysArgs {
    std::string scene, kind = "primary", out;
    std::uint64_t seed = 1;
    CameraFlags camera;
};

int run_rays(const RaysArgs& args) {
    Scene scene = load_scene(args.scene);
    scene.camera = args.camera.apply(scene.camera);
    std::vector<Ray> rays = camera_rays(scene.camera);
    if (args.kind != "primary") {
        FlatScene flat;
        flatten(scene, flat);
        std::vector<Hit> hits(rays.size());
        trace_dacrt(flat, rays, hits);
        const auto kind = args.kind == "reflect" ? SecondaryKind::reflect : SecondaryKind::diffuse;
        rays = secondary_rays(flat, rays, hits, kind, args.seed);
    }
    write_rays(args.out, rays);
    std::cout << "wrote " << rays.size() << ' ' << args.kind << " rays of " << scene.name << " ("
              << scene.camera.width << 'x' << scene.camera.height << ") to " << args.out << '\n';
    if (rays.empty()) std::cerr << "glint: warning: no rays: nothing reflective is in view\n";
    return 0;
}

}  // namespace

Command add_rays_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("rays", "Write camera, reflection or diffuse rays of a scene");
    auto args = std::make_shared<RaysArgs>();
    add_scene_option(*cmd, args->scene);
    cmd->add_option("--kind", args->kind,
                    "primary (through pixel centres), reflect or diffuse (from primary hits on "
                    "reflective surfaces)")
        ->check(CLI::IsMember({"primary", "reflect", "diffuse"}));
    args->camera.add_to(*cmd);
    cmd->add_option("--seed", args->seed, "seed of the diffuse directions");
    cmd->add_option("--out", args->out, "output .rays file")->required();
    return {cmd, [args] { return run_rays(*args); }};
}

}  // namespace glint::app
