#include "Pareto.h"

#include <chrono>
#include <cmath>

#include "Run.h"
#include "controllers/LoopAnalysis.h"
#include "controllers/loop/Interrupt.h"
#include "models/Files.h"
#include "models/Numbers.h"

namespace vrths {

namespace {

// pareto.json is a JsonObject: its non-finite numbers are written as null.
using J = nlohmann::ordered_json;

J pointJson(const FrontPoint& p) {
    J tuned = J::object();
    for (const auto& [k, v] : p.row.tuned) tuned[k] = v;
    return {{"bound", p.bound},
            {"noise_bound", p.noiseBound},
            {"command_noise_rms", p.commandNoise},
            {"phase_margin_deg", p.phaseMarginDeg},
            {"nominal", p.row.nominal},
            {"held_out_median", p.row.heldOutMedian},
            {"held_out_p95", p.row.heldOutP95},
            {"held_out_trips", p.row.heldOutTrips},
            {"dominated", p.dominated},
            {"active", p.row.active},
            {"tuned", tuned}};
}

}  // namespace

long frontEvaluations(const TuneOptions& o, size_t controllers, int points) {
    return long(controllers) * (points + 1) * o.budget;
}

ParetoResult traceFronts(const Config& cfg, const std::vector<std::string>& controllers, const TuneOptions& o,
                         int points, long heldOut, double phaseMarginBound, const std::string& dir,
                         const std::function<void(const std::string&)>& progress,
                         const TuneProgress& evaluations) {
    if (points < 2 || points > 12)
        throw ConfigError("pareto", std::to_string(points), "expected 2 to 12 points");
    parseInteger("held-out", std::to_string(heldOut), 1, kMaxHeldOutPlants);
    const auto t0 = std::chrono::steady_clock::now();
    ParetoResult res;
    res.runCase = o.runCase;
    res.objective = objectiveName(o, o.runCase);
    res.metric = objectiveMetric(res.objective, o.runCase);
    res.heldOut = heldOut;
    res.budget = o.budget;
    res.phaseMarginBound = phaseMarginBound;
    if (!dir.empty()) prepareOutputDir(dir);
    const auto say = [&](const std::string& text) {
        if (progress) progress(text);
    };
    const auto subdir = [&](const std::string& name, const std::string& label) {
        return dir.empty() ? std::string() : dir + "/" + name + "_" + label;
    };
    // Each tuning's evaluations counted on from the tunings before it (read
    // by the tuning's threads, moved on between tunings).
    const long total = frontEvaluations(o, controllers.size(), points);
    long before = 0;
    const TuneProgress counted = [&](long done, long, double best) {
        if (evaluations) evaluations(before + done, total, best);
    };
    // The tuning of one controller under extra constraints, its best measured.
    const auto point = [&](const Config& base, const std::vector<TuneConstraint>& extra,
                           const std::string& d) {
        TuneOptions to = o;
        to.constraints.insert(to.constraints.end(), extra.begin(), extra.end());
        RunOutput out;
        out.dir = d;
        const TuneResult t = runTune(base, {}, to, out, counted);
        before += o.budget;
        FrontPoint p;
        if (!extra.empty()) p.bound = extra.back().text;
        p.row.active = t.active;
        if (t.best < 0) return p;
        p.row = tunedRowOf(t, p.bound.empty() ? "tuned" : p.bound);
        p.row.controller = base.getString("controller");
        measureTunedRow(p.row, o.runCase, res.metric, heldOut, res.heldOutFirst, o.workers);
        const Case c(o.runCase, t.bestConfig, o.runCase == CaseCommand::Vbi);
        // As a run's metrics.json has it: only of a nominal run that ended ok.
        if (std::isfinite(p.row.nominal)) p.commandNoise = designNoiseOf(c);
        p.phaseMarginDeg = designMarginsOf(c).phaseDeg;
        return p;
    };

    // 1. Every controller unconstrained: the noisiest end of the fronts.
    double noiseMax = 0;
    for (const std::string& name : controllers) {
        Config base = cfg;
        base.set("controller", name);
        ParetoFront f;
        f.controller = name;
        f.points.push_back(point(base, {}, subdir(name, "0")));
        f.points.back().noiseBound = INFINITY;
        if (std::isfinite(f.points.back().commandNoise))
            noiseMax = std::max(noiseMax, f.points.back().commandNoise);
        say(name + ": unconstrained, command noise " + formatTable(f.points.back().commandNoise) + " m");
        res.fronts.push_back(std::move(f));
        if (interruptSignal()) break;
    }
    res.noiseBounds.push_back(INFINITY);
    for (int i = 1; i < points; ++i) {  // three significant digits: bounds a user can type again
        const double eps = noiseMax * std::pow(10.0, -double(i) / (points - 1));
        res.noiseBounds.push_back(roundSignificant(eps, 3));
    }

    // 2. The same noise bounds for every controller, then the margin bound.
    for (ParetoFront& f : res.fronts) {
        Config base = cfg;
        base.set("controller", f.controller);
        for (int i = 1; i < points && !interruptSignal(); ++i) {
            const std::string bound = "command_noise_rms<=" + formatExact(res.noiseBounds[size_t(i)]);
            f.points.push_back(
                point(base, {TuneConstraint::parse(bound)}, subdir(f.controller, std::to_string(i))));
            f.points.back().noiseBound = res.noiseBounds[size_t(i)];
            say(f.controller + ": " + bound + " -> " + res.objective + " " +
                formatTable(f.points.back().row.nominal));
        }
        if (interruptSignal()) break;
        const std::string margin = "phase_margin_deg>=" + formatExact(phaseMarginBound);
        f.equalMargin = point(base, {TuneConstraint::parse(margin)}, subdir(f.controller, "margin"));
        say(f.controller + ": " + margin + " -> " + res.objective + " " +
            formatTable(f.equalMargin.row.nominal));
        for (FrontPoint& p : f.points)
            for (const FrontPoint& q : f.points)
                if (&p != &q && q.commandNoise < p.commandNoise && q.row.nominal < p.row.nominal)
                    p.dominated = true;
    }
    res.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    J j = J::object();
    j["command"] = "pareto";
    j["case"] = commandName(o.runCase);
    j["objective"] = res.objective;
    j["metric"] = res.metric;
    j["budget"] = o.budget;
    j["held_out"] = heldOut;
    j["held_out_first"] = res.heldOutFirst;
    j["noise_bounds"] = res.noiseBounds;
    j["phase_margin_bound_deg"] = phaseMarginBound;
    J fronts = J::array();
    for (const ParetoFront& f : res.fronts) {
        J pts = J::array();
        for (const FrontPoint& p : f.points) pts.push_back(pointJson(p));
        fronts.push_back(
            {{"controller", f.controller}, {"points", pts}, {"equal_margin", pointJson(f.equalMargin)}});
    }
    j["fronts"] = fronts;
    j["wall_time_s"] = res.wallSeconds;
    res.json = JsonObject(j);
    if (!dir.empty()) {
        res.json.write(dir + "/pareto.json");
        std::string csv =
            "controller,bound,noise_bound,command_noise_rms,phase_margin_deg,nominal,held_out_median,"
            "held_out_p95,held_out_trips,dominated\n";
        for (const ParetoFront& f : res.fronts) {
            for (const FrontPoint* p : f.rows())
                csv += f.controller + "," + (p->bound.empty() ? "none" : p->bound) + "," +
                       formatTable(p->noiseBound) + "," + formatTable(p->commandNoise) + "," +
                       formatTable(p->phaseMarginDeg) + "," + formatTable(p->row.nominal) + "," +
                       formatTable(p->row.heldOutMedian) + "," + formatTable(p->row.heldOutP95) + "," +
                       std::to_string(p->row.heldOutTrips) + "," + (p->dominated ? "1" : "0") + "\n";
        }
        writeFileAtomically(dir + "/pareto.csv", csv);
    }
    return res;
}

}  // namespace vrths
