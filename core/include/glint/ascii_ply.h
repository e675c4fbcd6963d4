#pragma once
// A strict reader of ASCII PLY vertex positions and faces, in double precision, and a
// strict check of any PLY header.
//
// Why not Assimp: dragon-room is defined on the file's decimal coordinates "computed in
// double and rounded once to float", and Assimp parses straight to float with a fast parser
// that is not correctly rounded (it disagrees with strtof on 1,890 corners of the full
// dragon). This reader parses with std::from_chars, correctly rounded, into double. It only
// serves built-in scenes; model files in general go through load_model, which puts Assimp's
// floats back to the nearest (core/src/text_numbers.h).

#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace glint {

struct PlyMesh {
    std::vector<std::array<double, 3>> vertices;           // every vertex of the file
    std::vector<std::array<std::uint32_t, 3>> triangles;   // faces in file order, fanned
};

/// Throws ModelError naming the file, the line and the problem.
PlyMesh read_ascii_ply(const std::filesystem::path& path);

/// Checks a PLY file's header strictly (keywords, types, counts) and, for binary files, that
/// the body is at least as long as the header promises. Throws ModelError on a problem.
/// load_model runs this before Assimp, which loops forever on some garbled headers and
/// crashes on a binary body cut short.
void check_ply_header(const std::filesystem::path& path);

}  // namespace glint
