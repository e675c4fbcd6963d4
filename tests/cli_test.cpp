// The glint executable as a user meets it: help, bad options, bad files, and answers that
// agree with the library and with sha256sum.

#include <gtest/gtest.h>

#include <limits>

#include "glint/ray_file.h"
#include "test_support.h"

namespace glint {
namespace {

using testing::run_glint;

class Cli : public ::testing::Test {
protected:
    void SetUp() override { dir_ = testing::fresh_temp_dir("cli"); }
    std::string path(const std::string& name) const { return testing::shell_quoted(dir_ / name); }
    std::filesystem::path dir_;
};

TEST_F(Cli, HelpListsTheCommands) {
    const auto r = run_glint("--help");
    EXPECT_EQ(r.status, 0);
    for (const char* word : {"trace", "rays", "hash"}) EXPECT_NE(r.output.find(word), std::string::npos);
    for (const char* cmd : {"trace", "rays", "hash"}) {
        EXPECT_EQ(run_glint(std::string(cmd) + " --help").status, 0) << cmd;
    }
    EXPECT_NE(run_glint("trace --help").output.find("--threads"), std::string::npos);
}

TEST_F(Cli, BadOptionsExitWithStatus2) {
    EXPECT_EQ(run_glint("").status, 2);
    EXPECT_EQ(run_glint("frobnicate").status, 2);
    EXPECT_EQ(run_glint("trace --scene default --rays a --out b --bogus").status, 2);
    EXPECT_EQ(run_glint("trace --scene default --rays a --out b --threads -1").status, 2);
    EXPECT_EQ(run_glint("trace --scene default --rays a --out b --threads many").status, 2);
    EXPECT_EQ(run_glint("trace --scene default --out b").status, 2);  // --rays is required
    EXPECT_EQ(run_glint("rays --scene default --kind sideways --out " + path("r.rays")).status, 2);
    EXPECT_EQ(run_glint("rays --scene default --size 10 --out " + path("r.rays")).status, 2);
    EXPECT_EQ(run_glint("rays --scene default --size 0 10 --out " + path("r.rays")).status, 2);
    EXPECT_FALSE(std::filesystem::exists(dir_ / "r.rays"));
}

TEST_F(Cli, TraceAgreesWithOracleHashAndSha256) {
    ASSERT_EQ(run_glint("rays --scene default --kind reflect --size 160 90 --out " + path("r.rays")).status, 0);
    const auto dacrt = run_glint("trace --scene default --rays " + path("r.rays") + " --out " +
                                 path("a.hits") + " --json");
    ASSERT_EQ(dacrt.status, 0) << dacrt.output;
    const auto oracle = run_glint("trace --scene default --tracer oracle --threads 1 --rays " +
                                  path("r.rays") + " --out " + path("b.hits") + " --json");
    ASSERT_EQ(oracle.status, 0) << oracle.output;
    for (const char* key : {"\"rays\":", "\"hits\":", "\"triangles\":", "\"threads\":",
                            "\"trace_seconds\":", "\"mrays_per_s\":", "\"hash\":"}) {
        EXPECT_NE(dacrt.output.find(key), std::string::npos) << key;
    }
    EXPECT_NE(oracle.output.find("\"threads\":1,"), std::string::npos) << oracle.output;

    const auto hits = read_hits(dir_ / "a.hits");
    EXPECT_EQ(hits, read_hits(dir_ / "b.hits"));
    const std::string digest = hits_digest(hits);
    EXPECT_NE(dacrt.output.find("\"hash\":\"" + digest + "\""), std::string::npos);
    const auto hash = run_glint("hash " + path("a.hits"));
    EXPECT_EQ(hash.status, 0);
    EXPECT_EQ(hash.output, digest + "\n");
    const auto sha = testing::run_glint("hash " + path("a.hits") + " >/dev/null; sha256sum " + path("a.hits"));
    EXPECT_EQ(sha.output.substr(0, 64), digest);
}

TEST_F(Cli, EveryIsaGivesTheSameHits) {
    ASSERT_EQ(run_glint("rays --scene default --kind reflect --size 96 54 --out " + path("r.rays")).status, 0);
    std::string first;
    for (const char* isa : {"scalar", "sse4", "avx2", "avx512", "auto"}) {
        const auto r = run_glint("trace --scene default --rays " + path("r.rays") + " --out " +
                                 path("h.hits") + " --isa " + isa);
        if (r.status == 1 && r.output.find("does not support") != std::string::npos) continue;
        ASSERT_EQ(r.status, 0) << isa << ": " << r.output;
        const std::string digest = hits_digest(read_hits(dir_ / "h.hits"));
        if (first.empty()) first = digest;
        EXPECT_EQ(digest, first) << isa;
    }
    EXPECT_EQ(run_glint("trace --scene default --rays " + path("r.rays") + " --out " + path("h.hits") +
                        " --isa neon").status, 2);
}

TEST_F(Cli, EverySplitGivesTheOraclesHits) {
    ASSERT_EQ(run_glint("rays --scene default --kind reflect --size 96 54 --out " + path("r.rays")).status, 0);
    ASSERT_EQ(run_glint("trace --scene default --tracer oracle --rays " + path("r.rays") +
                        " --out " + path("o.hits")).status, 0);
    const auto expected = read_hits(dir_ / "o.hits");
    for (const char* split : {"midpoint", "sah", "median"}) {
        const auto r = run_glint("trace --scene default --rays " + path("r.rays") + " --out " +
                                 path("h.hits") + " --split " + split);
        ASSERT_EQ(r.status, 0) << split << ": " << r.output;
        EXPECT_EQ(read_hits(dir_ / "h.hits"), expected) << split;
    }
    const auto bad = run_glint("trace --scene default --rays " + path("r.rays") + " --out " +
                               path("h.hits") + " --split kd");
    EXPECT_EQ(bad.status, 2);
    EXPECT_NE(bad.output.find("--split"), std::string::npos) << bad.output;
}

TEST_F(Cli, NanRaysMissAndTheRestAreTraced) {
    auto rays = testing::random_rays(50, 4, 3.0f);
    rays[3].origin.x = std::numeric_limits<float>::quiet_NaN();
    rays[4].direction = {0, 0, 0};
    rays[5].tnear = 5;
    rays[5].tfar = 1;
    for (Ray& r : rays) r.origin.y += 2.5f;
    write_rays(dir_ / "nan.rays", rays);
    const auto r = run_glint("trace --scene default --rays " + path("nan.rays") + " --out " + path("h.hits"));
    ASSERT_EQ(r.status, 0) << r.output;
    const auto hits = read_hits(dir_ / "h.hits");
    ASSERT_EQ(hits.size(), rays.size());
    for (int i : {3, 4, 5}) EXPECT_EQ(hits[i], Hit{}) << i;
    EXPECT_TRUE(hits[0].is_hit());  // inside the closed room
}

TEST_F(Cli, BadInputIsAClearErrorAndWritesNothing) {
    write_rays(dir_ / "ok.rays", testing::random_rays(10, 1));
    struct Case {
        std::string what, args, message;
    };
    testing::write_text(dir_ / "empty.ply", "");
    testing::write_text(dir_ / "corrupt.ply", "ply\nformat ascii 1.0\nelement vertex 3\nbanana\n");
    testing::write_text(dir_ / "novertices.obj", "# nothing here\n");
    testing::write_text(dir_ / "corrupt.rays", "DCRAYS1");
    write_rays(dir_ / "zero.rays", {});
    const std::string out = " --out " + path("out.hits");
    const std::vector<Case> cases = {
        {"missing model", "--scene " + path("nope.obj") + " --rays " + path("ok.rays"), "no such file"},
        {"empty model", "--scene " + path("empty.ply") + " --rays " + path("ok.rays"), "empty"},
        {"corrupt model", "--scene " + path("corrupt.ply") + " --rays " + path("ok.rays"), "corrupt.ply"},
        {"empty scene", "--scene " + path("novertices.obj") + " --rays " + path("ok.rays"), "novertices.obj"},
        {"missing rays", "--scene default --rays " + path("none.rays"), "no such file"},
        {"corrupt rays", "--scene default --rays " + path("corrupt.rays"), "truncated"},
        {"zero rays", "--scene default --rays " + path("zero.rays"), "no rays"},
        {"unwritable output", "--scene default --rays " + path("ok.rays") + " --out /proc/nope/x.hits", "cannot"},
    };
    for (const Case& c : cases) {
        const auto r = run_glint("trace " + c.args + (c.what == "unwritable output" ? "" : out));
        EXPECT_EQ(r.status, 1) << c.what << ": " << r.output;
        EXPECT_NE(r.output.find("glint: error:"), std::string::npos) << c.what << ": " << r.output;
        EXPECT_NE(r.output.find(c.message), std::string::npos) << c.what << ": " << r.output;
        EXPECT_FALSE(std::filesystem::exists(dir_ / "out.hits")) << c.what;
    }
    EXPECT_EQ(run_glint("hash " + path("corrupt.rays")).status, 1);
}

}  // namespace
}  // namespace glint
