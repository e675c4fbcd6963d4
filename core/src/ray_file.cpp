#include "glint/ray_file.h"

#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <system_error>

#include <openssl/evp.h>

namespace glint {

static_assert(std::endian::native == std::endian::little,
              "the file formats are little-endian and are read by memcpy");

namespace {

constexpr char kRaysMagic[8] = {'D', 'C', 'R', 'A', 'Y', 'S', '1', '\0'};
constexpr char kHitsMagic[8] = {'D', 'C', 'H', 'I', 'T', 'S', '1', '\0'};

std::vector<unsigned char> read_all(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw FileError(path.string() + ": no such file");
    if (std::filesystem::is_directory(path, ec)) {
        throw FileError(path.string() + ": is a directory, not a file");
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) throw FileError(path.string() + ": cannot open for reading");
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
    if (in.bad()) throw FileError(path.string() + ": read error");
    return bytes;
}

// Checks the header and size; returns the record count.
std::uint64_t check_header(const std::filesystem::path& path,
                           const std::vector<unsigned char>& bytes, const char (&magic)[8],
                           std::size_t record_bytes, const char* kind) {
    const std::string name = path.string();
    if (bytes.size() < kFileHeaderBytes) {
        throw FileError(name + ": truncated: " + std::to_string(bytes.size()) +
                        " bytes is shorter than the 16-byte header of a " + kind + " file");
    }
    if (std::memcmp(bytes.data(), magic, sizeof magic) != 0) {
        throw FileError(name + ": wrong magic: not a " + kind + " file (expected \"" +
                        std::string(magic, 7) + "\")");
    }
    std::uint64_t count = 0;
    std::memcpy(&count, bytes.data() + 8, sizeof count);
    const std::uint64_t payload = bytes.size() - kFileHeaderBytes;
    if (count > payload / record_bytes) {
        throw FileError(name + ": truncated: the header says " + std::to_string(count) +
                        " records but the file holds " + std::to_string(payload / record_bytes));
    }
    if (payload != count * record_bytes) {
        throw FileError(name + ": the count " + std::to_string(count) +
                        " does not match the file size (" + std::to_string(payload) +
                        " bytes of records; expected " + std::to_string(count * record_bytes) +
                        ")");
    }
    return count;
}

void write_atomically(const std::filesystem::path& path, std::span<const unsigned char> bytes) {
    std::filesystem::path tmp = path;
    tmp += ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw FileError(path.string() + ": cannot open for writing");
        out.write(reinterpret_cast<const char*>(bytes.data()),
                  static_cast<std::streamsize>(bytes.size()));
        out.flush();
        if (!out) {
            out.close();
            std::error_code ignored;
            std::filesystem::remove(tmp, ignored);
            throw FileError(path.string() + ": write failed (disk full?)");
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::error_code ignored;
        std::filesystem::remove(tmp, ignored);
        throw FileError(path.string() + ": cannot replace: " + ec.message());
    }
}

std::vector<unsigned char> header(const char (&magic)[8], std::uint64_t count,
                                  std::size_t record_bytes) {
    std::vector<unsigned char> bytes(kFileHeaderBytes + count * record_bytes);
    std::memcpy(bytes.data(), magic, sizeof magic);
    std::memcpy(bytes.data() + 8, &count, sizeof count);
    return bytes;
}

}  // namespace

std::vector<Ray> read_rays(const std::filesystem::path& path) {
    const std::vector<unsigned char> bytes = read_all(path);
    const std::uint64_t count = check_header(path, bytes, kRaysMagic, kRayRecordBytes, ".rays");
    std::vector<Ray> rays(count);
    for (std::uint64_t i = 0; i < count; ++i) {
        float f[8];
        std::memcpy(f, bytes.data() + kFileHeaderBytes + i * kRayRecordBytes, sizeof f);
        rays[i] = Ray{{f[0], f[1], f[2]}, {f[3], f[4], f[5]}, f[6], f[7],
                      static_cast<std::uint32_t>(i)};
    }
    return rays;
}

void write_rays(const std::filesystem::path& path, std::span<const Ray> rays) {
    std::vector<unsigned char> bytes = header(kRaysMagic, rays.size(), kRayRecordBytes);
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const Ray& r = rays[i];
        const float f[8] = {r.origin.x,    r.origin.y,    r.origin.z, r.direction.x,
                            r.direction.y, r.direction.z, r.tnear,    r.tfar};
        static_assert(sizeof f == kRayRecordBytes);
        std::memcpy(bytes.data() + kFileHeaderBytes + i * kRayRecordBytes, f, sizeof f);
    }
    write_atomically(path, bytes);
}

std::vector<Hit> read_hits(const std::filesystem::path& path) {
    const std::vector<unsigned char> bytes = read_all(path);
    const std::uint64_t count = check_header(path, bytes, kHitsMagic, kHitRecordBytes, ".hits");
    std::vector<Hit> hits(count);
    if (count > 0) std::memcpy(hits.data(), bytes.data() + kFileHeaderBytes, count * kHitRecordBytes);
    return hits;
}

std::vector<unsigned char> encode_hits(std::span<const Hit> hits) {
    std::vector<unsigned char> bytes = header(kHitsMagic, hits.size(), kHitRecordBytes);
    static_assert(sizeof(Hit) == kHitRecordBytes);
    if (!hits.empty()) {
        std::memcpy(bytes.data() + kFileHeaderBytes, hits.data(), hits.size() * kHitRecordBytes);
    }
    return bytes;
}

void write_hits(const std::filesystem::path& path, std::span<const Hit> hits) {
    write_atomically(path, encode_hits(hits));
}

std::string sha256_hex(std::span<const unsigned char> bytes) {
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int length = 0;
    if (EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr) != 1) {
        throw std::runtime_error("SHA-256 failed");
    }
    static constexpr char kHex[] = "0123456789abcdef";
    std::string hex;
    for (unsigned int i = 0; i < length; ++i) {
        hex += kHex[digest[i] >> 4];
        hex += kHex[digest[i] & 15];
    }
    return hex;
}

std::string hits_digest(std::span<const Hit> hits) { return sha256_hex(encode_hits(hits)); }

}  // namespace glint
