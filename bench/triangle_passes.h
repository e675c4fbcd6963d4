#pragma once
// triangle-passes/SCENE/{place,count}: two passes a midpoint split can make over a node's
// triangles, timed level by level down the whole tree of the scene's triangles (no rays):
// placing them on their sides (what each split costs now) and counting the left ones, a
// pass that only reads. A split that placed the triangles of two levels in one pass would
// first need to read them twice (the children's centroid bounds, then the four quarters'
// counts), so the count's cost against the placing's bounds what it could save
// (docs/performance-history.md).

namespace glint::bench {

void register_triangle_passes();

}  // namespace glint::bench
