#include "embree_peer.h"

#include <cstdio>
#include <stdexcept>
#include <string>

#include <tbb/parallel_for.h>

namespace glint::bench {

namespace {

void on_embree_error(void*, RTCError code, const char* message) {
    std::fprintf(stderr, "embree error %d: %s\n", static_cast<int>(code), message ? message : "");
}

}  // namespace

EmbreeScene::EmbreeScene(const FlatScene& flat, RTCBuildQuality scene_quality, bool refit) {
    device_ = rtcNewDevice(nullptr);
    if (!device_) throw std::runtime_error("rtcNewDevice failed");
    rtcSetDeviceErrorFunction(device_, on_embree_error, nullptr);
    scene_ = rtcNewScene(device_);
    rtcSetSceneBuildQuality(scene_, scene_quality);
    if (scene_quality == RTC_BUILD_QUALITY_LOW) rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_DYNAMIC);

    const std::size_t triangles = flat.size();
    geometry_ = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    vertices_ = static_cast<float*>(rtcSetNewGeometryBuffer(
        geometry_, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * triangles));
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geometry_, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles));
    for (std::size_t i = 0; i < 3 * triangles; ++i) indices[i] = static_cast<unsigned>(i);
    if (refit) rtcSetGeometryBuildQuality(geometry_, RTC_BUILD_QUALITY_REFIT);
    rtcAttachGeometry(scene_, geometry_);
    update(flat);
}

EmbreeScene::~EmbreeScene() {
    rtcReleaseGeometry(geometry_);
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
}

void EmbreeScene::update(const FlatScene& flat) {
    // Each instance's faces, from the world-space vertices that flattening transformed.
    for (std::size_t instance = 0; instance < flat.instances.size(); ++instance) {
        const Mesh& mesh = flat.scene->meshes[flat.scene->instances[instance].mesh];
        const Vec3* positions = flat.world_positions(instance);
        float* out = vertices_ + 9 * std::size_t{flat.instances[instance].first_id};
        tbb::parallel_for(std::size_t{0}, mesh.faces.size(), [&](std::size_t f) {
            for (int k = 0; k < 3; ++k) {
                const Vec3 v = positions[mesh.faces[f][k]];
                out[9 * f + 3 * k + 0] = v.x;
                out[9 * f + 3 * k + 1] = v.y;
                out[9 * f + 3 * k + 2] = v.z;
            }
        });
    }
    rtcUpdateGeometryBuffer(geometry_, RTC_BUFFER_TYPE_VERTEX, 0);
    rtcCommitGeometry(geometry_);
    rtcCommitScene(scene_);
}

void EmbreeScene::trace(std::span<const Ray> rays, std::vector<RTCRayHit>& hits) const {
    hits.resize(rays.size());
    constexpr std::size_t kChunk = 256;
    tbb::parallel_for(std::size_t{0}, (rays.size() + kChunk - 1) / kChunk, [&](std::size_t c) {
        const std::size_t begin = c * kChunk, end = std::min(rays.size(), begin + kChunk);
        for (std::size_t i = begin; i < end; ++i) {
            const Ray& r = rays[i];
            RTCRayHit& h = hits[i];
            h.ray.org_x = r.origin.x;
            h.ray.org_y = r.origin.y;
            h.ray.org_z = r.origin.z;
            h.ray.tnear = r.tnear;
            h.ray.dir_x = r.direction.x;
            h.ray.dir_y = r.direction.y;
            h.ray.dir_z = r.direction.z;
            h.ray.time = 0;
            h.ray.tfar = r.tfar;
            h.ray.mask = 0xFFFFFFFFu;
            h.ray.id = static_cast<unsigned>(i);
            h.ray.flags = 0;
            h.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            h.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        }
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        rtcIntersect1M(scene_, &context, hits.data() + begin, static_cast<unsigned>(end - begin),
                       sizeof(RTCRayHit));
    });
}

double agreement(std::span<const RTCRayHit> embree, std::span<const Hit> glint) {
    std::size_t same = 0;
    for (std::size_t i = 0; i < embree.size() && i < glint.size(); ++i) {
        const bool embree_hit = embree[i].hit.geomID != RTC_INVALID_GEOMETRY_ID;
        same += embree_hit ? (glint[i].prim == embree[i].hit.primID) : !glint[i].is_hit();
    }
    return embree.empty() ? 1.0 : static_cast<double>(same) / static_cast<double>(embree.size());
}

}  // namespace glint::bench
