#include "SceneDrawer.h"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "BitmapFont.h"
#include "ScenePrimitives.h"

namespace vrths {

using namespace scene;

SceneLayout computeSceneLayout(int width, int height, bool bridgePanel) {
    SceneLayout L;
    L.unit = std::min(width / 1280.0, height / 720.0);
    L.fontScale = std::max(1, int(std::lround(2 * L.unit)));
    const double m = 12 * L.unit;
    const int lines = bridgePanel ? 3 : 2;
    const double headerH = lines * kCellHeight * L.fontScale + (lines + 1) * m;
    L.header = {0, height - headerH, double(width), headerH};
    const double bodyTop = height - headerH, bodyH = bodyTop - m;
    double top = bodyTop, tableH = bodyH;
    if (bridgePanel) {
        tableH = 0.6 * bodyH;
        L.bridge = {m, m, width - 2 * m, bodyH - tableH - m};
    }
    const double bodyW = width - 2 * m;
    L.table = {m, top - tableH, 0.54 * bodyW, tableH};
    const double traceH = std::min(0.7 * tableH, 0.5 * bodyW);
    L.trace = {m + 0.58 * bodyW, top - tableH + 0.5 * (tableH - traceH), 0.42 * bodyW, traceH};
    return L;
}

SceneDrawer::SceneDrawer(SceneStyle style)
    : m_style(std::move(style)), m_sketch(sketchSpecimen(m_style.specimen)) {}

double SceneDrawer::bridgeExaggeration(int width, int height) const {
    if (m_style.bridgeExaggeration > 0) return m_style.bridgeExaggeration;
    const SceneLayout L = computeSceneLayout(width, height, true);
    const double span = std::max(1.0, m_style.pathEnd - m_style.pathStart);
    const double pxPerMetre = (L.bridge.w - 40 * L.unit) / span;
    const double maxMid = m_style.maxMidspan > 0 ? m_style.maxMidspan : 1e-3;
    // The largest deflection is drawn as about a quarter of the panel height.
    return niceFloor(0.25 * L.bridge.h / (pxPerMetre * maxMid));
}

void SceneDrawer::draw(const SceneState& s, int width, int height) const {
    const SceneLayout L = computeSceneLayout(width, height, m_style.bridgePanel);
    glViewport(0, 0, width, height);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, width, 0, height, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glEnable(GL_LINE_SMOOTH);
    glHint(GL_LINE_SMOOTH_HINT, GL_NICEST);
    glClearColor(kBackground.r, kBackground.g, kBackground.b, 1);
    glClear(GL_COLOR_BUFFER_BIT);

    drawHeader(s, L, width, height);
    drawTable(s, L);
    drawTrace(s, L);
    if (m_style.bridgePanel) drawBridge(s, L, bridgeExaggeration(width, height));
    glFlush();
}

HeaderText SceneDrawer::headerText(const SceneState& s, int width, int height) const {
    HeaderText h;
    h.title = "vrths " + m_style.command + "   controller: " + m_style.controller;
    h.time = format("t = %.3f s", s.t);
    bool pitches = false;
    for (const SpecimenBody& b : m_style.specimen.bodies) pitches = pitches || b.pitches;
    h.lines.push_back(
        pitches ? (m_style.pitchExaggeration > 0
                       ? format("displacements x %g, pitch x %g (not to scale), ghosts = x_ref",
                                m_style.exaggeration, m_style.pitchExaggeration)
                       : format("displacements x %g (x + xi theta; not to scale), ghosts = x_ref",
                                m_style.exaggeration))
                : format("table displacements x %g, ghost = reference x_ref", m_style.exaggeration));
    // A line of its own: beside the table's factors it does not fit 80-odd
    // characters, which is what a frame holds at every size (the font scales with it).
    if (m_style.bridgePanel)
        h.lines.push_back(
            format("bridge deflections x %g (half-sine display)", bridgeExaggeration(width, height)));
    return h;
}

void SceneDrawer::drawHeader(const SceneState& s, const SceneLayout& L, int width, int height) const {
    const int fs = L.fontScale;
    const double m = 12 * L.unit;
    const HeaderText h = headerText(s, width, height);
    double y = L.header.y + L.header.h - m - kCellHeight * fs;
    color(kInk);
    text(m, y, h.title, fs);
    text(width - m - textWidth(h.time, fs), y, h.time, fs);
    color(kMuted);
    for (const std::string& l : h.lines) {
        y -= kCellHeight * fs + 0.6 * m;
        text(m, y, l, fs);
    }
    color(kGrid);
    line(0, L.header.y, width, L.header.y, std::max(1.0, L.unit));
}

}  // namespace vrths
