#pragma once
// The scene drawer's drawing primitives (internal to render/): the palette,
// filled and stroked shapes, dashes, the bitmap font's text, springs and
// dashpots, in legacy fixed-function GL with pixel coordinates (origin
// bottom left) into the current context.

#include <string>
#include <utility>
#include <vector>

namespace vrths::scene {

constexpr double kPi = 3.14159265358979323846;

struct Color {
    float r, g, b, a;
};

// Palette (RGBA 0..1).
constexpr Color kBackground{0.965f, 0.968f, 0.972f, 1};
constexpr Color kInk{0.10f, 0.11f, 0.13f, 1};
constexpr Color kMuted{0.45f, 0.47f, 0.50f, 1};
constexpr Color kGrid{0.80f, 0.81f, 0.83f, 1};
constexpr Color kPanel{1.0f, 1.0f, 1.0f, 1};
constexpr Color kFoundation{0.62f, 0.62f, 0.60f, 1};
constexpr Color kSteel{0.55f, 0.59f, 0.64f, 1};
constexpr Color kSteelDark{0.36f, 0.39f, 0.44f, 1};
constexpr Color kRod{0.80f, 0.82f, 0.85f, 1};
constexpr Color kPlaten{0.20f, 0.30f, 0.46f, 1};
constexpr Color kWheel{0.18f, 0.18f, 0.20f, 1};
constexpr Color kWheelRim{0.42f, 0.42f, 0.45f, 1};
constexpr Color kReference{0.85f, 0.15f, 0.15f, 1};
constexpr Color kReferenceFill{0.85f, 0.15f, 0.15f, 0.18f};
constexpr Color kTableTrace{0.12f, 0.35f, 0.80f, 1};
constexpr Color kGirder{0.30f, 0.42f, 0.58f, 1};
constexpr Color kSky{0.93f, 0.95f, 0.98f, 1};
/// A body's fill by its level above the wheel sets (level 1: the first).
constexpr Color kMassColors[] = {
    {0.86f, 0.55f, 0.20f, 1}, {0.18f, 0.55f, 0.60f, 1}, {0.55f, 0.40f, 0.70f, 1}, {0.45f, 0.62f, 0.25f, 1}};

/// printf into a std::string (at most 255 characters).
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
/// Largest 1, 2 or 5 x 10^k not above x (x > 0).
double niceFloor(double x);
/// "5 mm", "200 um".
std::string lengthLabel(double metres);

void color(const Color& c);
void fillRect(double x0, double y0, double x1, double y1);
void strokeRect(double x0, double y0, double x1, double y1, double width);
void line(double x0, double y0, double x1, double y1, double width);
void polyline(const std::vector<std::pair<double, double>>& pts, double width);
void fillCircle(double cx, double cy, double r);
void fillTriangle(double x0, double y0, double x1, double y1, double x2, double y2);
/// Stippled lines on or off.
void dashes(bool on, int factor = 3);

/// Bottom of a text cell whose capitals are centred on yc (rows 0-6 of the
/// glyph span 3..10 font pixels above the cell bottom).
double centredTextY(double yc, int scale);
/// Text with the bottom left of its first cell at (x, y).
void text(double x, double y, const std::string& s, int scale);

/// Zig-zag spring between (x, y0) and (x, y1): straight leads, 6 coils.
void spring(double x, double y0, double y1, double halfWidth, double width);
/// Dashpot between (x, y0) (cylinder) and (x, y1) (piston rod); the
/// cylinder's proportions follow `fixedCylinder` [px] (the rest length).
void damper(double x, double y0, double y1, double halfWidth, double width, double fixedCylinder);

}  // namespace vrths::scene
