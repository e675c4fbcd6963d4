#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>

#include "glint/ray_file.h"
#include "test_support.h"

namespace glint {
namespace {

std::vector<unsigned char> file_bytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

void write_bytes(const std::filesystem::path& path, const std::vector<unsigned char>& bytes) {
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const FileError& e) {
        return e.what();
    }
    return "";
}

TEST(RayFile, RoundTripsBitExactly) {
    const auto dir = testing::fresh_temp_dir("rayfile");
    auto rays = testing::random_rays(1000, 3);
    rays[5].tfar = kInfinity;
    rays[6].origin.x = std::numeric_limits<float>::quiet_NaN();  // stored as is, traced as a miss
    write_rays(dir / "a.rays", rays);
    const auto back = read_rays(dir / "a.rays");
    ASSERT_EQ(back.size(), rays.size());
    EXPECT_EQ(std::filesystem::file_size(dir / "a.rays"), 16 + 32 * rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) {
        EXPECT_EQ(std::memcmp(&back[i], &rays[i], 32), 0) << i;  // origin..tfar
        EXPECT_EQ(back[i].id, i);
    }
}

TEST(RayFile, LayoutIsLittleEndianRecords) {
    const auto dir = testing::fresh_temp_dir("raylayout");
    Ray r;
    r.origin = {1, 2, 3};
    r.direction = {4, 5, 6};
    r.tnear = 7;
    r.tfar = 8;
    write_rays(dir / "one.rays", std::span(&r, 1));
    const auto bytes = file_bytes(dir / "one.rays");
    ASSERT_EQ(bytes.size(), 48u);
    EXPECT_EQ(std::memcmp(bytes.data(), "DCRAYS1\0", 8), 0);
    std::uint64_t n = 0;
    std::memcpy(&n, bytes.data() + 8, 8);
    EXPECT_EQ(n, 1u);
    float f[8];
    std::memcpy(f, bytes.data() + 16, 32);
    for (int i = 0; i < 8; ++i) EXPECT_EQ(f[i], float(i + 1));
}

TEST(HitFile, RoundTripAndDigestIsSha256OfTheFile) {
    const auto dir = testing::fresh_temp_dir("hitfile");
    std::vector<Hit> hits = {Hit{}, Hit{7, 1.5f, 0.25f, 0.5f}, Hit{0, 0.0f, 1.0f, 0.0f}};
    write_hits(dir / "h.hits", hits);
    EXPECT_EQ(read_hits(dir / "h.hits"), hits);
    const auto bytes = file_bytes(dir / "h.hits");
    EXPECT_EQ(bytes.size(), 16u + 16u * hits.size());
    EXPECT_EQ(hits_digest(hits), sha256_hex(bytes));
    // A one-bit change in any record changes the digest.
    hits[1].u = std::nextafter(hits[1].u, 1.0f);
    EXPECT_NE(hits_digest(hits), sha256_hex(bytes));
}

TEST(HitFile, Sha256KnownAnswer) {
    // FIPS 180-2 test vector "abc".
    const unsigned char abc[] = {'a', 'b', 'c'};
    EXPECT_EQ(sha256_hex(abc), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(RayFile, RejectsBadFilesSayingWhy) {
    const auto dir = testing::fresh_temp_dir("raybad");
    const auto rays = testing::random_rays(10, 1);
    write_rays(dir / "good.rays", rays);
    const auto good = file_bytes(dir / "good.rays");

    EXPECT_NE(error_of([&] { read_rays(dir / "missing.rays"); }).find("no such file"), std::string::npos);

    auto wrong_magic = good;
    wrong_magic[0] = 'X';
    write_bytes(dir / "magic.rays", wrong_magic);
    EXPECT_NE(error_of([&] { read_rays(dir / "magic.rays"); }).find("wrong magic"), std::string::npos);

    write_hits(dir / "hits.rays", std::vector<Hit>(2));  // a .hits file given as rays
    EXPECT_NE(error_of([&] { read_rays(dir / "hits.rays"); }).find("wrong magic"), std::string::npos);

    auto truncated = good;
    truncated.resize(good.size() - 7);
    write_bytes(dir / "trunc.rays", truncated);
    EXPECT_NE(error_of([&] { read_rays(dir / "trunc.rays"); }).find("truncated"), std::string::npos);

    write_bytes(dir / "short.rays", {'D', 'C', 'R'});
    EXPECT_NE(error_of([&] { read_rays(dir / "short.rays"); }).find("truncated"), std::string::npos);

    auto longer = good;
    longer.resize(good.size() + 32);
    write_bytes(dir / "long.rays", longer);
    EXPECT_NE(error_of([&] { read_rays(dir / "long.rays"); }).find("does not match"), std::string::npos);

    auto huge_count = good;
    const std::uint64_t n = ~std::uint64_t{0} / 2;
    std::memcpy(huge_count.data() + 8, &n, 8);
    write_bytes(dir / "huge.rays", huge_count);
    EXPECT_NE(error_of([&] { read_rays(dir / "huge.rays"); }).find("truncated"), std::string::npos);

    auto bad_hits = file_bytes(dir / "hits.rays");
    bad_hits.pop_back();
    write_bytes(dir / "bad.hits", bad_hits);
    EXPECT_FALSE(error_of([&] { read_hits(dir / "bad.hits"); }).empty());
}

TEST(RayFile, FailedWriteLeavesNothingBehind) {
    const auto dir = testing::fresh_temp_dir("raywrite");
    EXPECT_THROW(write_rays(dir / "no" / "such" / "dir.rays", testing::random_rays(3, 1)), FileError);
    EXPECT_TRUE(std::filesystem::is_empty(dir));
    // Writing over an existing file replaces it whole.
    write_hits(dir / "h.hits", std::vector<Hit>(3));
    write_hits(dir / "h.hits", std::vector<Hit>(1));
    EXPECT_EQ(read_hits(dir / "h.hits").size(), 1u);
}

}  // namespace
}  // namespace glint
