#include "triangle_passes.h"

#include <benchmark/benchmark.h>

#include <tbb/global_control.h>

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "bench_scenes.h"
#include "dacrt_split.h"
#include "glint/dacrt.h"
#include "simd/kernels.h"

namespace glint::bench {
namespace {

// A node of the tree the splitter builds: its triangles are [begin, end) of array `array`.
struct Node {
    std::size_t begin, end;
    int array;
    NodeBounds bounds;
};

enum class Pass { place, count };

// One thread, the widest ISA: per iteration, the scene's triangles are copied afresh and
// split level by level down to nodes of the tracer's leaf size by TriangleSplitter::choose,
// as the tracer splits them. The time is that of the placing (choose), or, for Pass::count,
// that of a count of each node's left ones before its level is placed, on triangles just
// written by the level above, as the passes of a two-level split would find them; each
// case times one pass alone, so that neither warms the cache for the other in its time.
// Counters: ns_per_triangle, the pass's time per triangle it reads, and levels, the
// triangles it read in a tree over the scene's.
void BM_TrianglePasses(benchmark::State& state, std::string scene_name, Pass timed) {
    const FlatScene& flat = bench_scene(scene_name).flat;
    const tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
    const simd::Kernels kernels = simd::kernels(resolve_isa(Isa::automatic));
    const DacrtOptions options;
    std::vector<Triangle> first, second;
    using Clock = std::chrono::steady_clock;
    double total_seconds = 0;
    std::size_t triangles = 0, left = 0;
    for (auto _ : state) {
        const NodeBounds root = copy_with_bounds(flat.triangles, first, kernels.triangles);
        second.resize(first.size());
        TriangleSplitter splitter(first, second, options, kernels.triangles);
        std::vector<Node> level{{0, first.size(), 0, root}}, next;
        double seconds = 0;
        for (std::size_t depth = 0; !level.empty(); ++depth) {
            const Clock::time_point counting = Clock::now();
            if (timed == Pass::count) {
                for (const Node& n : level) {
                    left += kernels.triangles.count_left(
                        splitter.range(n.array, n.begin, n.end),
                        SplitPlane::midpoint(n.bounds.centroids));
                }
            }
            const Clock::time_point placing = Clock::now();
            next.clear();
            for (const Node& n : level) {
                const TriangleSplitter::Split split =
                    splitter.choose(n.begin, n.end, n.array, n.bounds, depth, false);
                for (const Node& child : {Node{n.begin, split.mid, split.array, split.left},
                                         Node{split.mid, n.end, split.array, split.right}}) {
                    if (child.end - child.begin > options.leaf_max_triangles) next.push_back(child);
                }
                triangles += n.end - n.begin;
            }
            const Clock::time_point placed = Clock::now();
            seconds += std::chrono::duration<double>(
                           timed == Pass::count ? placing - counting : placed - placing)
                           .count();
            level.swap(next);
        }
        total_seconds += seconds;
        state.SetIterationTime(seconds);
    }
    benchmark::DoNotOptimize(left);
    state.counters["ns_per_triangle"] = total_seconds * 1e9 / static_cast<double>(triangles);
    state.counters["levels"] =
        static_cast<double>(triangles) /
        static_cast<double>(flat.triangles.size() * static_cast<std::size_t>(state.iterations()));
}

}  // namespace

void register_triangle_passes() {
    for (const char* scene : {"dragon-room:4", "dragon-room:1"}) {
        for (const auto& [name, pass] : {std::pair{"place", Pass::place}, {"count", Pass::count}}) {
            benchmark::RegisterBenchmark(
                (std::string("triangle-passes/") + scene + "/" + name).c_str(), BM_TrianglePasses,
                std::string(scene), pass)
                ->Unit(benchmark::kMillisecond)
                ->UseManualTime()
                ->MinTime(1.0);
        }
    }
}

}  // namespace glint::bench
