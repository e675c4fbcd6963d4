#include "model_stream.h"

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace glint {

namespace {

constexpr std::uint32_t kStreamMagic = 0x474C4D31;  // "GLM1"

class Writer {
public:
    template <typename T>
    void put(const T& value) {
        static_assert(std::is_trivially_copyable_v<T>);
        const auto* p = reinterpret_cast<const unsigned char*>(&value);
        bytes_.insert(bytes_.end(), p, p + sizeof(T));
    }
    template <typename T>
    void put_array(const std::vector<T>& values) {
        put<std::uint64_t>(values.size());
        if (values.empty()) return;
        const auto* p = reinterpret_cast<const unsigned char*>(values.data());
        bytes_.insert(bytes_.end(), p, p + values.size() * sizeof(T));
    }
    void put_string(const std::string& s) {
        put<std::uint64_t>(s.size());
        bytes_.insert(bytes_.end(), s.begin(), s.end());
    }
    std::vector<unsigned char> take() { return std::move(bytes_); }

private:
    std::vector<unsigned char> bytes_;
};

class Reader {
public:
    explicit Reader(const std::vector<unsigned char>& bytes) : bytes_(bytes) {}

    template <typename T>
    T get() {
        T value;
        need(sizeof(T));
        std::memcpy(&value, bytes_.data() + at_, sizeof(T));
        at_ += sizeof(T);
        return value;
    }
    template <typename T>
    std::vector<T> get_array() {
        const auto count = get<std::uint64_t>();
        if (count > (bytes_.size() - at_) / sizeof(T)) fail();
        std::vector<T> values(count);
        if (count > 0) std::memcpy(values.data(), bytes_.data() + at_, count * sizeof(T));
        at_ += count * sizeof(T);
        return values;
    }
    std::string get_string() {
        const auto count = get<std::uint64_t>();
        need(count);
        std::string s(reinterpret_cast<const char*>(bytes_.data() + at_), count);
        at_ += count;
        return s;
    }
    bool done() const { return at_ == bytes_.size(); }

private:
    void need(std::uint64_t n) const {
        if (n > bytes_.size() - at_) fail();
    }
    [[noreturn]] static void fail() { throw std::runtime_error("the importer's output is truncated"); }

    const std::vector<unsigned char>& bytes_;
    std::size_t at_ = 0;
};

}  // namespace

std::vector<unsigned char> encode_model_stream(const Scene& scene) {
    Writer w;
    w.put(kStreamMagic);
    w.put<std::uint64_t>(scene.meshes.size());
    for (const Mesh& m : scene.meshes) {
        w.put_string(m.name);
        w.put_array(m.positions);
        w.put_array(m.normals);
        w.put_array(m.texcoords);
        w.put_array(m.faces);
    }
    w.put<std::uint64_t>(scene.materials.size());
    for (const Material& m : scene.materials) {
        w.put_string(m.name);
        w.put(m.base_color);
        w.put_string(m.texture_path);
        w.put(m.reflectivity);
    }
    w.put<std::uint64_t>(scene.instances.size());
    for (const Instance& inst : scene.instances) {
        w.put(inst.mesh);
        w.put(inst.material);
        for (int i = 0; i < 16; ++i) w.put(inst.transform.data()[i]);
    }
    return w.take();
}

Scene decode_model_stream(const std::vector<unsigned char>& bytes) {
    Reader r(bytes);
    if (r.get<std::uint32_t>() != kStreamMagic) throw std::runtime_error("garbled importer output");
    Scene scene;
    const auto meshes = r.get<std::uint64_t>();
    for (std::uint64_t i = 0; i < meshes; ++i) {
        Mesh m;
        m.name = r.get_string();
        m.positions = r.get_array<Vec3>();
        m.normals = r.get_array<Vec3>();
        m.texcoords = r.get_array<Vec2>();
        m.faces = r.get_array<std::array<std::uint32_t, 3>>();
        scene.meshes.push_back(std::move(m));
    }
    const auto materials = r.get<std::uint64_t>();
    for (std::uint64_t i = 0; i < materials; ++i) {
        Material m;
        m.name = r.get_string();
        m.base_color = r.get<Vec3>();
        m.texture_path = r.get_string();
        m.reflectivity = r.get<float>();
        scene.materials.push_back(std::move(m));
    }
    const auto instances = r.get<std::uint64_t>();
    for (std::uint64_t i = 0; i < instances; ++i) {
        Instance inst;
        inst.mesh = r.get<std::uint32_t>();
        inst.material = r.get<std::uint32_t>();
        for (int k = 0; k < 16; ++k) inst.transform.data()[k] = r.get<float>();
        scene.instances.push_back(inst);
    }
    if (!r.done()) throw std::runtime_error("garbled importer output (trailing bytes)");
    return scene;
}

}  // namespace glint
