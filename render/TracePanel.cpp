// The trace panel of SceneDrawer: table 1's x_ref and x_table over the last seconds.
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "BitmapFont.h"
#include "SceneDrawer.h"
#include "ScenePrimitives.h"

namespace vrths {

using namespace scene;

void SceneDrawer::drawTrace(const SceneState& s, const SceneLayout& L) const {
    const PixelRect& P = L.trace;
    const double u = L.unit;
    const int fs = L.fontScale;
    color(kPanel);
    fillRect(P.x, P.y, P.x + P.w, P.y + P.h);
    color(kGrid);
    line(P.x, P.y + 0.5 * P.h, P.x + P.w, P.y + 0.5 * P.h, u);
    for (int i = 1; i < 4; ++i) line(P.x + P.w * i / 4, P.y, P.x + P.w * i / 4, P.y + P.h, u);
    color(kMuted);
    strokeRect(P.x, P.y, P.x + P.w, P.y + P.h, u);

    const double R = m_style.traceRange > 0 ? m_style.traceRange : 1e-3;
    const double W = m_style.traceWindow > 0 ? m_style.traceWindow : 1.0;
    auto px = [&](double t) { return P.x + P.w * (1.0 - (s.t - t) / W); };
    auto py = [&](double x) { return P.y + 0.5 * P.h + 0.5 * P.h * std::clamp(x / R, -1.0, 1.0); };
    std::vector<std::pair<double, double>> ref, table;
    for (const auto& p : s.trace) {
        ref.push_back({px(p.t), py(p.xRef)});
        table.push_back({px(p.t), py(p.xTable)});
    }
    color(kReference);
    polyline(ref, 1.8 * u);
    color(kTableTrace);
    polyline(table, 1.8 * u);

    const double pad = 6 * u, ch = kCellHeight * fs;
    color(kInk);
    // With numbered tables (the car's) the trace is table 1's: x_ref_1, x_table_1.
    const bool numbered = m_style.numberedTables;
    const std::string refName = numbered ? "x_ref_1" : "x_ref",
                      tableName = numbered ? "x_table_1" : "x_table";
    text(P.x, P.y + P.h + pad,
         numbered ? format("table 1 of %d, last %g s", m_style.specimen.tables, W)
                  : format("x_ref and x_table, last %g s", W),
         fs);
    color(kMuted);
    text(P.x + pad, P.y + P.h - pad - ch, "+" + lengthLabel(R), fs);
    text(P.x + pad, P.y + pad, "-" + lengthLabel(R), fs);
    text(P.x, P.y - pad - ch, format("t-%g s", W), fs);
    text(P.x + P.w - textWidth("t", fs), P.y - pad - ch, "t", fs);
    // Legend centred under the panel, on the time labels' line.
    const double ly = P.y - pad - ch;
    const double sample = 28 * u, gapW = 6 * u, between = 30 * u;
    const double legendW = 2 * (sample + gapW) + textWidth(refName, fs) + between + textWidth(tableName, fs);
    double lx = P.x + 0.5 * (P.w - legendW);
    color(kReference);
    line(lx, ly + 0.6 * ch, lx + sample, ly + 0.6 * ch, 2 * u);
    text(lx + sample + gapW, ly, refName, fs);
    lx += sample + gapW + textWidth(refName, fs) + between;
    color(kTableTrace);
    line(lx, ly + 0.6 * ch, lx + sample, ly + 0.6 * ch, 2 * u);
    text(lx + sample + gapW, ly, tableName, fs);
}

}  // namespace vrths
