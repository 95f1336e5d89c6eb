// The Python module's configurations: vrths.Config by dotted key, the
// configuration of a call (a Config, a dict, an INI path) with keyword
// overrides, vrths.keys().

#include "Module.h"
#include "models/Parameters.h"

namespace vrths::python {

namespace {

constexpr NamedValue<ParamType> kTypeNames[] = {{ParamType::Real, "real"},
                                                {ParamType::Int, "int"},
                                                {ParamType::RealList, "real list"},
                                                {ParamType::Choice, "choice"},
                                                {ParamType::Text, "text"}};

}  // namespace

py::object parseJson(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

std::string resolveKey(const std::string& name) {
    if (findParameter(name)) return name;
    std::vector<std::string> found;
    for (size_t i = 0; i < name.size(); ++i)
        if (name[i] == '_') {
            std::string k = name;
            k[i] = '.';
            if (findParameter(k)) found.push_back(k);
        }
    if (found.size() == 1) return found[0];
    if (found.size() > 1)
        throw ConfigError("ambiguous key '" + name + "' (" + found[0] + " or " + found[1] + ")");
    throw unknownKeyError(name, " (vrths.Config().keys() lists them)");
}

std::string formatValue(const std::string& key, py::handle value) {
    if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "on" : "off";
    if (py::isinstance<py::str>(value)) return value.cast<std::string>();
    if (py::isinstance<py::int_>(value)) return py::str(value).cast<std::string>();
    // The exact format (models/Numbers.h): the text config.ini would hold, reading back as this double.
    if (py::isinstance<py::float_>(value)) return formatExact(value.cast<double>());
    if (py::hasattr(value, "__fspath__")) return py::str(value).cast<std::string>();
    if (py::isinstance<py::sequence>(value) || py::hasattr(value, "tolist")) {
        py::object seq =
            py::hasattr(value, "tolist") ? value.attr("tolist")() : py::reinterpret_borrow<py::object>(value);
        if (!py::isinstance<py::sequence>(seq)) return formatValue(key, seq);  // a NumPy scalar
        std::string s;
        for (py::handle v : seq) s += (s.empty() ? "" : ",") + formatValue(key, v);
        return s;
    }
    return py::str(value).cast<std::string>();
}

void setKey(ConfigValues& c, const std::string& name, py::handle value) {
    const std::string key = resolveKey(name);
    c.cfg.set(key, formatValue(key, value));
    c.given.insert(key);
}

py::object typedValue(const Config& cfg, const std::string& key) {
    const ParamSpec* spec = findParameter(key);
    if (!spec || !cfg.has(key)) throw py::key_error(key);
    switch (spec->type) {
        case ParamType::Real:  // `auto` where the key takes it (table.scale) stays a string
            if (cfg.getString(key) == "auto") return py::str("auto");
            return py::float_(cfg.getReal(key));
        case ParamType::Int:
            return py::int_(cfg.getInt(key));
        case ParamType::RealList:
            return py::cast(cfg.getRealList(key));
        default:
            return py::str(cfg.getString(key));
    }
}

ConfigValues makeConfig(py::object config, const py::dict& overrides) {
    ConfigValues c;
    if (!config.is_none()) {
        if (py::isinstance<ConfigValues>(config))
            c = config.cast<ConfigValues>();
        else if (py::isinstance<py::dict>(config))
            for (auto item : config.cast<py::dict>()) setKey(c, py::str(item.first), item.second);
        else if (py::isinstance<py::str>(config) || py::hasattr(config, "__fspath__")) {
            const std::string path = py::str(config);
            applyIniFile(path, c.cfg);
            for (const auto& [key, value] : c.cfg.values())  // the file's keys count as given
                if (value != findParameter(key)->defaultValue) c.given.insert(key);
        } else
            throw py::type_error("config must be a vrths.Config, a dict, an INI file path or None");
    }
    for (auto item : overrides) setKey(c, py::str(item.first), item.second);
    return c;
}

const char* const kRunKwargsDoc = R"(
Keyword overrides set configuration keys by dotted name (**{"table.kp": 0.25});
a name without dots may stand for one with '_' in place of exactly one '.' when
that is unambiguous (chirp_duration=2 -> chirp.duration). Values: numbers,
strings, booleans (on/off keys) and sequences (list keys).)";

void bindConfig(py::module_& m) {
    py::class_<ConfigValues>(m, "Config",
                             R"(The configuration of a run: every key of `vrths config` by its dotted name.

  cfg = vrths.Config(**{"table.kp": 0.25}, engine="reference")
  cfg["chirp.duration"] = 2; cfg["chirp.duration"] -> 2.0
  vrths.Config.from_ini("run.ini"); cfg.to_ini(); cfg.save("run.ini")

Values read back typed (float, int, list of float, str); they are stored as the
CLI stores them, so a Config runs exactly as the same keys on the command line.)")
        .def(py::init([](py::kwargs kw) { return makeConfig(py::none(), kw); }),
             "All keys at their defaults, the keyword arguments set on top.")
        .def_static(
            "from_ini", [](py::object path, py::kwargs kw) { return makeConfig(py::str(path), kw); },
            py::arg("path"),
            "A configuration read from an INI file (as `vrths --config FILE`), keywords on top.")
        .def_static(
            "from_ini_text",
            [](const std::string& text) {
                ConfigValues c;
                applyIni(text, c.cfg);
                return c;
            },
            py::arg("text"), "A configuration from INI text.")
        .def(
            "to_ini", [](const ConfigValues& c) { return c.cfg.toIni(); },
            "The configuration as INI text (config.ini).")
        .def(
            "save",
            [](const ConfigValues& c, py::object path) {
                py::module_::import("pathlib").attr("Path")(path).attr("write_text")(c.cfg.toIni());
            },
            py::arg("path"), "Writes to_ini() to path.")
        .def("__getitem__",
             [](const ConfigValues& c, const std::string& key) { return typedValue(c.cfg, resolveKey(key)); })
        .def("__setitem__", [](ConfigValues& c, const std::string& key, py::object v) { setKey(c, key, v); })
        .def("__contains__",
             [](const ConfigValues& c, const std::string& key) { return findParameter(key) != nullptr; })
        .def("__iter__",
             [](const ConfigValues& c) { return py::iter(py::cast(c.cfg.values()).attr("keys")()); })
        .def("__len__", [](const ConfigValues& c) { return c.cfg.values().size(); })
        .def("__eq__",
             [](const ConfigValues& a, const ConfigValues& b) { return a.cfg.values() == b.cfg.values(); })
        .def(
            "get",
            [](const ConfigValues& c, const std::string& key, py::object dflt) {
                return findParameter(key) ? typedValue(c.cfg, key) : dflt;
            },
            py::arg("key"), py::arg("default") = py::none())
        .def(
            "get_string",
            [](const ConfigValues& c, const std::string& key) { return c.cfg.getString(resolveKey(key)); },
            "The value as stored (the text the CLI would take).")
        .def(
            "update",
            [](ConfigValues& c, py::kwargs kw) {
                for (auto item : kw) setKey(c, py::str(item.first), item.second);
            },
            "Sets keys from keyword arguments (dotted names via **{...}).")
        .def("keys", [](const ConfigValues& c) { return py::cast(c.cfg.values()).attr("keys")(); })
        .def("items",
             [](const ConfigValues& c) {
                 py::list l;
                 for (const auto& [k, v] : c.cfg.values()) l.append(py::make_tuple(k, typedValue(c.cfg, k)));
                 return l;
             })
        .def(
            "to_dict", [](const ConfigValues& c) { return c.cfg.values(); }, "{key: value as stored (str)}.")
        .def("copy", [](const ConfigValues& c) { return c; })
        .def_static(
            "spec",
            [](const std::string& key) {
                const ParamSpec* s = findParameter(resolveKey(key));
                py::dict d;
                d["key"] = s->key;
                d["type"] = nameOf(kTypeNames, s->type);
                d["default"] = s->defaultValue;
                d["unit"] = s->unit;
                d["help"] = s->help;
                d["choices"] = s->choices;
                return d;
            },
            py::arg("key"), "The declaration of a key: type, default, unit, help, choices.")
        .def("__repr__", [](const ConfigValues& c) {
            std::string s = "vrths.Config(";
            bool first = true;
            for (const auto& [k, v] : c.cfg.values())
                if (v != findParameter(k)->defaultValue) {
                    s += (first ? "" : ", ") + k + "=" + v;
                    first = false;
                }
            return s + ")";
        });
}

void bindKeys(py::module_& m) {
    m.def(
        "keys",
        [] {
            std::vector<std::string> k;
            for (const auto& s : parameterSpecs()) k.push_back(s.key);
            return k;
        },
        "Every configuration key, in declaration order.");
}

}  // namespace vrths::python
