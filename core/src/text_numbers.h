#pragma once
// The numbers of a text model file as the file writes them.
//
// Assimp's text importers (OBJ, OFF, ASCII PLY, ASCII STL) read numbers with its own fast
// parser (fast_atoreal_move in assimp/fast_atof.h), which is not correctly rounded: it sums
// the digits in parts, rounding each, and scales by powers of ten in float. Of the 9,000
// coordinates of tests/model_numbers_test.cpp (random, written "%.9g", "%e", "%.7f",
// "%.12e" and "%g" at scales from 1e-6 to 1e3) Debian's Assimp 5.2.5 reads 1,357 an ulp or
// two away from the float nearest the text (strtof). A triangle an ulp away is another
// triangle to an independent tracer that reads the same file, so NumberFix puts the
// nearest floats back.
//
// It reads every number token of the file, and what Assimp reads for it (as a float, and as
// a double rounded to float, the two ways its importers read a coordinate). Each value that
// Assimp gives to tokens that all round, correctly, to another float is mapped to that
// float. A value that two tokens share but that round apart is left as it is, so that no
// value is ever replaced by another token's: such tokens lie within a few ulps of each other.

#include <cstdint>
#include <filesystem>
#include <string_view>
#include <utility>
#include <vector>

namespace glint {

/// What Assimp's text importers read for a number token that ends at white space or a NUL
/// (fast_atoreal_move as a float), or NaN where Assimp would refuse it.
float assimp_reads_as_float(const char* token);

class NumberFix {
  public:
    /// The fix that changes nothing (binary files, glTF).
    NumberFix() = default;

    /// The fix for the file at `path` of format `extension` (lowercase, with its dot): its
    /// numbers if Assimp reads it as text (.obj, .off, a .ply whose format is ascii, an
    /// ASCII .stl), nothing otherwise. Throws std::runtime_error if the file cannot be read.
    static NumberFix for_file(const std::filesystem::path& path, std::string_view extension);

    /// The float nearest the text of the number Assimp read as `assimp_value`, or
    /// `assimp_value` itself where no fix is known.
    float operator()(float assimp_value) const;

    /// How many of Assimp's values are fixed.
    std::size_t size() const { return fixes_.size(); }

  private:
    static NumberFix for_text(const char* begin, const char* end);

    std::vector<std::pair<std::uint32_t, std::uint32_t>>
        fixes_;  // Assimp's bits -> fixed bits, sorted
};

}  // namespace glint
