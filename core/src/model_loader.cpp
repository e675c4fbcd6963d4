#include "glint/model_loader.h"

#include <poll.h>
#include <sys/resource.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "glint/ascii_ply.h"
#include "model_stream.h"
#include "text_numbers.h"

namespace glint {

namespace {

Eigen::Matrix4f to_eigen(const aiMatrix4x4& m) {
    Eigen::Matrix4f e;
    e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2,
        m.d3, m.d4;
    return e;
}

Material convert_material(const aiMaterial& in) {
    Material m;
    aiString name;
    if (in.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) m.name = name.C_Str();
    aiColor3D color;
    if (in.Get(AI_MATKEY_COLOR_DIFFUSE, color) == AI_SUCCESS) m.base_color = {color.r, color.g, color.b};
    float value = 0;
    if (in.Get(AI_MATKEY_REFLECTIVITY, value) == AI_SUCCESS) m.reflectivity = value;
    if (in.Get(AI_MATKEY_METALLIC_FACTOR, value) == AI_SUCCESS) m.reflectivity = value;
    m.reflectivity = std::clamp(std::isfinite(m.reflectivity) ? m.reflectivity : 0.0f, 0.0f, 1.0f);
    aiString texture;
    if (in.GetTexture(aiTextureType_DIFFUSE, 0, &texture) == AI_SUCCESS) {
        m.texture_path = texture.C_Str();
    }
    return m;
}

// The mesh, its numbers as the file writes them (`fix`, text_numbers.h).
Mesh convert_mesh(const aiMesh& in, const NumberFix& fix) {
    Mesh m;
    m.name = in.mName.C_Str();
    m.positions.resize(in.mNumVertices);
    m.texcoords.resize(in.mNumVertices);
    const auto fixed = [&](const aiVector3D& v) { return Vec3{fix(v.x), fix(v.y), fix(v.z)}; };
    for (unsigned i = 0; i < in.mNumVertices; ++i) {
        m.positions[i] = fixed(in.mVertices[i]);
        if (in.mTextureCoords[0]) {
            m.texcoords[i] = {fix(in.mTextureCoords[0][i].x), fix(in.mTextureCoords[0][i].y)};
        }
    }
    if (in.mNormals) {
        m.normals.resize(in.mNumVertices);
        for (unsigned i = 0; i < in.mNumVertices; ++i) {
            m.normals[i] = normalize(fixed(in.mNormals[i]));
        }
    }
    m.faces.reserve(in.mNumFaces);
    for (unsigned f = 0; f < in.mNumFaces; ++f) {
        const aiFace& face = in.mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines (polygons were triangulated)
        m.faces.push_back({face.mIndices[0], face.mIndices[1], face.mIndices[2]});
    }
    return m;
}

void collect_instances(const aiScene& in, const aiNode& node, const Eigen::Matrix4f& parent,
                       Scene& out) {
    const Eigen::Matrix4f world = parent * to_eigen(node.mTransformation);
    for (unsigned i = 0; i < node.mNumMeshes; ++i) {
        const unsigned mesh = node.mMeshes[i];
        if (mesh >= in.mNumMeshes) continue;
        out.instances.push_back({mesh, in.mMeshes[mesh]->mMaterialIndex, world});
    }
    for (unsigned i = 0; i < node.mNumChildren; ++i) {
        collect_instances(in, *node.mChildren[i], world, out);
    }
}

std::string lowercase_extension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

// Runs in the child: everything Assimp touches stays in this process.
Scene import_with_assimp(const std::filesystem::path& path) {
    Assimp::Importer importer;
    // Triangulate only: it fans polygons in place. SortByPType, FindDegenerates,
    // JoinIdenticalVertices and friends would reorder or drop faces and shift the ids.
    const aiScene* in = importer.ReadFile(path.string(), aiProcess_Triangulate);
    if (!in) throw ModelError(importer.GetErrorString());
    if ((in->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !in->mRootNode) {
        throw ModelError("the file holds no complete scene");
    }
    const NumberFix fix = NumberFix::for_file(path, lowercase_extension(path));
    Scene scene;
    for (unsigned i = 0; i < in->mNumMeshes; ++i) {
        scene.meshes.push_back(convert_mesh(*in->mMeshes[i], fix));
    }
    for (unsigned i = 0; i < in->mNumMaterials; ++i) {
        scene.materials.push_back(convert_material(*in->mMaterials[i]));
    }
    collect_instances(*in, *in->mRootNode, Eigen::Matrix4f::Identity(), scene);
    return scene;
}

bool write_fully(int fd, const std::vector<unsigned char>& bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        done += static_cast<std::size_t>(n);
    }
    return true;
}

// A corrupt count in a file can make Assimp try to allocate without end. The child's address
// space is capped well above what a real file of this size needs (Assimp's meshes take
// tens of bytes per byte of binary input), so such a file fails fast with bad_alloc instead
// of exhausting the machine. AddressSanitizer reserves terabytes of address space up front,
// so the cap is left off in sanitizer builds.
void limit_child_memory(std::uintmax_t file_bytes) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
    (void)file_bytes;
#else
    constexpr std::uintmax_t kFloor = std::uintmax_t{2} << 30;  // 2 GiB
    const std::uintmax_t cap = std::max(kFloor, kFloor + 200 * file_bytes);
    const rlimit limit{cap, cap};
    ::setrlimit(RLIMIT_AS, &limit);
#endif
}

[[noreturn]] void run_child(int fd, const std::filesystem::path& path) {
    int status = 0;
    std::error_code ec;
    limit_child_memory(std::filesystem::file_size(path, ec));
    try {
        std::vector<unsigned char> bytes = encode_model_stream(import_with_assimp(path));
        status = write_fully(fd, bytes) ? 0 : 4;
    } catch (const std::exception& e) {
        const std::string message = e.what();
        write_fully(fd, std::vector<unsigned char>(message.begin(), message.end()));
        status = 3;
    } catch (...) {
        status = 5;
    }
    ::close(fd);
    ::_exit(status);  // no atexit handlers or static destructors of the parent's state
}

std::string describe_signal(int sig) {
    const char* name = ::sigabbrev_np(sig);
    return "signal " + std::to_string(sig) + (name ? std::string(" (SIG") + name + ")" : "");
}

}  // namespace

bool is_supported_model_extension(const std::filesystem::path& path) {
    const std::string ext = lowercase_extension(path);
    for (const char* ok : {".ply", ".obj", ".gltf", ".glb", ".stl", ".off"}) {
        if (ext == ok) return true;
    }
    return false;
}

Scene load_model(const std::filesystem::path& path, const ModelLoadOptions& options) {
    const std::string name = path.string();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw ModelError(name + ": no such file");
    if (!std::filesystem::is_regular_file(path, ec)) throw ModelError(name + ": not a regular file");
    if (!is_supported_model_extension(path)) {
        throw ModelError(name + ": unsupported model format '" + path.extension().string() +
                         "' (supported: .ply .obj .gltf .glb .stl .off)");
    }
    const std::uintmax_t file_bytes = std::filesystem::file_size(path, ec);
    if (file_bytes == 0) throw ModelError(name + ": the file is empty");
    if (lowercase_extension(path) == ".ply") check_ply_header(path);
    const std::chrono::seconds timeout =
        options.timeout.count() > 0
            ? options.timeout
            : std::chrono::seconds(30 + 3 * static_cast<long long>(file_bytes >> 20));

    int fds[2];
    if (::pipe(fds) != 0) throw ModelError(name + ": pipe failed: " + std::strerror(errno));
    const pid_t child = ::fork();
    if (child < 0) {
        ::close(fds[0]);
        ::close(fds[1]);
        throw ModelError(name + ": fork failed: " + std::strerror(errno));
    }
    if (child == 0) {
        ::close(fds[0]);
        run_child(fds[1], path);
    }
    ::close(fds[1]);

    // Read until the child closes its end, or until the deadline.
    std::vector<unsigned char> bytes;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    bool timed_out = false;
    unsigned char buffer[1 << 16];
    for (;;) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
            deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0) {
            timed_out = true;
            break;
        }
        pollfd pfd{fds[0], POLLIN, 0};
        const int ready = ::poll(&pfd, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
        if (ready < 0 && errno == EINTR) continue;
        if (ready <= 0) continue;
        const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        bytes.insert(bytes.end(), buffer, buffer + n);
    }
    ::close(fds[0]);
    if (timed_out) ::kill(child, SIGKILL);
    int status = 0;
    while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }

    if (timed_out) {
        throw ModelError(name + ": the importer did not finish within " +
                         std::to_string(timeout.count()) + " s");
    }
    if (WIFSIGNALED(status)) {
        throw ModelError(name + ": the importer crashed on this file (" +
                         describe_signal(WTERMSIG(status)) + "); the file is probably corrupt");
    }
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (code == 3) {
        throw ModelError(name + ": cannot import: " + std::string(bytes.begin(), bytes.end()));
    }
    if (code != 0) {
        // Under AddressSanitizer a crash is reported and exits with a status, not a signal.
        throw ModelError(name + ": the importer crashed or failed on this file (exit status " +
                         std::to_string(code) + "); the file is probably corrupt");
    }

    Scene scene;
    try {
        scene = decode_model_stream(bytes);
    } catch (const std::exception& e) {
        throw ModelError(name + ": " + e.what());
    }
    scene.name = path.filename().string();
    try {
        for (Mesh& mesh : scene.meshes) {
            // Missing, zero or non-finite normals in the file: compute smooth ones instead.
            const bool usable =
                mesh.normals.size() == mesh.positions.size() &&
                std::all_of(mesh.normals.begin(), mesh.normals.end(), [](Vec3 n) {
                    return is_finite(n) && (n.x != 0 || n.y != 0 || n.z != 0);
                });
            if (!usable) compute_smooth_normals(mesh);
        }
        validate(scene);
    } catch (const std::invalid_argument& e) {
        throw ModelError(name + ": " + e.what());
    }
    return scene;
}

}  // namespace glint
