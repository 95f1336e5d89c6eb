#include "ScenePrimitives.h"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "BitmapFont.h"

namespace vrths::scene {

std::string format(const char* fmt, ...) {
    char buf[256];
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    return buf;
}

double niceFloor(double x) {
    const double p = std::pow(10.0, std::floor(std::log10(x)));
    const double m = x / p;
    return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p;
}

std::string lengthLabel(double metres) {
    if (metres >= 1e-3) return format("%.3g mm", metres * 1e3);
    return format("%.3g um", metres * 1e6);
}

void color(const Color& c) { glColor4f(c.r, c.g, c.b, c.a); }

namespace {

/// The rectangle's four corners, counter-clockwise from (x0, y0), as one primitive of `mode`.
void rect(GLenum mode, double x0, double y0, double x1, double y1) {
    glBegin(mode);
    glVertex2d(x0, y0);
    glVertex2d(x1, y0);
    glVertex2d(x1, y1);
    glVertex2d(x0, y1);
    glEnd();
}

}  // namespace

void fillRect(double x0, double y0, double x1, double y1) { rect(GL_QUADS, x0, y0, x1, y1); }

void strokeRect(double x0, double y0, double x1, double y1, double width) {
    glLineWidth(float(width));
    rect(GL_LINE_LOOP, x0, y0, x1, y1);
}

void line(double x0, double y0, double x1, double y1, double width) {
    glLineWidth(float(width));
    glBegin(GL_LINES);
    glVertex2d(x0, y0);
    glVertex2d(x1, y1);
    glEnd();
}

void polyline(const std::vector<std::pair<double, double>>& pts, double width) {
    if (pts.size() < 2) return;
    glLineWidth(float(width));
    glBegin(GL_LINE_STRIP);
    for (const auto& p : pts) glVertex2d(p.first, p.second);
    glEnd();
}

void fillCircle(double cx, double cy, double r) {
    glBegin(GL_TRIANGLE_FAN);
    glVertex2d(cx, cy);
    for (int i = 0; i <= 64; ++i)
        glVertex2d(cx + r * std::cos(2 * kPi * i / 64), cy + r * std::sin(2 * kPi * i / 64));
    glEnd();
}

void fillTriangle(double x0, double y0, double x1, double y1, double x2, double y2) {
    glBegin(GL_TRIANGLES);
    glVertex2d(x0, y0);
    glVertex2d(x1, y1);
    glVertex2d(x2, y2);
    glEnd();
}

void dashes(bool on, int factor) {
    if (on) {
        glEnable(GL_LINE_STIPPLE);
        glLineStipple(factor, 0x0F0F);
    } else {
        glDisable(GL_LINE_STIPPLE);
    }
}

double centredTextY(double yc, int scale) { return yc - 6.5 * scale; }

void text(double x, double y, const std::string& s, int scale) {
    glBegin(GL_QUADS);
    for (size_t i = 0; i < s.size(); ++i) {
        const Glyph& g = glyph(s[i]);
        const double cx = std::round(x) + double(i) * kCellWidth * scale;
        for (int r = 0; r < kGlyphRows; ++r)
            for (int c = 0; c < kGlyphColumns; ++c) {
                if (!(g[size_t(r)] & (1u << (kGlyphColumns - 1 - c)))) continue;
                const double px = cx + c * scale, py = std::round(y) + (kCellHeight - 1 - r) * scale;
                glVertex2d(px, py);
                glVertex2d(px + scale, py);
                glVertex2d(px + scale, py + scale);
                glVertex2d(px, py + scale);
            }
    }
    glEnd();
}

void spring(double x, double y0, double y1, double halfWidth, double width) {
    const double lead = 0.15 * (y1 - y0);
    std::vector<std::pair<double, double>> p{{x, y0}, {x, y0 + lead}};
    const int n = 12;
    for (int i = 1; i < n; ++i)
        p.push_back({x + (i % 2 ? -halfWidth : halfWidth), y0 + lead + (y1 - y0 - 2 * lead) * i / n});
    p.push_back({x, y1 - lead});
    p.push_back({x, y1});
    polyline(p, width);
}

void damper(double x, double y0, double y1, double halfWidth, double width, double fixedCylinder) {
    const double c0 = y0 + 0.12 * fixedCylinder, c1 = y0 + 0.75 * fixedCylinder;
    line(x, y0, x, c0, width);
    // Open-topped cylinder.
    glLineWidth(float(width));
    glBegin(GL_LINE_STRIP);
    glVertex2d(x - halfWidth, c1);
    glVertex2d(x - halfWidth, c0);
    glVertex2d(x + halfWidth, c0);
    glVertex2d(x + halfWidth, c1);
    glEnd();
    // Piston at a fixed distance below the upper attachment.
    const double piston = std::max(c0 + 0.05 * fixedCylinder, y1 - 0.55 * fixedCylinder);
    line(x - 0.75 * halfWidth, piston, x + 0.75 * halfWidth, piston, 2 * width);
    line(x, piston, x, y1, width);
}

}  // namespace vrths::scene
