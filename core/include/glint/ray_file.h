#pragma once
// The .rays and .hits files (little-endian):
//   .rays: magic "DCRAYS1\0", uint64 N, N records of 8 float32: ox oy oz dx dy dz tnear tfar
//   .hits: magic "DCHITS1\0", uint64 N, N records of uint32 prim (0xFFFFFFFF = miss) and
//          float32 t, u, v; a miss has t = +inf, u = v = 0.
// Readers throw FileError naming what is wrong (magic, count against size, truncation).
// Writers write a temporary file beside the target and rename it, so a failed write leaves
// nothing behind and never half-overwrites an existing file.

#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "glint/ray.h"

namespace glint {

class FileError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

inline constexpr std::size_t kRayRecordBytes = 32;
inline constexpr std::size_t kHitRecordBytes = 16;
inline constexpr std::size_t kFileHeaderBytes = 16;  // 8-byte magic + uint64 count

/// Ray ids are the records' indices.
std::vector<Ray> read_rays(const std::filesystem::path& path);
void write_rays(const std::filesystem::path& path, std::span<const Ray> rays);

std::vector<Hit> read_hits(const std::filesystem::path& path);
void write_hits(const std::filesystem::path& path, std::span<const Hit> hits);

/// The bytes write_hits writes.
std::vector<unsigned char> encode_hits(std::span<const Hit> hits);

/// SHA-256 of the .hits file of these hits (header and records) as 64 lowercase hex digits:
/// equal to `sha256sum` of the file that write_hits writes.
std::string hits_digest(std::span<const Hit> hits);

/// SHA-256 of any bytes, as lowercase hex.
std::string sha256_hex(std::span<const unsigned char> bytes);

}  // namespace glint
