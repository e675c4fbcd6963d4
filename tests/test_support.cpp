#include "test_support.h"

#include "dacrt_with_kernels.h"
#include "glint/camera_rays.h"
#include "glint/dacrt.h"
#include "glint/oracle.h"
#include "kernel_sets.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

namespace glint::testing {

FlatScene flat_of(const Scene& scene) {
    FlatScene flat;
    flatten(scene, flat);
    return flat;
}

std::string to_string(SoupKind kind) {
    switch (kind) {
        case SoupKind::uniform: return "uniform";
        case SoupKind::clustered: return "clustered";
        case SoupKind::thin_slab: return "thin_slab";
        case SoupKind::huge_and_tiny: return "huge_and_tiny";
        case SoupKind::duplicated: return "duplicated";
        case SoupKind::zero_area: return "zero_area";
    }
    return "?";
}

FlatScene make_flat(const std::vector<std::array<Vec3, 3>>& triangles) {
    FlatScene flat;
    flat.materials.push_back({});
    Aabb box;
    for (const auto& t : triangles) {
        for (const Vec3& corner : t) box.extend(corner);
    }
    flat.grid = TriangleGrid::covering(box);
    for (const auto& t : triangles) {
        const auto id = static_cast<std::uint32_t>(flat.intersect.size());
        flat.intersect.push_back(make_intersect_triangle(t[0], t[1], t[2]));
        flat.triangles.push_back(flat.grid.triangle(t[0], t[1], t[2], id));
        flat.prims.push_back(id);
        flat.records.push_back(id);
    }
    return flat;
}

FlatScene with_records_shuffled(const FlatScene& flat, std::uint64_t seed) {
    std::vector<std::uint32_t> prims = flat.prims;
    std::shuffle(prims.begin(), prims.end(), std::mt19937_64(seed));
    FlatScene out;
    out.grid = flat.grid;
    out.materials = flat.materials;
    out.triangles.resize(prims.size());
    out.intersect.resize(prims.size());
    out.prims = prims;
    out.records.resize(prims.size());
    for (std::size_t r = 0; r < prims.size(); ++r) {
        const std::uint32_t from = flat.records[prims[r]];
        out.triangles[r] = flat.triangles[from];
        out.triangles[r].id = static_cast<std::uint32_t>(r);
        out.intersect[r] = flat.intersect[from];
        out.records[prims[r]] = static_cast<std::uint32_t>(r);
    }
    return out;
}

FlatScene make_soup(SoupKind kind, std::size_t count, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    const auto point = [&] { return Vec3{unit(rng), unit(rng), unit(rng)}; };
    std::vector<std::array<Vec3, 3>> tris;
    std::vector<Vec3> centres;
    for (int i = 0; i < 6; ++i) centres.push_back(point());
    while (tris.size() < count) {
        Vec3 c = point();
        float size = 0.1f;
        switch (kind) {
            case SoupKind::uniform: break;
            case SoupKind::clustered:
                c = centres[rng() % centres.size()] + point() * 0.05f;
                size = 0.02f;
                break;
            case SoupKind::thin_slab: c.y *= 1e-3f; break;
            case SoupKind::huge_and_tiny: size = (rng() % 8 == 0) ? 3.0f : 1e-3f; break;
            case SoupKind::duplicated: break;
            case SoupKind::zero_area: break;
        }
        std::array<Vec3, 3> t{c + point() * size, c + point() * size, c + point() * size};
        if (kind == SoupKind::thin_slab) {
            for (Vec3& v : t) v.y = c.y + (v.y - c.y) * 1e-3f;
        }
        if (kind == SoupKind::zero_area && rng() % 3 == 0) {
            if (rng() % 2) t[2] = t[1];                               // repeated vertex
            else t[2] = t[0] + (t[1] - t[0]) * 0.5f;                 // collinear (may round)
        }
        tris.push_back(t);
        if (kind == SoupKind::duplicated && tris.size() < count && rng() % 2) {
            tris.push_back(t);  // exact copy: equal t, the smaller id must win
            if (tris.size() < count && rng() % 2) tris.push_back({t[1], t[2], t[0]});  // rotated
        }
    }
    return make_flat(tris);
}

std::vector<Ray> random_rays(std::size_t count, std::uint64_t seed, float extent) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    std::vector<Ray> rays(count);
    for (std::size_t i = 0; i < count; ++i) {
        Ray& r = rays[i];
        r.origin = Vec3{unit(rng), unit(rng), unit(rng)} * extent;
        r.direction = {unit(rng), unit(rng), unit(rng)};
        switch (rng() % 16) {
            case 0: r.direction = {0, 0, unit(rng) < 0 ? -1.0f : 1.0f}; break;  // axis-aligned
            case 1: r.direction = {unit(rng), 0, 0}; break;
            case 2: r.tfar = std::fabs(unit(rng)) * extent; break;             // limited
            case 3: r.tnear = std::fabs(unit(rng)) * extent * 0.5f; break;
            default: break;
        }
        r.id = static_cast<std::uint32_t>(i);
    }
    return rays;
}

std::vector<Ray> aimed_rays(const FlatScene& scene, std::size_t count, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), u01(0.0f, 1.0f);
    std::vector<Ray> rays(count);
    for (std::size_t i = 0; i < count; ++i) {
        const IntersectTriangle& t = scene.intersect[rng() % scene.size()];
        float a = u01(rng), b = u01(rng);
        if (a + b > 1) {
            a = 1 - a;
            b = 1 - b;
        }
        switch (rng() % 8) {
            case 0: b = 0; break;          // on edge v0-v1
            case 1: a = 1 - b; break;      // on edge v1-v2
            case 2: a = b = 0; break;      // on vertex v0
            default: break;
        }
        const Vec3 target = t.v0 + t.e1 * a + t.e2 * b;
        Ray& r = rays[i];
        r.origin = Vec3{unit(rng), unit(rng), unit(rng)} * 2.0f;
        r.direction = target - r.origin;
        r.id = static_cast<std::uint32_t>(i);
    }
    return rays;
}

std::vector<Ray> mixed_rays(const FlatScene& scene, std::size_t count, std::uint64_t seed) {
    const auto random = random_rays(count - count / 2, seed);
    const auto aimed = aimed_rays(scene, count / 2, seed + 1);
    std::vector<Ray> rays;
    for (std::size_t i = 0; i < count; ++i) {
        rays.push_back(i % 2 == 0 ? random[i / 2] : aimed[i / 2]);
        rays.back().id = static_cast<std::uint32_t>(i);
    }
    return rays;
}

namespace {
std::string describe(const Hit& h) {
    std::ostringstream s;
    s << "{prim " << h.prim << ", t " << h.t << " (0x" << std::hex << std::bit_cast<std::uint32_t>(h.t)
      << std::dec << "), u " << h.u << ", v " << h.v << "}";
    return s.str();
}
}  // namespace

::testing::AssertionResult hits_identical(std::span<const Hit> expected, std::span<const Hit> actual) {
    if (expected.size() != actual.size()) {
        return ::testing::AssertionFailure() << "sizes differ: " << expected.size() << " vs "
                                             << actual.size();
    }
    std::size_t differences = 0;
    std::ostringstream first;
    for (std::size_t i = 0; i < expected.size(); ++i) {
        // Bitwise, so that -0 and +0 or two NaNs are not waved through.
        if (std::memcmp(&expected[i], &actual[i], sizeof(Hit)) != 0) {
            if (differences < 5) {
                first << "\n  ray " << i << ": expected " << describe(expected[i]) << ", got "
                      << describe(actual[i]);
            }
            ++differences;
        }
    }
    if (differences == 0) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << differences << " of " << expected.size()
                                         << " hits differ" << first.str();
}

MovedCase moved_case(const FlatScene& flat, std::span<const Ray> rays, Vec3 offset, float scale) {
    std::vector<std::array<Vec3, 3>> tris;
    for (std::size_t id = 0; id < flat.size(); ++id) {  // by id: the hits keep their prims
        const IntersectTriangle& t = flat.intersect[flat.records[id]];
        tris.push_back({t.v0 * scale + offset, (t.v0 + t.e1) * scale + offset,
                        (t.v0 + t.e2) * scale + offset});
    }
    MovedCase moved{make_flat(tris), {rays.begin(), rays.end()}};
    for (Ray& r : moved.rays) {
        r.origin = r.origin * scale + offset;
        r.tnear *= scale;
        r.tfar *= scale;
    }
    return moved;
}

std::vector<Ray> small_camera_rays(const Scene& scene, int width, int height) {
    Camera camera = scene.camera;
    camera.width = width;
    camera.height = height;
    return camera_rays(camera);
}

void expect_tracers_match_oracle(const FlatScene& flat, std::span<const Ray> rays,
                                 std::size_t min_hits, const std::string& where) {
    std::vector<Hit> expected(rays.size()), actual(rays.size());
    trace_oracle(flat, rays, expected);
    std::size_t hits = 0;
    for (const Hit& h : expected) hits += h.is_hit() ? 1 : 0;
    EXPECT_GE(hits, min_hits) << where;
    trace_dacrt_reference(flat, rays, actual);
    EXPECT_TRUE(testing::hits_identical(expected, actual)) << where << ", the serial reference";
    for (const KernelSet& set : kernel_sets()) {
        DacrtWorkspace workspace;
        trace_dacrt_with(flat, rays, actual, {}, workspace, set.kernels);
        EXPECT_TRUE(testing::hits_identical(expected, actual))
            << where << ", trace_dacrt, " << set.name;
    }
}

void expect_scene_matches_oracle(const Scene& scene) {
    const FlatScene flat = flat_of(scene);
    const std::vector<Ray> primary = small_camera_rays(scene, 256, 144);
    // The room is closed, so every camera ray hits something.
    expect_tracers_match_oracle(flat, primary, primary.size(), "camera rays");

    std::vector<Hit> hits(primary.size());
    trace_dacrt_reference(flat, primary, hits);
    const auto reflect = secondary_rays(flat, primary, hits, SecondaryKind::reflect, 0);
    const auto diffuse = secondary_rays(flat, primary, hits, SecondaryKind::diffuse, 7);
    ASSERT_GT(reflect.size(), 500u) << "the reflective object should be in view";
    expect_tracers_match_oracle(flat, reflect, reflect.size() * 9 / 10, "reflection rays");
    expect_tracers_match_oracle(flat, diffuse, diffuse.size() * 9 / 10, "diffuse rays");

    // Random rays from inside the room: a closed room means every valid ray hits.
    auto random = testing::random_rays(20000, 11, 3.5f);
    for (Ray& r : random) {
        r.origin.y = r.origin.y * 0.6f + 2.5f;
        r.tnear = 0;
        r.tfar = kInfinity;
    }
    expect_tracers_match_oracle(flat, random, random.size(), "random rays");
}


std::filesystem::path fresh_temp_dir(const std::string& name) {
    const auto dir = std::filesystem::path(::testing::TempDir()) /
                     ("glint_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

std::string shell_quoted(const std::filesystem::path& path) {
    std::string word = "'";  // appended piecewise: GCC 12 warns falsely on a + chain (PR 105329)
    word += path.string();
    word += '\'';
    return word;
}

CommandResult run_glint(const std::string& args) { return run_glint_wrapped("", args); }

CommandResult run_glint_wrapped(const std::string& wrapper, const std::string& args) {
    const std::string command = wrapper + (wrapper.empty() ? "" : " ") + "'" + GLINT_EXE + "' " + args + " 2>&1";
    CommandResult result;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) return result;
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, pipe)) result.output += buffer;
    const int status = ::pclose(pipe);
    result.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return result;
}

void write_text(const std::filesystem::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

}  // namespace glint::testing
