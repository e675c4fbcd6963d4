#pragma once
// Scenes, rays and comparisons shared by the tests.

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <ostream>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "glint/flat_scene.h"
#include "glint/ray.h"
#include "glint/scene.h"

namespace glint::testing {

/// Kinds of random triangle soup the tracer must handle exactly.
enum class SoupKind { uniform, clustered, thin_slab, huge_and_tiny, duplicated, zero_area };
std::string to_string(SoupKind kind);
/// How GoogleTest names a SoupKind parameter (in ctest's test names, among others).
inline void PrintTo(SoupKind kind, std::ostream* os) { *os << to_string(kind); }

/// A random soup of `count` triangles in roughly [-1, 1]^3, reproducible from `seed`.
FlatScene make_soup(SoupKind kind, std::size_t count, std::uint64_t seed);

/// A FlatScene of explicit triangles (one material), for the tracer alone: with no scene
/// behind it, it has no shading attributes (FlatScene::full throws).
FlatScene make_flat(const std::vector<std::array<Vec3, 3>>& triangles);

/// The same triangles with their records in a random order, reproducible from `seed`: the
/// tracers must give the same hits whatever the order (FlatScene). Shading attributes are
/// not kept (FlatScene::full throws).
FlatScene with_records_shuffled(const FlatScene& flat, std::uint64_t seed);

/// Rays with origins in [-2, 2]^3 and random directions (a few axis-aligned ones and a few
/// with tnear/tfar limits mixed in), reproducible from `seed`.
std::vector<Ray> random_rays(std::size_t count, std::uint64_t seed, float extent = 2.0f);

/// Rays from random origins in [-2, 2]^3 towards random points of random triangles of the
/// scene: inside, and exactly on edges and vertices (where neighbours tie).
std::vector<Ray> aimed_rays(const FlatScene& scene, std::size_t count, std::uint64_t seed);

/// Half random_rays, half aimed_rays, interleaved.
std::vector<Ray> mixed_rays(const FlatScene& scene, std::size_t count, std::uint64_t seed);

/// A scene of explicit triangles and its rays, every point p of both moved to p * scale +
/// offset (tnear and tfar scaled with them, so that t names the same points).
struct MovedCase {
    FlatScene flat;
    std::vector<Ray> rays;
};
MovedCase moved_case(const FlatScene& flat, std::span<const Ray> rays, Vec3 offset, float scale);

/// Checks that two hit arrays are identical to the bit and reports the first few that are not.
::testing::AssertionResult hits_identical(std::span<const Hit> expected, std::span<const Hit> actual);

/// Primary rays of the scene's camera at a reduced size, with the same view.
std::vector<Ray> small_camera_rays(const Scene& scene, int width, int height);

/// The scene flattened.
FlatScene flat_of(const Scene& scene);
FlatScene flat_of(const Scene&& scene) = delete;  // the FlatScene refers to the scene

/// The serial reference and the parallel tracer with every kernel set (kernel_sets.h: every
/// ISA the CPU has, and 16 lanes on AVX2) give the oracle's hits bit for bit, of which there
/// are at least `min_hits` (so that a case tests hits, not misses); `where` names the case.
void expect_tracers_match_oracle(const FlatScene& flat, std::span<const Ray> rays,
                                 std::size_t min_hits, const std::string& where);

/// expect_tracers_match_oracle on the scene's camera rays (at 256x144), their reflection and
/// diffuse rays, and random rays from inside the room; every camera and random ray hits (the
/// room is closed).
void expect_scene_matches_oracle(const Scene& scene);

/// A fresh empty folder under the test temp dir.
std::filesystem::path fresh_temp_dir(const std::string& name);

/// What a command printed (stdout and stderr together) and its exit status.
struct CommandResult {
    int status = -1;
    std::string output;
};

/// A path as one shell word, in single quotes (for run_glint's argument strings).
std::string shell_quoted(const std::filesystem::path& path);

/// Runs the built glint executable with the given arguments (a shell word list).
CommandResult run_glint(const std::string& args);
/// The same, started by a wrapper command ("env -u DISPLAY", "xvfb-run -a").
CommandResult run_glint_wrapped(const std::string& wrapper, const std::string& args);

/// Writes text to a file.
void write_text(const std::filesystem::path& path, const std::string& text);

}  // namespace glint::testing
