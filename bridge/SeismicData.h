#pragma once
// The RTHS benchmark's seismic case as data (Silva, Gomez, Maghareh, Dyke,
// Spencer et al., MSSP 2020; docs/MODEL.md section 18): the three-storey
// frame's four partitioning cases, the three ground motions, and a user's
// own frame or record read from a file. SI units: kg, N/m, N s/m, s, m/s^2.
//
// Keys (SeismicParams):
//   seismic.record      el-centro   el-centro | kobe | morgan-hill | file
//   seismic.file        ""          the record of seismic.record = file: a CSV
//                                   of t [s], a_g [m/s^2] (a header line allowed)
//   seismic.intensity   0.4         the record's scale (the benchmark's runs: 0.4)
//   seismic.partition   1           1 | 2 | 3 | 4 | file
//   seismic.frame_file  ""          the frame of seismic.partition = file: JSON
//                                   {"M": [[..]], "K": [[..]], "C": [[..]]}
//
// The shipped files are studies/benchmark/ compiled into the library
// (bridge/CMakeLists.txt) and installed in PREFIX/share/vrths/benchmark.

#include <Eigen/Dense>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "models/ParamList.h"

namespace vrths {

/// A frame's mass, stiffness and damping matrices (n x n, floor 1 first)
/// and, when known, its modal damping ratios.
struct FrameMatrices {
    Eigen::MatrixXd M, K, C;
    std::vector<double> zetas;
};

/// The physical part of floor 1 (the specimen on the actuator): m_e [kg],
/// k_e [N/m], zeta_e [-]; defaults the benchmark's.
struct PhysicalPart {
    double mass = 29.13;
    double stiffness = 1.19e6;
    double dampingRatio = 0.0097;
    /// c_e = 2 zeta_e sqrt(k_e m_e) [N s/m].
    double damping() const;
};

/// The frame split into its experimental part (ME, KE, CE: zero but their
/// (1,1) entries) and its numerical part (MN = M - ME, ...).
struct FramePartition {
    FrameMatrices whole, experimental, numerical;
};
FramePartition partitionFrame(const FrameMatrices& frame, const PhysicalPart& part);

/// The benchmark's partitioning case 1..4 (partitions.json); else
/// ConfigError on seismic.partition.
FrameMatrices benchmarkFrame(int partitionCase);
/// A frame from JSON text {"M", "K", "C" (, "zetas")}: square, equal sizes,
/// finite, M's (1,1) entry positive; else ConfigError(key, value, reason)
/// naming what is wrong (value: the file the text came from).
FrameMatrices parseFrameJson(const std::string& text, const std::string& key, const std::string& value);

/// A ground motion: samples (t_i, a_i), t strictly increasing.
/// at(t) interpolates linearly between samples; the ground is at rest
/// (0) before the first and after the last.
struct GroundMotion {
    std::vector<double> t, a;
    double at(double time) const;
    double duration() const { return t.empty() ? 0.0 : t.back(); }
    GroundMotion scaled(double factor) const;
};

/// The names of the shipped records, in the order of seismic.record's choices.
const std::vector<std::string>& benchmarkRecordNames();
/// A shipped record (unscaled, m/s^2, with the benchmark's trailing zeros).
GroundMotion benchmarkRecord(const std::string& name);
/// A record from CSV text of t, a_g (an optional header line, '#' comments,
/// at least two samples, t strictly increasing); else ConfigError(key,
/// value, reason) naming the line.
GroundMotion parseRecordCsv(const std::string& text, const std::string& key, const std::string& value);

/// The seismic case's keys (see above).
struct SeismicParams {
    std::string record = "el-centro";
    std::string file;
    double intensity = 0.4;
    std::string partition = "1";
    std::string frameFile;
    /// plant: the configured table (actuator.model, specimen, controller,
    /// engine) in the sampled loop; ideal: the specimen follows the target
    /// exactly (no plant, no controller, no sensors).
    std::string actuator = "plant";
    /// load-cell: the substructure sees the loop's force reading; difference:
    /// k_e x + c_e D x + m_e D(D x) of the measured displacement
    /// (DifferenceForce, bridge/SeismicFrame.h), as the benchmark's diagram.
    std::string force = "load-cell";
    /// exact: both frames stepped exactly with their inputs held over the
    /// sample; rk4: one classical RK4 step per sample, a_g at the stages'
    /// instants (Simulink's ode4 at T_s).
    std::string integration = "exact";
    double converterStep = 0x1p-18;  ///< the A/D and D/A quantizer's step [m] (0: off)
    double converterLimit = 3.8;     ///< their saturation [m] (0: none)
    PhysicalPart physical;           ///< the specimen's own keys (not seismic.*): set by the caller

    static const ParamList<SeismicParams>& params();
    /// Reads the keys and checks that a file is named when one is chosen.
    static SeismicParams fromConfig(const Config& cfg);
    /// The scaled ground motion the keys name (a file read here).
    GroundMotion groundMotion() const;
    /// The frame the keys name, partitioned with `physical`.
    FramePartition frame() const;
};
std::vector<ParamSpec> seismicParameterSpecs();

/// The shipped files by name (generated from studies/benchmark/).
std::vector<std::pair<std::string_view, std::string_view>> shippedBenchmarkFiles();
/// One shipped file's text; std::logic_error if it is not shipped.
std::string_view shippedBenchmarkFile(std::string_view name);

}  // namespace vrths
