#include "bench_scenes.h"

#include <cstring>
#include <map>
#include <memory>
#include <mutex>

#include "glint/builtin_scenes.h"
#include "glint/camera_rays.h"
#include "glint/dacrt.h"

namespace glint::bench {

const char* to_string(RayKind kind) {
    switch (kind) {
        case RayKind::primary: return "primary";
        case RayKind::reflect: return "reflect";
        case RayKind::diffuse: return "diffuse";
    }
    return "?";
}

const std::vector<Ray>& BenchScene::rays(RayKind kind) const {
    return kind == RayKind::primary ? primary : kind == RayKind::reflect ? reflect : diffuse;
}

const BenchScene& bench_scene(const std::string& name) {
    static std::mutex mutex;
    static std::map<std::string, std::unique_ptr<BenchScene>> cache;
    std::lock_guard lock(mutex);
    auto& slot = cache[name];
    if (!slot) {
        auto s = std::make_unique<BenchScene>();
        s->name = name;
        s->scene = load_scene(name);
        flatten(s->scene, s->flat);
        s->primary = camera_rays(s->scene.camera);
        std::vector<Hit> hits(s->primary.size());
        trace_dacrt(s->flat, s->primary, hits);
        s->reflect = secondary_rays(s->flat, s->primary, hits, SecondaryKind::reflect, 0);
        s->diffuse = secondary_rays(s->flat, s->primary, hits, SecondaryKind::diffuse, 1);
        slot = std::move(s);
    }
    return *slot;
}

CheckedRays::CheckedRays(const BenchScene& scene, RayKind kind)
    : rays(scene.rays(kind)), reference(rays.size()) {
    trace_dacrt_reference(scene.flat, rays, reference);
}

bool CheckedRays::match(std::span<const Hit> hits) const {
    return hits.size() == reference.size() &&
           std::memcmp(hits.data(), reference.data(), hits.size() * sizeof(Hit)) == 0;
}

}  // namespace glint::bench
