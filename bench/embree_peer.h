#pragma once
// Embree 3 on Glint's triangles and rays: the benchmark's peer (built only when Debian's
// libembree-dev is found). Each triangle is three unshared vertices, so Embree sees exactly
// the triangles Glint traces, with the same ids.

#include <embree3/rtcore.h>

#include <span>
#include <vector>

#include "glint/flat_scene.h"
#include "glint/ray.h"

namespace glint::bench {

/// One Embree scene holding one triangle mesh, updated from a FlatScene.
class EmbreeScene {
public:
    /// scene_quality: RTC_BUILD_QUALITY_LOW or _MEDIUM; refit: commits after the first
    /// refit the existing BVH to the new vertices instead of rebuilding it.
    EmbreeScene(const FlatScene& flat, RTCBuildQuality scene_quality, bool refit);
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    /// Copies the triangles' vertices into Embree's buffer and commits (build or refit).
    void update(const FlatScene& flat);

    /// Traces the rays in parallel chunks of rtcIntersect1M (in the caller's task arena).
    void trace(std::span<const Ray> rays, std::vector<RTCRayHit>& hits) const;

private:
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    RTCGeometry geometry_ = nullptr;
    float* vertices_ = nullptr;
};

/// Fraction of rays whose Embree hit names the same triangle (or also misses) as Glint's.
double agreement(std::span<const RTCRayHit> embree, std::span<const Hit> glint);

}  // namespace glint::bench
