#pragma once
// A 5x7 bitmap font written for vrths (printable ASCII except a few
// symbols), so frames carry the time and the controller name without a font
// library. A glyph is 9 rows of 5 bits, bit 4 the leftmost column: 7 rows
// down to the baseline and 2 for the descenders of g, j, p, q, y, ',' and
// ';'. A character cell is 6 x 10 font pixels (one column and one row of
// spacing); text is placed by the bottom of its cell.

#include <array>
#include <cstdint>
#include <string>

namespace vrths {

constexpr int kGlyphColumns = 5;  ///< font pixels per glyph row
constexpr int kGlyphRows = 9;     ///< font pixels per glyph column (7 + 2 descender rows)
constexpr int kBaselineRow = 6;   ///< last row above the baseline
constexpr int kCellWidth = 6;     ///< advance per character [font px]
constexpr int kCellHeight = 10;   ///< line height [font px]

using Glyph = std::array<std::uint8_t, kGlyphRows>;  ///< rows top to bottom, 5 bits each

/// The glyph of c; characters outside the font get a hollow box.
const Glyph& glyph(char c);
/// True when c has its own glyph.
bool hasGlyph(char c);
/// Width of text drawn at `scale` screen pixels per font pixel [px].
int textWidth(const std::string& text, int scale);

}  // namespace vrths
