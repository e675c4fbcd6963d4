#include "glint/ascii_ply.h"

#include <charconv>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>

#include "glint/model_loader.h"

namespace glint {

namespace {

class Lines {
public:
    Lines(const std::filesystem::path& path, std::string text)
        : name_(path.string()), text_(std::move(text)) {}

    bool next(std::string_view& line) {
        if (at_ >= text_.size()) return false;
        std::size_t end = text_.find('\n', at_);
        if (end == std::string::npos) end = text_.size();
        line = std::string_view(text_).substr(at_, end - at_);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        at_ = end + 1;
        ++number_;
        return true;
    }
    [[noreturn]] void fail(const std::string& what) const {
        throw ModelError(name_ + ":" + std::to_string(number_) + ": " + what);
    }

private:
    std::string name_;
    std::string text_;
    std::size_t at_ = 0;
    std::size_t number_ = 0;
};

std::string_view next_token(std::string_view& rest) {
    const std::size_t start = rest.find_first_not_of(" \t");
    if (start == std::string_view::npos) {
        rest = {};
        return {};
    }
    std::size_t end = rest.find_first_of(" \t", start);
    if (end == std::string_view::npos) end = rest.size();
    const std::string_view token = rest.substr(start, end - start);
    rest.remove_prefix(end);
    return token;
}

template <typename T>
bool parse(std::string_view token, T& value) {
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    return ec == std::errc() && end == token.data() + token.size();
}

struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<std::string> properties;  // scalar property names; "list" for a list
};

// Bytes of a PLY scalar type; 0 if the name is not a PLY type.
std::size_t ply_type_size(std::string_view type) {
    struct Entry {
        std::string_view name;
        std::size_t bytes;
    };
    static constexpr Entry kTypes[] = {
        {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},   {"short", 2},
        {"ushort", 2}, {"int16", 2},  {"uint16", 2}, {"int", 4},     {"uint", 4},
        {"int32", 4}, {"uint32", 4},  {"float", 4},  {"float32", 4}, {"double", 8},
        {"float64", 8}};
    for (const Entry& e : kTypes) {
        if (e.name == type) return e.bytes;
    }
    return 0;
}

}  // namespace

void check_ply_header(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ModelError(path.string() + ": cannot open");
    // The header is text ending in "end_header\n"; read no more than a generous limit.
    constexpr std::size_t kMaxHeader = 1 << 16;
    std::string head(kMaxHeader, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    const std::size_t end = head.find("end_header");
    if (end == std::string::npos) throw ModelError(path.string() + ": no PLY end_header found");
    std::size_t body = head.find('\n', end);
    if (body == std::string::npos) throw ModelError(path.string() + ": truncated PLY header");
    ++body;
    Lines lines(path, head.substr(0, body));

    std::string_view line;
    if (!lines.next(line) || line != "ply") lines.fail("not a PLY file");
    if (!lines.next(line)) lines.fail("no format line");
    std::string_view rest = line;
    if (next_token(rest) != "format") lines.fail("the second line must be the format");
    const std::string_view format = next_token(rest);
    if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") {
        lines.fail("unknown PLY format");
    }
    if (next_token(rest) != "1.0") lines.fail("unknown PLY version");

    // Minimum body size in bytes (binary): fixed properties count fully, lists by their count.
    std::uint64_t min_body = 0, element_bytes = 0, element_count = 0;
    bool any_element = false;
    const auto close_element = [&] {
        if (any_element) min_body += element_count * element_bytes;
    };
    for (;;) {
        if (!lines.next(line)) lines.fail("the header has no end_header");
        rest = line;
        const std::string_view keyword = next_token(rest);
        if (keyword == "end_header") break;
        if (keyword == "comment" || keyword == "obj_info") continue;
        if (keyword == "element") {
            close_element();
            if (next_token(rest).empty() || !parse(next_token(rest), element_count)) {
                lines.fail("bad element line");
            }
            element_bytes = 0;
            any_element = true;
        } else if (keyword == "property") {
            if (!any_element) lines.fail("a property before any element");
            const std::string_view type = next_token(rest);
            if (type == "list") {
                const std::size_t count_bytes = ply_type_size(next_token(rest));
                if (count_bytes == 0 || ply_type_size(next_token(rest)) == 0) {
                    lines.fail("bad list property types");
                }
                element_bytes += count_bytes;
            } else {
                const std::size_t bytes = ply_type_size(type);
                if (bytes == 0) lines.fail("unknown property type");
                element_bytes += bytes;
            }
            if (next_token(rest).empty()) lines.fail("a property without a name");
        } else {
            lines.fail("unexpected header line");
        }
        if (!next_token(rest).empty()) lines.fail("unexpected words at the end of a header line");
    }
    close_element();

    if (format != "ascii") {
        std::error_code ec;
        const std::uintmax_t size = std::filesystem::file_size(path, ec);
        if (ec || size - body < min_body || size < body) {
            throw ModelError(path.string() + ": truncated: the PLY header promises at least " +
                             std::to_string(min_body) + " bytes of data, the file holds " +
                             std::to_string(ec ? 0 : size - body));
        }
    }
}

PlyMesh read_ascii_ply(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ModelError(path.string() + ": cannot open");
    Lines lines(path, std::string(std::istreambuf_iterator<char>(in), {}));

    // Header.
    std::string_view line;
    if (!lines.next(line) || line != "ply") lines.fail("not a PLY file");
    if (!lines.next(line) || line.substr(0, 16) != "format ascii 1.0") lines.fail("not an ASCII PLY file");
    std::vector<Element> elements;
    for (;;) {
        if (!lines.next(line)) lines.fail("the header has no end_header");
        std::string_view rest = line;
        const std::string_view keyword = next_token(rest);
        if (keyword == "end_header") break;
        if (keyword == "comment" || keyword == "obj_info" || keyword.empty()) continue;
        if (keyword == "element") {
            Element e;
            e.name = std::string(next_token(rest));
            if (!parse(next_token(rest), e.count)) lines.fail("bad element count");
            elements.push_back(std::move(e));
        } else if (keyword == "property") {
            if (elements.empty()) lines.fail("a property before any element");
            const std::string_view type = next_token(rest);
            if (type == "list") {
                next_token(rest);
                next_token(rest);
                elements.back().properties.push_back("list");
            } else {
                elements.back().properties.push_back(std::string(next_token(rest)));
            }
        } else {
            lines.fail("unexpected header line");
        }
    }

    // Body: vertices (x, y, z wherever they are among the properties) and faces.
    PlyMesh mesh;
    for (const Element& e : elements) {
        if (e.name == "vertex") {
            int axis_at[3] = {-1, -1, -1};
            for (std::size_t p = 0; p < e.properties.size(); ++p) {
                if (e.properties[p] == "list") lines.fail("a list property in vertices");
                for (int a = 0; a < 3; ++a) {
                    if (e.properties[p] == std::string(1, char('x' + a))) axis_at[a] = int(p);
                }
            }
            if (axis_at[0] < 0 || axis_at[1] < 0 || axis_at[2] < 0) lines.fail("vertices lack x, y, z");
            mesh.vertices.resize(e.count);
            for (std::uint64_t i = 0; i < e.count; ++i) {
                if (!lines.next(line)) lines.fail("the file ends inside the vertices");
                std::string_view rest = line;
                for (std::size_t p = 0; p < e.properties.size(); ++p) {
                    double value = 0;
                    if (!parse(next_token(rest), value)) lines.fail("bad vertex value");
                    for (int a = 0; a < 3; ++a) {
                        if (axis_at[a] == int(p)) mesh.vertices[i][a] = value;
                    }
                }
            }
        } else if (e.name == "face") {
            if (e.properties.size() != 1 || e.properties[0] != "list") {
                lines.fail("faces must have exactly one list property");
            }
            mesh.triangles.reserve(e.count);
            for (std::uint64_t i = 0; i < e.count; ++i) {
                if (!lines.next(line)) lines.fail("the file ends inside the faces");
                std::string_view rest = line;
                std::uint32_t n = 0;
                if (!parse(next_token(rest), n) || n < 3) lines.fail("bad face vertex count");
                std::uint32_t first = 0, previous = 0;
                for (std::uint32_t k = 0; k < n; ++k) {
                    std::uint32_t index = 0;
                    if (!parse(next_token(rest), index)) lines.fail("bad face index");
                    if (index >= mesh.vertices.size()) lines.fail("face index out of range");
                    if (k == 0) first = index;
                    if (k >= 2) mesh.triangles.push_back({first, previous, index});
                    previous = index;
                }
            }
        } else {
            for (std::uint64_t i = 0; i < e.count; ++i) {
                if (!lines.next(line)) lines.fail("the file ends inside element " + e.name);
            }
        }
    }
    if (mesh.triangles.empty()) lines.fail("no faces");
    return mesh;
}

}  // namespace glint
