// A text model file's coordinates load as the floats nearest their text (text_numbers.h),
// in every text format Assimp reads, though Assimp's own parser rounds many of them
// otherwise.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "glint/model_loader.h"
#include "test_support.h"
#include "text_numbers.h"

namespace glint {
namespace {

float assimp_reads(const std::string& token) { return assimp_reads_as_float(token.c_str()); }

// Triangles of their own corners (corner k of face f is vertex 3f + k), each coordinate
// written in one of several formats at one of several scales.
struct NumberedTriangles {
    std::vector<std::string> tokens;  // x y z of each vertex, as written
    std::size_t faces() const { return tokens.size() / 9; }
};

NumberedTriangles numbered_triangles(std::size_t faces, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const char* formats[] = {"%.9g", "%e", "%.7f", "%.12e", "%g"};
    const double scales[] = {1.0, 1e-6, 1e3, 37.0};
    NumberedTriangles t;
    char text[64];
    for (std::size_t i = 0; i < faces * 9; ++i) {
        std::snprintf(text, sizeof text, formats[rng() % 5], unit(rng) * scales[rng() % 4]);
        t.tokens.push_back(text);
    }
    return t;
}

// A line `prefix x y z` for every vertex, as written.
std::string vertex_lines(const NumberedTriangles& t, const std::string& prefix) {
    std::string s;
    for (std::size_t v = 0; v < t.tokens.size() / 3; ++v) {
        s +=
            prefix + t.tokens[3 * v] + ' ' + t.tokens[3 * v + 1] + ' ' + t.tokens[3 * v + 2] + '\n';
    }
    return s;
}

// A line `prefix a b c` for every face, its vertices counted from `first`.
std::string face_lines(const NumberedTriangles& t, const std::string& prefix, std::size_t first) {
    std::string s;
    for (std::size_t f = 0; f < t.faces(); ++f) {
        s += prefix + std::to_string(3 * f + first) + ' ' + std::to_string(3 * f + first + 1) +
             ' ' + std::to_string(3 * f + first + 2) + '\n';
    }
    return s;
}

std::string obj_text(const NumberedTriangles& t) {
    return "# numbers in several formats\n" + vertex_lines(t, "v ") + face_lines(t, "f ", 1);
}

std::string ply_text(const NumberedTriangles& t) {
    return "ply\nformat ascii 1.0\nelement vertex " + std::to_string(t.tokens.size() / 3) +
           "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
           std::to_string(t.faces()) + "\nproperty list uchar int vertex_indices\nend_header\n" +
           vertex_lines(t, "") + face_lines(t, "3 ", 0);
}

std::string stl_text(const NumberedTriangles& t) {
    std::string s = "solid numbers\n";
    for (std::size_t f = 0; f < t.faces(); ++f) {
        s += "facet normal 0 0 0\nouter loop\n";
        for (std::size_t k = 0; k < 3; ++k) {
            const std::size_t v = 3 * f + k;
            s += "vertex " + t.tokens[3 * v] + ' ' + t.tokens[3 * v + 1] + ' ' +
                 t.tokens[3 * v + 2] + '\n';
        }
        s += "endloop\nendfacet\n";
    }
    return s + "endsolid numbers\n";
}

std::string off_text(const NumberedTriangles& t) {
    return "OFF\n" + std::to_string(t.tokens.size() / 3) + ' ' + std::to_string(t.faces()) +
           " 0\n" + vertex_lines(t, "") + face_lines(t, "3 ", 0);
}

struct Format {
    const char* extension;
    std::function<std::string(const NumberedTriangles&)> text;
};

void PrintTo(const Format& format, std::ostream* os) { *os << format.extension; }

class TextModelNumbers : public ::testing::TestWithParam<Format> {};

// Every corner of every face, against strtof of its text. A value that two tokens share in
// Assimp's reading but that round apart keeps Assimp's (text_numbers.h), which takes two
// tokens of nine digits or more a few ulps apart: rare, hence the small allowance. Assimp
// alone reads 15% of these coordinates otherwise.
TEST_P(TextModelNumbers, CoordinatesAreTheNearestFloats) {
    const NumberedTriangles t = numbered_triangles(1000, 7);
    const auto dir = testing::fresh_temp_dir("model_numbers");
    const auto path = dir / (std::string("numbers") + GetParam().extension);
    testing::write_text(path, GetParam().text(t));

    const Scene scene = load_model(path);
    ASSERT_EQ(scene.meshes.size(), 1u);
    const Mesh& mesh = scene.meshes[0];
    ASSERT_EQ(mesh.faces.size(), t.faces());
    std::size_t assimp_misses = 0, misses = 0;
    for (std::size_t f = 0; f < t.faces(); ++f) {
        for (std::size_t k = 0; k < 3; ++k) {
            const Vec3 p = mesh.positions[mesh.faces[f][k]];
            const float got[3] = {p.x, p.y, p.z};
            for (std::size_t c = 0; c < 3; ++c) {
                const std::string& token = t.tokens[3 * (3 * f + k) + c];
                const float nearest = std::strtof(token.c_str(), nullptr);
                assimp_misses += assimp_reads(token) != nearest ? 1 : 0;
                misses += got[c] != nearest ? 1 : 0;
            }
        }
    }
    std::printf(
        "[ numbers  ] %s: of %zu coordinates, Assimp alone reads %zu otherwise, the "
        "loader %zu\n",
        GetParam().extension, t.tokens.size(), assimp_misses, misses);
    EXPECT_GT(assimp_misses, t.tokens.size() / 10) << "the case should need the fix";
    EXPECT_LE(misses, t.tokens.size() / 1000) << misses << " coordinates differ from strtof";
}

INSTANTIATE_TEST_SUITE_P(Formats, TextModelNumbers,
                         ::testing::Values(Format{".obj", obj_text}, Format{".ply", ply_text},
                                           Format{".stl", stl_text}, Format{".off", off_text}),
                         [](const auto& format) {
                             return std::string(format.param.extension + 1);
                         });

// Two tokens that Assimp reads as one float but that round to two: neither is fixed, since
// the value could be either's. And a binary file's numbers are never touched.
TEST(NumberFix, LeavesSharedValuesAndBinaryFilesAlone) {
    // Such pairs lie among decimals of nine places with an integer part: Assimp rounds the
    // fraction to a float before it adds the integer part.
    std::string first, second;
    for (int i = 0; i < 200000 && first.empty(); ++i) {
        char a[32], b[32];
        std::snprintf(a, sizeof a, "12.%09d", 123456789 + i);
        std::snprintf(b, sizeof b, "12.%09d", 123456789 + i + 1);
        if (assimp_reads(a) == assimp_reads(b) &&
            std::strtof(a, nullptr) != std::strtof(b, nullptr)) {
            first = a;
            second = b;
        }
    }
    ASSERT_FALSE(first.empty()) << "no pair found";
    // One of them at least Assimp reads wrong: alone in a file, that one is fixed.
    const float shared = assimp_reads(first);
    if (std::strtof(first.c_str(), nullptr) == shared) std::swap(first, second);
    const float nearest = std::strtof(first.c_str(), nullptr);
    ASSERT_NE(nearest, shared);
    const auto dir = testing::fresh_temp_dir("number_fix");
    testing::write_text(dir / "one.obj", "v " + first + " 0 0\n");
    testing::write_text(dir / "both.obj", "v " + first + " " + second + " 0\n");
    EXPECT_EQ(NumberFix::for_file(dir / "one.obj", ".obj")(shared), nearest);
    EXPECT_EQ(NumberFix::for_file(dir / "both.obj", ".obj")(shared), shared);

    // The same text in a binary PLY's body is not a number of the file.
    testing::write_text(dir / "binary.ply",
                        "ply\nformat binary_little_endian 1.0\nelement vertex 0\n"
                        "property float x\nend_header\n" +
                            first + "\n");
    EXPECT_EQ(NumberFix::for_file(dir / "binary.ply", ".ply").size(), 0u);
    testing::write_text(
        dir / "ascii.ply",
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n" + first + "\n");
    EXPECT_EQ(NumberFix::for_file(dir / "ascii.ply", ".ply")(shared), nearest);
}

}  // namespace
}  // namespace glint
