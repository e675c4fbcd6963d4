#include "text_numbers.h"

#include <assimp/fast_atof.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>

namespace glint {

namespace {

// What fast_atoreal_move throws where Assimp would refuse a number (Assimp's own
// DeadlyImportError is not exported by Debian's library).
struct AssimpRefuses {
    template <typename... Parts>
    explicit AssimpRefuses(Parts&&...) {}
};

// What Assimp reads for a token as a Real, or false where it refuses the token.
template <typename Real>
bool assimp_reads(const char* token, Real& value) {
    try {
        Assimp::fast_atoreal_move<Real, AssimpRefuses>(token, value);
        return true;
    } catch (const AssimpRefuses&) {
        return false;
    }
}

bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

// Where the numbers of a PLY file begin: after its header, if its format is ascii; nullptr
// for a binary PLY or one without an end to its header (check_ply_header refuses those).
const char* ascii_ply_body(std::string_view text) {
    const std::size_t end = text.find("end_header");
    if (end == std::string_view::npos) return nullptr;
    if (text.substr(0, end).find("format ascii") == std::string_view::npos) return nullptr;
    const std::size_t line_end = text.find('\n', end);
    return line_end == std::string_view::npos ? text.data() + text.size()
                                              : text.data() + line_end + 1;
}

// Assimp's own test (STLImporter): a file of 84 + 50 n bytes, n the count at byte 80, is
// binary whatever its first bytes say; otherwise one that starts with "solid" is ASCII.
bool is_ascii_stl(std::string_view text) {
    if (text.size() >= 84) {
        std::uint32_t count = 0;
        for (int i = 3; i >= 0; --i) {
            count = count << 8 | static_cast<unsigned char>(text[80 + static_cast<std::size_t>(i)]);
        }
        if (84 + 50 * std::uint64_t{count} == text.size()) return false;
    }
    const std::size_t first = text.find_first_not_of(" \t\r\n");
    return first != std::string_view::npos && text.substr(first, 5) == "solid";
}

// One number token: its nearest float, and what Assimp reads for it, as a float and as a
// double rounded to float (bit patterns).
struct TokenReads {
    std::uint32_t nearest;
    std::array<std::uint32_t, 2> assimp;
};

// Calls `each` for every token of [begin, end) that is a whole finite number; *end must be
// a NUL or white space, where Assimp's parser stops.
template <typename Each>
void for_each_number(const char* begin, const char* end, Each&& each) {
    for (const char* p = begin; p < end;) {
        while (p < end && is_space(*p)) ++p;
        const char* token = p;
        while (p < end && !is_space(*p)) ++p;
        if (token == p) break;
        // Face indices and counts: integers of up to seven digits are exact in a float, and
        // every parser reads them alike.
        const char* digit = token + (*token == '-' ? 1 : 0);
        if (p - digit >= 1 && p - digit <= 7 &&
            std::all_of(digit, p, [](char c) { return c >= '0' && c <= '9'; })) {
            float value = 0;
            std::from_chars(token, p, value);
            const std::uint32_t bits = std::bit_cast<std::uint32_t>(value);
            each(TokenReads{bits, {bits, bits}});
            continue;
        }
        const char first = *token;
        if (!(std::isdigit(static_cast<unsigned char>(first)) || first == '-' || first == '+' ||
              first == '.')) {
            continue;
        }
        // from_chars takes no '+', and only a whole token counts ("1/2/3" of an OBJ face is
        // not a number; nor is "1,5", which Assimp would read as 1.5).
        float nearest = 0;
        const char* digits = first == '+' ? token + 1 : token;
        const auto [stop, error] = std::from_chars(digits, p, nearest);
        if (error != std::errc{} || stop != p || !std::isfinite(nearest)) continue;
        float as_float = 0;
        double as_double = 0;
        // A token Assimp refuses gives no coordinate.
        if (!assimp_reads(token, as_float) || !assimp_reads(token, as_double)) continue;
        each(TokenReads{std::bit_cast<std::uint32_t>(nearest),
                        {std::bit_cast<std::uint32_t>(as_float),
                         std::bit_cast<std::uint32_t>(static_cast<float>(as_double))}});
    }
}

}  // namespace

float assimp_reads_as_float(const char* token) {
    float value = 0;
    return assimp_reads(token, value) ? value : std::numeric_limits<float>::quiet_NaN();
}

NumberFix NumberFix::for_file(const std::filesystem::path& path, std::string_view ext) {
    if (ext != ".obj" && ext != ".off" && ext != ".ply" && ext != ".stl") return {};
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot open the file to read its numbers");
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (in.bad()) throw std::runtime_error("cannot read the file's numbers");
    const char* begin = text.data();
    if (ext == ".ply") {
        begin = ascii_ply_body(text);
        if (!begin) return {};
    }
    if (ext == ".stl" && !is_ascii_stl(text)) return {};
    return for_text(begin, text.data() + text.size());  // text is NUL-terminated there
}

NumberFix NumberFix::for_text(const char* begin, const char* end) {
    // Pass one: each value that Assimp reads for a token and that is not the token's nearest
    // float, with that float. Where tokens that Assimp reads alike round apart, nothing.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> wrong;
    for_each_number(begin, end, [&](const TokenReads& r) {
        for (const std::uint32_t read : r.assimp) {
            if (read != r.nearest) wrong.emplace_back(read, r.nearest);
        }
    });
    std::sort(wrong.begin(), wrong.end());
    wrong.erase(std::unique(wrong.begin(), wrong.end()), wrong.end());
    std::vector<bool> ambiguous(wrong.size(), false);
    for (std::size_t i = 0; i + 1 < wrong.size(); ++i) {
        if (wrong[i].first == wrong[i + 1].first) ambiguous[i] = ambiguous[i + 1] = true;
    }
    // Pass two: a value that Assimp also reads for a token whose nearest float is another
    // (the value itself, often) is ambiguous too.
    if (!wrong.empty()) {
        for_each_number(begin, end, [&](const TokenReads& r) {
            for (const std::uint32_t read : r.assimp) {
                const auto it =
                    std::lower_bound(wrong.begin(), wrong.end(), std::pair{read, std::uint32_t{0}});
                if (it != wrong.end() && it->first == read && it->second != r.nearest) {
                    ambiguous[static_cast<std::size_t>(it - wrong.begin())] = true;
                }
            }
        });
    }
    NumberFix fix;
    for (std::size_t i = 0; i < wrong.size(); ++i) {
        if (!ambiguous[i]) fix.fixes_.push_back(wrong[i]);
    }
    return fix;
}

float NumberFix::operator()(float assimp_value) const {
    const std::uint32_t bits = std::bit_cast<std::uint32_t>(assimp_value);
    const auto it = std::lower_bound(fixes_.begin(), fixes_.end(), bits,
                                     [](const std::pair<std::uint32_t, std::uint32_t>& f,
                                        std::uint32_t b) { return f.first < b; });
    if (it == fixes_.end() || it->first != bits) return assimp_value;
    return std::bit_cast<float>(it->second);
}

}  // namespace glint
