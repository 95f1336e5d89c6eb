#pragma once
// The state of one animation frame and the fixed style of a run's frames.
// SceneState is what the drawer shows at one instant (all SI, as recorded in
// timeseries.csv); SceneStyle is everything that stays the same for a run
// (names, geometry, exaggeration factors). Both are plain data, so a test can
// draw a synthetic state without a recorded run.

#include <string>
#include <vector>

#include "models/Specimen.h"

namespace vrths {

/// Bridge geometry from a run's config.ini ([bridge] spans, gap).
struct BridgeLayout {
    std::vector<double> spans;  ///< span lengths [m]
    double gap = 0;             ///< gap between consecutive spans [m]

    bool empty() const { return spans.empty(); }
    /// Position of span i's left support from the first span's start [m].
    double spanStart(size_t i) const;
    /// First span's start to the last span's end [m].
    double totalLength() const;
};

/// One sample of the recent history shown in the trace plot.
struct TracePoint {
    double t = 0;       ///< [s]
    double xRef = 0;    ///< x_ref [m]
    double xTable = 0;  ///< x_table [m]
};

/// One point of the wheel's path over the bridge.
struct PathPoint {
    double x = 0;  ///< x_vehicle [m]
    double y = 0;  ///< y_ref, track under the wheel, upward positive [m]
};

struct SceneState {
    double t = 0;       ///< simulation time [s]
    double xRef = 0;    ///< table 1's reference platen displacement x_ref (x_ref_1) [m]
    double xTable = 0;  ///< table 1's platen and wheel-set displacement x_table (x_table_1) [m]
    /// Each table's x_ref_j and x_table_j, table 1 first [m]; empty: the one
    /// table's xRef and xTable.
    std::vector<double> xRefs, xTables;
    /// The specimen's coordinates q in its description's order (each body's
    /// bounce x_<name> [m], then its pitch theta_<name> [rad] if it pitches);
    /// missing ones are 0.
    std::vector<double> coordinates;
    // Vehicle-bridge runs only:
    double xVehicle = 0;               ///< wheel position from the first span's start [m]
    double yRef = 0;                   ///< track under the wheel sent to the table, upward positive [m]
    double contactForce = 0;           ///< wheel-rail force F_I on the bridge [N]
    std::vector<double> midspans;      ///< midspan deflection of each span, DOWNWARD positive [m]
    std::vector<TracePoint> trace;     ///< recent history, oldest first (may be empty)
    std::vector<PathPoint> wheelPath;  ///< the wheel's path from the start to t (may be empty)
    /// y_axle_i and F_I_i of each axle, front (axle 1, at xVehicle) first,
    /// of a specimen whose axles are recorded one by one (the car); empty
    /// otherwise (yRef and contactForce are the one axle's).
    std::vector<double> axleYRefs, axleForces;
};

struct SceneStyle {
    std::string command = "chirp";    ///< run command shown in the title
    std::string controller = "none";  ///< controller name shown in the title
    /// What stands on the tables: its bodies (their xi and level), the
    /// elements between their points, the wheel sets on each table (offsets
    /// along the track); no body and no wheel set: the bare table.
    SpecimenDescription specimen;
    /// The tables' columns are numbered (x_ref_1, x_table_1 ...: the car's).
    bool numberedTables = false;
    double exaggeration = 50;       ///< table-panel displacement factor [-]
    double traceRange = 0.006;      ///< half height of the trace plot [m]
    double traceWindow = 2;         ///< time span of the trace plot [s]
    bool bridgePanel = false;       ///< draw the vehicle-bridge panel
    BridgeLayout bridge;            ///< spans of the bridge panel
    double bridgeExaggeration = 0;  ///< bridge deflection factor [-]; 0 = from maxMidspan
    double maxMidspan = 1e-3;       ///< largest midspan deflection of the run (auto factor) [m]
    double pathStart = -10;         ///< leftmost wheel position shown [m]
    double pathEnd = 300;           ///< rightmost wheel position shown [m]
    /// A body's pitch drawn as a tilt of pitchExaggeration * theta [display
    /// m per display m, per rad]; 0: as the displacements, a point at its
    /// true distance xi from the body's centre drawn displaced by
    /// exaggeration (x + xi theta).
    double pitchExaggeration = 0;
};

}  // namespace vrths
