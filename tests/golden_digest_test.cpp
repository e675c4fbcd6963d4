// The committed digests of fixed cases (tests/golden/hit_digests.txt, written through the
// glint CLI by scripts/refresh-golden) against the library traced here: a change of hit
// semantics, arithmetic or ray generation shows up as a changed digest.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "glint/builtin_scenes.h"
#include "glint/camera_rays.h"
#include "glint/dacrt.h"
#include "glint/ray_file.h"
#include "test_support.h"

namespace glint {
namespace {

TEST(GoldenDigests, MatchTheCommittedFile) {
    std::ifstream in(GLINT_GOLDEN_DIGESTS);
    ASSERT_TRUE(in) << "missing " << GLINT_GOLDEN_DIGESTS;
    std::string line;
    int cases = 0;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream words(line);
        std::string scene_name, kind, digest;
        words >> scene_name >> kind >> digest;
        SCOPED_TRACE(line);
        const Scene scene = load_scene(scene_name);
        const FlatScene flat = testing::flat_of(scene);
        std::vector<Ray> rays = camera_rays(scene.camera);
        std::vector<Hit> hits(rays.size());
        trace_dacrt(flat, rays, hits);
        if (kind == "reflect") {
            rays = secondary_rays(flat, rays, hits, SecondaryKind::reflect, 1);
            hits.assign(rays.size(), Hit{});
            trace_dacrt(flat, rays, hits);
        } else {
            ASSERT_EQ(kind, "primary");
        }
        EXPECT_EQ(hits_digest(hits), digest) << "run scripts/refresh-golden if this change is meant";
        ++cases;
    }
    EXPECT_EQ(cases, 4);
}

}  // namespace
}  // namespace glint
