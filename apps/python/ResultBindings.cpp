// A run's results in Python: vrths.Result (status, metrics, stop record)
// and vrths.Series, its time series as read-only NumPy arrays.

#include "Module.h"
#include "apps/runs/ExitStatus.h"

namespace vrths::python {

namespace {

py::object stopDict(const std::optional<LoopStop>& stop) {
    if (!stop) return py::none();
    py::dict d;
    d["status"] = statusName(stop->status);
    d["reason"] = stop->reason;
    d["quantity"] = stop->quantity;
    d["sample"] = stop->sample;
    d["time_s"] = stop->time;
    d["value"] = stop->value;
    d["threshold"] = stop->threshold;
    d["message"] = stop->message;
    return d;
}

std::shared_ptr<const TimeSeries> shareSeries(TimeSeries&& ts) {
    return std::make_shared<const TimeSeries>(std::move(ts));
}

}  // namespace

py::array_t<double> Series::get(const std::string& name) {
    if (m_cache.contains(name)) return m_cache[py::str(name)].cast<py::array_t<double>>();
    const int col = m_ts->column(name);
    if (col < 0) throw py::key_error(name);
    py::array_t<double> a(py::ssize_t(m_ts->rows()));
    auto w = a.mutable_unchecked<1>();
    for (size_t r = 0; r < m_ts->rows(); ++r) w(py::ssize_t(r)) = m_ts->at(r, col);
    a.attr("setflags")(py::arg("write") = false);  // shared by every access
    m_cache[py::str(name)] = a;
    return a;
}

py::dict Series::toDict() {
    py::dict d;
    for (const auto& c : m_ts->columns()) d[py::str(c)] = get(c);
    return d;
}

Result::Result(RunResult&& r)
    : command(r.command),
      status(statusName(r.status)),
      runStatus(r.status),
      message(r.message),
      warnings(r.warnings),
      series(shareSeries(std::move(r.run.series))),
      stop(stopDict(r.run.stop)),
      metrics(parseJson(r.metrics.str())) {
    if (r.standard) standard = py::cast(Series(shareSeries(std::move(r.standard->series))));
    const py::dict m = metrics;
    if (m.contains("benchmark")) benchmark = m["benchmark"];
    if (m.contains("seismic")) seismic = m["seismic"];
}

py::array_t<double> numpyArray(const std::vector<double>& v) {
    return py::array_t<double>(py::ssize_t(v.size()), v.data());
}

void bindResults(py::module_& m) {
    py::class_<Series>(m, "Series",
                       "A run's time series: {column: read-only NumPy array} (timeseries.csv's columns).")
        .def("__getitem__", &Series::get)
        .def("__contains__", &Series::contains)
        .def("__len__", [](const Series& s) { return s.columns().size(); })
        .def("__iter__", [](const Series& s) { return py::iter(py::cast(s.columns())); })
        .def("keys", &Series::columns)
        .def_property_readonly("columns", &Series::columns)
        .def_property_readonly("rows", &Series::rows, "number of samples")
        .def("to_dict", &Series::toDict)
        .def("__repr__", [](const Series& s) {
            return "<vrths.Series " + std::to_string(s.rows()) + " rows x " +
                   std::to_string(s.columns().size()) + " columns>";
        });

    py::class_<Result>(m, "Result", py::dynamic_attr(), R"(A finished run.

  status    'ok' | 'interlock' | 'interrupted' (a sweep's case also 'bad-input', 'error');
            message says why when not ok
  series    {column: NumPy array}, the columns of timeseries.csv; r['x_table'] too
  columns   the column names
  metrics   dict, the fields of metrics.json
  stop      the stop record (dict: status, reason, quantity, sample, time_s, value,
            threshold, message) or None
  standard  the standard model's Series of a vbi run with compare_standard, else None
  benchmark a seismic run's criteria {J1 .. J9} (metrics.json "benchmark"), else None
  seismic   a seismic run's case (metrics.json "seismic": record, partition, ...), else None)")
        .def_readonly("command", &Result::command)
        .def_readonly("status", &Result::status)
        .def_readonly("message", &Result::message)
        .def_readonly("warnings", &Result::warnings)
        .def_property_readonly(
            "series", [](Result& r) -> Series& { return r.series; },
            py::return_value_policy::reference_internal)
        .def_property_readonly("columns", [](const Result& r) { return r.series.columns(); })
        .def_readonly("metrics", &Result::metrics)
        .def_readonly("stop", &Result::stop)
        .def_readonly("standard", &Result::standard)
        .def_readonly("benchmark", &Result::benchmark)
        .def_readonly("seismic", &Result::seismic)
        .def_property_readonly(
            "exit_status", [](const Result& r) { return int(exitStatusFor(r.runStatus)); },
            "the CLI's exit status for this result")
        .def("__getitem__", [](Result& r, const std::string& name) { return r.series.get(name); })
        .def("__contains__", [](const Result& r, const std::string& name) { return r.series.contains(name); })
        .def("__repr__", [](const Result& r) {
            return "<vrths.Result " + r.command + " " + r.status + ", " + std::to_string(r.series.rows()) +
                   " samples>";
        });
    // Results of a sweep carry their axis values; other attributes stay read-only.
    py::setattr(m.attr("Result"), "parameters", py::none());
}

}  // namespace vrths::python
