#pragma once
// The state of one animation frame and the fixed style of a run's frames.
// SceneState is what the drawer shows at one instant (all SI, as recorded in
// timeseries.csv); SceneStyle is everything that stays the same for a run
// (names, geometry, exaggeration factors). Both are plain data, so a test can
// draw a synthetic state without a recorded run.

#include <string>
#include <vector>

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

/// The car's pitch-plane state (specimen = car, docs/MODEL.md section 14):
/// upward and nose-up positive, bogie 1 the front one, as recorded.
struct CarSceneState {
    std::vector<double> xTables;      ///< x_table_j, table j = 1 .. tables [m]
    std::vector<double> xRefs;        ///< x_ref_j [m]
    double xBody = 0, thetaBody = 0;  ///< x_carbody [m], theta_carbody [rad]
    double xBogie[2] = {0, 0};        ///< x_bogie_1, x_bogie_2 [m]
    double thetaBogie[2] = {0, 0};    ///< theta_bogie_1, theta_bogie_2 [rad]
};

struct SceneState {
    double t = 0;                 ///< simulation time [s]
    double xRef = 0;              ///< reference platen displacement x_ref [m]
    double xTable = 0;            ///< platen and wheel-set displacement x_table [m]
    std::vector<double> xMasses;  ///< sprung masses, wheel set upward [m]
    // Vehicle-bridge runs only:
    double xVehicle = 0;               ///< wheel position from the first span's start [m]
    double yRef = 0;                   ///< track under the wheel sent to the table, upward positive [m]
    double contactForce = 0;           ///< wheel-rail force F_I on the bridge [N]
    std::vector<double> midspans;      ///< midspan deflection of each span, DOWNWARD positive [m]
    std::vector<TracePoint> trace;     ///< recent history, oldest first (may be empty)
    std::vector<PathPoint> wheelPath;  ///< the wheel's path from the start to t (may be empty)
    CarSceneState car;                 ///< the car (SceneStyle::carTables > 0)
    /// The car on the bridge: y_axle_i and F_I_i of each axle, front (axle 1,
    /// at xVehicle) first; empty otherwise.
    std::vector<double> axleYRefs, axleForces;
};

struct SceneStyle {
    std::string command = "chirp";       ///< run command shown in the title
    std::string controller = "none";     ///< controller name shown in the title
    std::vector<std::string> massNames;  ///< sprung masses, wheel set upward; empty = bare table
    double exaggeration = 50;            ///< table-panel displacement factor [-]
    double traceRange = 0.006;           ///< half height of the trace plot [m]
    double traceWindow = 2;              ///< time span of the trace plot [s]
    bool bridgePanel = false;            ///< draw the vehicle-bridge panel
    BridgeLayout bridge;                 ///< spans of the bridge panel
    double bridgeExaggeration = 0;       ///< bridge deflection factor [-]; 0 = from maxMidspan
    double maxMidspan = 1e-3;            ///< largest midspan deflection of the run (auto factor) [m]
    double pathStart = -10;              ///< leftmost wheel position shown [m]
    double pathEnd = 300;                ///< rightmost wheel position shown [m]
    /// The car on its tables (1, 2 or 4) instead of the quarter vehicle; 0: not the car.
    int carTables = 0;
    /// The car's l_c and l_t [m] (sceneStyleFor: the run's config.ini, else
    /// the default car): without pitchExaggeration a point of a body at its
    /// true distance xi from the body's centre is drawn displaced by
    /// exaggeration (x + xi theta).
    double halfBogieSpacing = 0, halfWheelbase = 0;
    /// The car's pitch drawn as a tilt of pitchExaggeration * theta [display
    /// m per display m, per rad]; 0: as the displacements (exaggeration, above).
    double pitchExaggeration = 0;
};

}  // namespace vrths
