// Model files: the allowlisted formats load with ids in file order, and no bad file crashes.

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <random>

#include "glint/ascii_ply.h"
#include "glint/flat_scene.h"
#include "glint/model_loader.h"
#include "test_support.h"

namespace glint {
namespace {

// Four triangles whose ids can be recognised by their z (face i lies in the plane z = i).
const char* kAsciiPly =
    "ply\nformat ascii 1.0\nelement vertex 12\nproperty float x\nproperty float y\n"
    "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 1\n0 1 1\n0 0 2\n1 0 2\n0 1 2\n0 0 3\n1 0 3\n0 1 3\n"
    "3 0 1 2\n3 3 4 5\n3 6 7 8\n3 9 10 11\n";

std::vector<unsigned char> binary_ply(int vertices, int faces) {
    std::string header = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                         std::to_string(vertices) +
                         "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                         std::to_string(faces) + "\nproperty list uchar int vertex_indices\nend_header\n";
    std::vector<unsigned char> bytes(header.begin(), header.end());
    for (int i = 0; i < vertices; ++i) {
        const float v[3] = {float(i % 3 == 1), float(i % 3 == 2), float(i / 3)};
        const auto* p = reinterpret_cast<const unsigned char*>(v);
        bytes.insert(bytes.end(), p, p + sizeof v);
    }
    for (int f = 0; f < faces; ++f) {
        bytes.push_back(3);
        for (int k = 0; k < 3; ++k) {
            const int index = (3 * f + k) % vertices;
            const auto* p = reinterpret_cast<const unsigned char*>(&index);
            bytes.insert(bytes.end(), p, p + sizeof index);
        }
    }
    return bytes;
}

void write_bytes(const std::filesystem::path& path, const std::vector<unsigned char>& bytes) {
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

std::string base64(const std::vector<unsigned char>& in) {
    static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < in.size(); i += 3) {
        const std::uint32_t n = (std::uint32_t(in[i]) << 16) |
                                (i + 1 < in.size() ? std::uint32_t(in[i + 1]) << 8 : 0) |
                                (i + 2 < in.size() ? in[i + 2] : 0);
        out += table[(n >> 18) & 63];
        out += table[(n >> 12) & 63];
        out += i + 1 < in.size() ? table[(n >> 6) & 63] : '=';
        out += i + 2 < in.size() ? table[n & 63] : '=';
    }
    return out;
}

// A glTF 2.0 file with one mesh of two triangles (z = 0 and z = 1), translated by (0, 0, 5).
std::string gltf_two_triangles() {
    const float pos[18] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1};
    const std::uint16_t idx[6] = {0, 1, 2, 3, 4, 5};
    std::vector<unsigned char> buf(sizeof pos + sizeof idx);
    std::memcpy(buf.data(), pos, sizeof pos);
    std::memcpy(buf.data() + sizeof pos, idx, sizeof idx);
    return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
 "nodes":[{"mesh":0,"translation":[0,0,5]}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
 "buffers":[{"byteLength":)" + std::to_string(buf.size()) +
           R"(,"uri":"data:application/octet-stream;base64,)" + base64(buf) + R"("}],
 "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":72},{"buffer":0,"byteOffset":72,"byteLength":12}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":6,"type":"VEC3","min":[0,0,0],"max":[1,1,1]},
              {"bufferView":1,"componentType":5123,"count":6,"type":"SCALAR"}]})";
}

// `text` with its first `from` replaced by `to` (by concatenation: GCC 12 warns falsely on
// std::string::replace, PR 105329).
std::string replaced(const std::string& text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    return text.substr(0, at) + to + text.substr(at + from.size());
}

std::string load_error(const std::filesystem::path& path) {
    try {
        load_model(path);
    } catch (const ModelError& e) {
        return e.what();
    }
    return "";
}

TEST(ModelLoader, AsciiPlyKeepsFaceOrderAndGetsSmoothNormals) {
    const auto dir = testing::fresh_temp_dir("ply");
    testing::write_text(dir / "four.ply", kAsciiPly);
    const Scene scene = load_model(dir / "four.ply");
    const FlatScene flat = testing::flat_of(scene);
    ASSERT_EQ(flat.size(), 4u);
    for (std::uint32_t i = 0; i < 4; ++i) {
        EXPECT_EQ(flat.full(i).v0.z, float(i)) << "triangle ids follow the file's face order";
        EXPECT_NEAR(std::fabs(flat.full(i).n0.z), 1.0f, 1e-6f) << "normals computed";
    }
}

TEST(ModelLoader, BinaryPly) {
    const auto dir = testing::fresh_temp_dir("binply");
    write_bytes(dir / "b.ply", binary_ply(30, 10));
    const Scene scene = load_model(dir / "b.ply");
    const FlatScene flat = testing::flat_of(scene);
    ASSERT_EQ(flat.size(), 10u);
    for (std::uint32_t i = 0; i < 10; ++i) EXPECT_EQ(flat.full(i).v0.z, float(i));
}

TEST(ModelLoader, ObjWithQuadsIsFannedInOrder) {
    const auto dir = testing::fresh_temp_dir("obj");
    testing::write_text(dir / "q.obj",
                        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\n"
                        "vn 0 0 1\nf 1//1 2//1 3//1 4//1\nf 5//1 6//1 7//1\n");
    const Scene scene = load_model(dir / "q.obj");
    const FlatScene flat = testing::flat_of(scene);
    ASSERT_EQ(flat.size(), 3u);  // the quad becomes two triangles, then the triangle
    EXPECT_EQ(flat.full(0).v0.z, 0.0f);
    EXPECT_EQ(flat.full(1).v0.z, 0.0f);
    EXPECT_EQ(flat.full(2).v0.z, 1.0f);
}

TEST(ModelLoader, GltfAppliesNodeTransforms) {
    const auto dir = testing::fresh_temp_dir("gltf");
    testing::write_text(dir / "t.gltf", gltf_two_triangles());
    const Scene scene = load_model(dir / "t.gltf");
    const FlatScene flat = testing::flat_of(scene);
    ASSERT_EQ(flat.size(), 2u);
    EXPECT_FLOAT_EQ(flat.full(0).v0.z, 5.0f);
    EXPECT_FLOAT_EQ(flat.full(1).v0.z, 6.0f);
}

TEST(ModelLoader, BadFilesAreErrorsNotCrashes) {
    const auto dir = testing::fresh_temp_dir("badmodels");
    EXPECT_NE(load_error(dir / "missing.ply").find("no such file"), std::string::npos);
    testing::write_text(dir / "empty.ply", "");
    EXPECT_NE(load_error(dir / "empty.ply").find("empty"), std::string::npos);
    testing::write_text(dir / "model.xyz", "1 2 3");
    EXPECT_NE(load_error(dir / "model.xyz").find("unsupported"), std::string::npos);
    std::filesystem::create_directories(dir / "folder.obj");
    EXPECT_FALSE(load_error(dir / "folder.obj").empty());

    // A binary PLY shorter than its header promises: caught before Assimp sees it.
    auto cut = binary_ply(3000, 1000);
    const std::size_t header = cut.size() - 3000 * 12 - 1000 * 13;
    write_bytes(dir / "short.ply", std::vector<unsigned char>(cut.begin(), cut.begin() + long(header) + 20000));
    EXPECT_NE(load_error(dir / "short.ply").find("truncated"), std::string::npos);
    // Cut inside the face lists: long enough for the header check, and Debian's Assimp
    // segfaults on it. The child process turns the crash into an error.
    cut.resize(header + 36000 + 5000);
    write_bytes(dir / "cut.ply", cut);
    EXPECT_NE(load_error(dir / "cut.ply").find("crashed"), std::string::npos) << load_error(dir / "cut.ply");

    // A garbled header line: Assimp loops forever on this one; the header check rejects it.
    testing::write_text(dir / "garbled.ply", replaced(kAsciiPly, "property float z", "pHroperty float"));
    EXPECT_NE(load_error(dir / "garbled.ply").find("garbled.ply:6"), std::string::npos) << load_error(dir / "garbled.ply");

    // An ASCII PLY whose face points past the vertices.
    testing::write_text(dir / "index.ply", replaced(kAsciiPly, "3 9 10 11", "3 9 10 99"));
    EXPECT_FALSE(load_error(dir / "index.ply").empty());

    testing::write_text(dir / "garbage.obj", "this is not\x01\x02 an obj file\nf 1 2 3\n");
    EXPECT_FALSE(load_error(dir / "garbage.obj").empty());
    testing::write_text(dir / "nofaces.obj", "v 0 0 0\nv 1 0 0\n");
    EXPECT_NE(load_error(dir / "nofaces.obj").find("no triangles"), std::string::npos);
    testing::write_text(dir / "broken.gltf", "{\"asset\":{\"version\":\"2.0\"},\"meshes\":[{");
    EXPECT_FALSE(load_error(dir / "broken.gltf").empty());
}

// Property: whatever bytes a model file holds, load_model returns a valid scene or throws.
TEST(ModelLoader, FuzzedFilesNeverCrash) {
    // Mutated copies of valid files. Some make Assimp assert, crash or loop forever: the
    // child process turns each into an error (the timeout bounds the loops).
    const auto dir = testing::fresh_temp_dir("fuzz");
    std::mt19937 rng(1234);
    const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\nf -1 -2 -3\n";
    const std::vector<std::pair<std::string, std::vector<unsigned char>>> seeds = {
        {".ply", binary_ply(60, 20)},
        {".ply", std::vector<unsigned char>(kAsciiPly, kAsciiPly + std::strlen(kAsciiPly))},
        {".obj", std::vector<unsigned char>(obj.begin(), obj.end())},
    };
    int loaded = 0, rejected = 0;
    for (int round = 0; round < 60; ++round) {
        const auto& [ext, original] = seeds[round % seeds.size()];
        auto bytes = original;
        const int edits = 1 + int(rng() % 8);
        for (int e = 0; e < edits; ++e) {
            const std::size_t at = rng() % bytes.size();
            switch (rng() % 3) {
                case 0: bytes[at] = static_cast<unsigned char>(rng()); break;
                case 1: bytes.resize(at + 1); break;                       // cut short
                case 2: bytes.insert(bytes.begin() + long(at), static_cast<unsigned char>(rng())); break;
            }
        }
        const auto path = dir / ("f" + std::to_string(round) + ext);
        write_bytes(path, bytes);
        try {
            const Scene scene = load_model(path, ModelLoadOptions{std::chrono::seconds(10)});
            EXPECT_NO_THROW(validate(scene));
            ++loaded;
        } catch (const ModelError&) {
            ++rejected;
        }
    }
    EXPECT_EQ(loaded + rejected, 60);
    EXPECT_GT(rejected, 0);
}

TEST(AsciiPly, ParsesDecimalsCorrectlyRounded) {
    const auto dir = testing::fresh_temp_dir("asciiply");
    // 0.1 is not a float; the reader must return the double nearest the text.
    testing::write_text(dir / "d.ply",
                        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float y\nproperty float x\n"
                        "property float z\nproperty uchar red\nelement face 1\n"
                        "property list uchar int vertex_indices\nend_header\n"
                        "0.1 0.2 0.3 255\n1 0 0 1\n0 1 0 2\n0 0 1 3\n4 0 1 2 3\n");
    const PlyMesh mesh = read_ascii_ply(dir / "d.ply");
    ASSERT_EQ(mesh.vertices.size(), 4u);
    EXPECT_EQ(mesh.vertices[0][0], 0.2);  // x is the second property
    EXPECT_EQ(mesh.vertices[0][1], 0.1);
    EXPECT_EQ(mesh.vertices[0][2], 0.3);
    ASSERT_EQ(mesh.triangles.size(), 2u);  // the quad is fanned: (0,1,2), (0,2,3)
    EXPECT_EQ(mesh.triangles[1], (std::array<std::uint32_t, 3>{0, 2, 3}));

    testing::write_text(dir / "cut.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                                         "property float y\nproperty float z\nend_header\n0 0 0\n");
    EXPECT_THROW(read_ascii_ply(dir / "cut.ply"), ModelError);
}

}  // namespace
}  // namespace glint
