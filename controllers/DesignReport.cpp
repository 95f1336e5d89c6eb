#include "DesignReport.h"

#include "DobController.h"
#include "DrcController.h"
#include "OuterLoop.h"

namespace vrths {

namespace {

/// [[re, im], ...]
nlohmann::ordered_json complexListJson(const std::vector<Complex>& v) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const Complex& z : v) a.push_back({z.real(), z.imag()});
    return a;
}

/// Rows: [[m00, m01, ...], ...]
nlohmann::ordered_json matrixJson(const Eigen::MatrixXd& m) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
        nlohmann::ordered_json row = nlohmann::ordered_json::array();
        for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
        a.push_back(row);
    }
    return a;
}

std::vector<double> toVector(const Eigen::MatrixXd& m) {
    return std::vector<double>(m.data(), m.data() + m.size());
}

JsonObject filterJson(const DiscreteTransferFunction& f) {
    JsonObject o;
    o.set("numerator_zinv", f.numerator()).set("denominator_zinv", f.denominator());
    return o;
}

JsonObject outerLoopJson(const OuterLoop& loop) {
    const OuterLoopDesign& d = loop.design();
    const KalmanDesign& k = loop.kalmanDesign();
    JsonObject o;
    o.set("Ts_s", loop.discreteModel().Ts);
    o.set("Phi", matrixJson(loop.discreteModel().Phi));
    o.set("Gamma", toVector(loop.discreteModel().Gamma));
    o.set("poles_s_rad_per_s", complexListJson(d.sPoles));
    o.set("poles_z_requested", complexListJson(d.zPoles));
    o.set("poles_z_achieved", complexListJson(loop.closedLoopPoles()));
    o.set("Kf", toVector(d.Kf)).set("K0", d.K0);
    JsonObject kj;
    kj.set("measures_acceleration", loop.settings().useAcceleration);
    kj.set("process_noise_rms_m", loop.settings().processNoiseRms);
    kj.set("displacement_noise_rms_m", loop.settings().displacementNoiseRms);
    if (loop.settings().useAcceleration)
        kj.set("acceleration_noise_rms_m_per_s2", loop.settings().accelerationNoiseRms);
    kj.set("gain_M", matrixJson(k.M));
    kj.set("covariance_P", matrixJson(k.P));
    kj.set("riccati_iterations", long(k.iterations));
    kj.set("estimator_poles_z", complexListJson(loop.estimatorPoles()));
    o.set("kalman", kj);
    return o;
}

/// The headline design numbers at the top level (the names users script
/// against): Ts, Phi, Gamma, Kf, K0, kalman_gain, and the achieved
/// closed-loop poles in z and in s (s = ln z / Ts).
void setHeadline(JsonObject& o, const OuterLoop& loop) {
    const double Ts = loop.discreteModel().Ts;
    o.set("Ts", Ts);
    o.set("Phi", matrixJson(loop.discreteModel().Phi));
    o.set("Gamma", toVector(loop.discreteModel().Gamma));
    o.set("Kf", toVector(loop.design().Kf)).set("K0", loop.design().K0);
    o.set("kalman_gain", matrixJson(loop.kalmanDesign().M));
    const std::vector<Complex> z = loop.closedLoopPoles();
    std::vector<Complex> sp;
    for (const Complex& zi : z) sp.push_back(std::log(zi) / Ts);
    o.set("closed_loop_poles_z", complexListJson(z));
    o.set("closed_loop_poles_s", complexListJson(sp));
}

}  // namespace

JsonObject designReport(const std::string& name, const ControllerContext& ctx) {
    JsonObject o;
    o.set("controller", name);
    if (name == "outer") {
        const OuterController c(ctx);
        setHeadline(o, c.loop());
        o.set("outer_loop", outerLoopJson(c.loop()));
    } else if (name == "drc") {
        const DrcController c(ctx);
        setHeadline(o, c.loop());
        o.set("outer_loop", outerLoopJson(c.loop()));
        JsonObject comp = filterJson(c.compensator().filter());
        const double T = effectiveConfig(ctx.config).getReal("drc.filter_time_constant");
        comp.set("filter_time_constant_s", T);
        comp.set("max_reference_frequency_hz", DisturbanceCompensator::maxFrequencyForFilter(T));
        comp.set("continuous_numerator_s", c.compensator().continuousNumerator());
        comp.set("continuous_denominator_s", c.compensator().continuousDenominator());
        o.set("compensator", comp);
    } else if (name == "dob") {
        const DobController c(ctx);
        setHeadline(o, c.loop());
        o.set("outer_loop", outerLoopJson(c.loop()));
        JsonObject obs;
        obs.set("cutoff_hz", effectiveConfig(ctx.config).getReal("dob.cutoff_hz"));
        obs.set("y_filter", filterJson(c.observer().yFilter()));
        obs.set("u_path", "P_n as the ZOH model Phi, Gamma of outer_loop (exact nominal cancellation)");
        o.set("observer", obs);
    } else {
        ControllerRegistry::instance().create(name, ctx);  // validates the name
        o.set("note", "no model-based design");
    }
    return o;
}

}  // namespace vrths
