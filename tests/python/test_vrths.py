"""The Python module against the CLI and against itself (python3 -m pytest -q tests/python)."""
import json
import os
import pathlib
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import vrths

# Short reference-engine chirps keep the suite fast; the Simbody engine gets
# shorter ones still.
SHORT = {"engine": "reference", "chirp.duration": 2}
ENGINES = [("reference", 2), ("simbody", 0.5)]


def cli(binary, *args, check=True):
    p = subprocess.run([binary, *map(str, args)], capture_output=True, text=True)
    if check:
        assert p.returncode == 0, p.stderr
    return p


def load_metrics(d):
    return json.loads((pathlib.Path(d) / "metrics.json").read_text())


# --- configuration -------------------------------------------------------------------


def test_config_has_every_key_of_vrths_config(binary):
    assert vrths.Config().to_ini() == cli(binary, "config").stdout


def test_config_get_set_types():
    cfg = vrths.Config(**{"table.kp": 0.25}, engine="reference")
    assert cfg["table.kp"] == 0.25 and isinstance(cfg["table.kp"], float)
    assert cfg["engine"] == "reference"
    cfg["chirp.duration"] = 3
    assert cfg["chirp.duration"] == 3.0
    cfg["run.seed"] = 7
    assert cfg["run.seed"] == 7 and isinstance(cfg["run.seed"], int)
    cfg["sensors.noise"] = False
    assert cfg["sensors.noise"] == "off"
    assert "table.kp" in cfg and "table.nope" not in cfg
    assert len(cfg.keys()) == len(vrths.keys()) == len(cfg)
    assert cfg.get_string("table.kp") == "0.25"
    assert vrths.Config.spec("table.kp")["unit"]
    # '_' for '.' where only one key fits
    assert vrths.Config(chirp_duration=4)["chirp.duration"] == 4.0


def test_config_ini_round_trip(tmp_path, binary):
    cfg = vrths.Config(**{"table.kp": 0.3, "chirp.duration": 1.5}, controller="drc")
    path = tmp_path / "run.ini"
    cfg.save(path)
    back = vrths.Config.from_ini(path)
    assert back == cfg and back["table.kp"] == 0.3
    assert vrths.Config.from_ini_text(cfg.to_ini()) == cfg
    # the CLI reads what Python writes, and the reverse
    out = tmp_path / "cli"
    cli(binary, "chirp", "--engine", "reference", "--config", path, "--out", out)
    assert vrths.Config.from_ini(out / "config.ini") == vrths.Config(
        **{"table.kp": 0.3, "chirp.duration": 1.5}, controller="drc", engine="reference")


def test_bad_ini_raises(tmp_path):
    bad = tmp_path / "bad.ini"
    bad.write_text("[table]\nnope = 1\n")
    with pytest.raises(ValueError, match="table.nope"):
        vrths.Config.from_ini(bad)
    bad.write_text("[table]\nkp = -1\n")
    with pytest.raises(ValueError, match="table.kp"):
        vrths.Config.from_ini(bad)
    with pytest.raises(ValueError, match="config"):
        vrths.Config.from_ini(tmp_path / "missing.ini")


@pytest.mark.parametrize("args,overrides,key", [
    (["--table.kp", "-1"], {"table.kp": -1}, "table.kp"),
    (["--chirp.duration", "abc"], {"chirp.duration": "abc"}, "chirp.duration"),
    (["--controller", "nope"], {"controller": "nope"}, "controller"),
    (["--engine", "fast"], {"engine": "fast"}, "engine"),
])
def test_bad_input_raises_value_error_with_the_cli_message(binary, args, overrides, key):
    p = cli(binary, "chirp", *args, check=False)
    assert p.returncode == 2
    with pytest.raises(ValueError) as e:
        vrths.chirp(**overrides)
    assert key in str(e.value)
    assert p.stderr.strip() == "vrths: " + str(e.value)


def test_unknown_and_ambiguous_keys_raise():
    with pytest.raises(ValueError, match="table.nope"):
        vrths.chirp(**{"table.nope": 1})
    with pytest.raises(ValueError, match="unknown key 'tablekp'"):
        vrths.Config(tablekp=1)
    # A mistyped key gets the CLI's suggestion, by item and by keyword.
    cfg = vrths.Config()
    with pytest.raises(ValueError, match="unknown key 'controler'.*did you mean 'controller'"):
        cfg["controler"] = "drc"
    with pytest.raises(ValueError, match="did you mean 'controller'"):
        vrths.chirp(controler="drc")


# --- runs equal the CLI's ------------------------------------------------------------------


@pytest.mark.parametrize("engine,duration", ENGINES)
@pytest.mark.parametrize("controller", ["drc", "outer"])
def test_chirp_equals_cli_bit_for_bit(tmp_path, binary, engine, duration, controller):
    d_cli, d_py = tmp_path / "cli", tmp_path / "py"
    cli(binary, "chirp", "--controller", controller, "--engine", engine, "--chirp.duration", duration, "--out", d_cli)
    r = vrths.chirp(controller=controller, engine=engine, out=d_py, **{"chirp.duration": duration})
    assert r.status == "ok"
    for f in ("timeseries.csv", "config.ini"):
        assert (d_py / f).read_bytes() == (d_cli / f).read_bytes(), f
    m_cli = load_metrics(d_cli)
    assert r.metrics["J2_nrms_percent"] == m_cli["J2_nrms_percent"]
    assert load_metrics(d_py)["J2_nrms_percent"] == m_cli["J2_nrms_percent"]
    # metrics.json: the same fields and values (but the wall-clock ones)
    timing = {"wall_time_s", "real_time_factor"}
    assert {k: v for k, v in r.metrics.items() if k not in timing} == \
        {k: v for k, v in m_cli.items() if k not in timing}
    # the in-memory series is what the CSV holds (%.10g)
    header = (d_cli / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert r.columns == header
    csv = np.loadtxt(d_cli / "timeseries.csv", delimiter=",", skiprows=1)
    for i, c in enumerate(header):
        np.testing.assert_allclose(r[c], csv[:, i], rtol=1e-9, atol=1e-300)
    assert r.series["x_table"] is r.series["x_table"]  # made once


def test_vbi_equals_cli_with_standard(tmp_path, binary):
    args = {"engine": "reference", "controller": "drc", "run.speed_kmh": 300}
    d_cli, d_py = tmp_path / "cli", tmp_path / "py"
    cli(binary, "vbi", "--compare-standard", *[x for k, v in args.items() for x in ("--" + k, v)], "--out", d_cli)
    r = vrths.vbi(compare_standard=True, out=d_py, **args)
    assert r.status == "ok" and r.standard is not None
    for f in ("timeseries.csv", "standard/timeseries.csv", "config.ini"):
        assert (d_py / f).read_bytes() == (d_cli / f).read_bytes(), f
    m = load_metrics(d_cli)
    assert r.metrics["wheelset_nrms_error_percent"] == m["wheelset_nrms_error_percent"]
    assert "midspan_1" in r.columns and r.standard.rows == r.series.rows


def test_example_of_the_issue_prints_the_cli_J2(binary, tmp_path):
    cli(binary, "chirp", "--controller", "drc", "--engine", "reference", "--out", tmp_path)
    code = "import vrths; r = vrths.chirp(controller='drc', engine='reference'); print(r.metrics['J2_nrms_percent'])"
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert float(p.stdout) == load_metrics(tmp_path)["J2_nrms_percent"]


# --- controllers and references written in Python ---------------------------------------


class NoneLaw:
    """u = x_ref: the built-in `none`."""

    def update(self, x_ref, y):
        return x_ref


class Lead:
    """u = x_ref + T dx_ref/dt + Kp (x_ref - x_table): a lead on the reference, proportional feedback."""

    def __init__(self, t_lead=0.05, kp=2.0):
        self.t_lead, self.kp = t_lead, kp

    def start(self, info):
        self.ts, self.previous = info["Ts"], None

    def update(self, x_ref, y):
        rate = 0.0 if self.previous is None else (x_ref - self.previous) / self.ts
        self.previous = x_ref
        self.e = x_ref - y.x_table
        return x_ref + self.t_lead * rate + self.kp * self.e

    def signals(self):
        return {"lead_error": self.e}


@pytest.mark.parametrize("engine,duration", ENGINES)
def test_python_none_equals_builtin_none(engine, duration):
    kw = {"engine": engine, "chirp.duration": duration}
    builtin = vrths.chirp(controller="none", **kw)
    py = vrths.chirp(controller=NoneLaw(), **kw)
    assert py.status == builtin.status == "ok"
    assert py.metrics["controller"] == "python:NoneLaw"
    assert py.columns == builtin.columns
    for c in builtin.columns:
        assert np.array_equal(py[c], builtin[c]), c
    assert py.metrics["J2_nrms_percent"] == builtin.metrics["J2_nrms_percent"]
    # a plain function works as well
    f = vrths.chirp(controller=lambda x_ref, y: x_ref, **kw)
    assert np.array_equal(f["x_table"], builtin["x_table"])
    assert f.metrics["controller"] == "python:<lambda>"


@pytest.mark.parametrize("engine,duration", ENGINES)
def test_python_lead_controller_tracks(engine, duration):
    # Bound. The uncompensated table (`none`, u = x_ref) lags like a first-order
    # system: its delay J1 is its time constant tau (~50 ms). The lead
    # T = tau cancels that pole to first order and the feedback Kp = 2 cuts
    # what remains by about 1/(1 + Kp) at low frequency, so the delay must
    # fall below a quarter of none's. Near the chirp's top (5 Hz), where the
    # oil column is no longer a first-order lag, the error is cut less than
    # 1/(1 + Kp) = 1/3: J2 must fall below half of none's.
    kw = {"engine": engine, "chirp.duration": duration}
    none = vrths.chirp(controller="none", **kw).metrics
    r = vrths.chirp(controller=Lead(), **kw)
    assert r.status == "ok", r.message
    assert r.metrics["controller"] == "python:Lead"
    assert "lead_error" in r.columns
    assert r.metrics["J1_delay_ms"] < 0.25 * none["J1_delay_ms"]
    assert r.metrics["J2_nrms_percent"] < 0.5 * none["J2_nrms_percent"]
    # one object, two runs: start() resets it, the run repeats exactly
    law = Lead()
    first, again = vrths.chirp(controller=law, **kw), vrths.chirp(controller=law, **kw)
    assert np.array_equal(again["x_table"], first["x_table"])
    assert np.array_equal(first["lead_error"], r["lead_error"])


def test_python_controller_on_vbi():
    kw = {"engine": "reference", "run.speed_kmh": 300}
    builtin = vrths.vbi(controller="none", **kw)
    py = vrths.vbi(controller=NoneLaw(), **kw)
    assert np.array_equal(py["x_table"], builtin["x_table"]) and py.status == "ok"


def test_a_python_controllers_exception_is_raised_with_its_traceback(tmp_path):
    class Faulty:
        def update(self, x_ref, y):
            if y.t >= 0.1:
                raise RuntimeError(f"lost the valve at t = {y.t:.3f}")
            return x_ref

    with pytest.raises(RuntimeError, match="lost the valve at t = 0.100") as e:
        vrths.chirp(controller=Faulty(), out=tmp_path, **SHORT)
    # the user's own frame is in the traceback, and a note says where the run stopped
    assert any(entry.name == "update" for entry in e.traceback)
    assert "vrths.chirp stopped at t = 0.1000 s (interlock controller.error)" in "".join(e.value.__notes__)
    # the run stopped there, its samples kept
    assert len((tmp_path / "timeseries.csv").read_text().splitlines()) == 1 + 101
    assert load_metrics(tmp_path)["interlock"]["limit"] == "controller.error"

    with pytest.raises(TypeError, match="python:<lambda>: update\\(\\) must return a number"):
        vrths.chirp(controller=lambda x, y: "not a number", **SHORT)
    # the next run is not affected
    assert vrths.chirp(controller=lambda x_ref, y: x_ref, **SHORT).status == "ok"


def test_a_python_controllers_signal_names_are_checked_like_keys(tmp_path):
    class Signals:
        def __init__(self, signals):
            self.signals_ = signals

        def update(self, x_ref, y):
            return x_ref

        def signals(self):
            return self.signals_

    # A recorded column's name, a comma, a quote, a blank or a name twice over
    # would break timeseries.csv: refused with the name before any row.
    for signals, name in [({"x_table": float("nan"), "a,b": 2}, "'x_table'"), ({"a,b": 2}, "'a,b'"),
                          ({'say "hi"': 1}, "'say \"hi\"'"), ({"u_cmd": 0}, "'u_cmd'")]:
        out = tmp_path / "refused"
        with pytest.raises(ValueError, match="controller signal " + name):
            vrths.chirp(controller=Signals(signals), out=out, **SHORT)
        assert not out.exists()
    class Reference:
        def reference(self, k, t, y):
            return 0.0

        def signals(self):
            return {"x_ref": 0.0}

    with pytest.raises(ValueError, match="reference signal 'x_ref'"):
        vrths.chirp(reference=Reference(), **SHORT)
    # a good name is a column, and vrths plot draws the run
    r = vrths.chirp(controller=Signals({"lead.error": 1.5}), out=tmp_path / "good", **SHORT)
    assert r.status == "ok" and np.all(r["lead.error"] == 1.5)
    header = (tmp_path / "good/timeseries.csv").read_text().splitlines()[0].split(",")
    assert header.count("lead.error") == 1 and len(header) == len(set(header)) == len(r.columns)


def test_a_keyboard_interrupt_a_python_controller_raises_is_its_own_exception(tmp_path):
    class Quits:
        def update(self, x_ref, y):
            if y.t >= 0.1:
                raise KeyboardInterrupt("the controller gives up")
            return x_ref

    with pytest.raises(KeyboardInterrupt, match="the controller gives up") as e:
        vrths.chirp(controller=Quits(), out=tmp_path, **SHORT)
    assert any(entry.name == "update" for entry in e.traceback)
    assert "(interlock controller.error)" in "".join(e.value.__notes__)
    assert load_metrics(tmp_path)["interlock"]["limit"] == "controller.error"
    # the SIGINT handler is Python's own again, and the next run is not stopped
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    assert vrths.chirp(controller=lambda x_ref, y: x_ref, **SHORT).status == "ok"


def test_python_reference():
    class Step:
        def reference(self, k, t, y):
            return 1e-3 if t >= 0.05 else 0.0

    r = vrths.chirp(controller="drc", reference=Step(), **SHORT)
    assert r.status == "ok" and r.metrics["reference"] == "python:Step"
    assert r["x_ref"][-1] == 1e-3
    assert abs(r["x_table"][-1] - 1e-3) < 1e-5  # drc settles on the step
    # the built-in chirp's reference as a callable of t gives the built-in's run
    chirp = vrths.chirp(controller="drc", **SHORT)
    ref = chirp["x_ref"]
    same = vrths.chirp(controller="drc", reference=lambda k, t, y: ref[k], **SHORT)
    assert np.array_equal(same["x_table"], chirp["x_table"])

    def broken(k, t, y):
        return 1 / 0

    with pytest.raises(ZeroDivisionError) as e:
        vrths.chirp(reference=broken, **SHORT)
    assert "(interlock reference.error)" in "".join(e.value.__notes__)
    with pytest.raises(ValueError, match="only a chirp case takes another reference"):
        vrths.vbi(engine="reference", reference=broken)


# --- interlocks, interrupts, threads -------------------------------------------------------


def test_interlock_returns_its_record(binary, tmp_path):
    r = vrths.chirp(controller="drc", out=tmp_path / "py", **SHORT, **{"limits.force": 1})
    assert r.status == "interlock" and r.exit_status == 3
    assert r.stop["reason"] == "limits.force" and r.stop["threshold"] == 1
    assert r.metrics["interlock"]["limit"] == "limits.force"
    assert r.series.rows == r.stop["sample"] + 1
    p = cli(binary, "chirp", "--controller", "drc", "--engine", "reference", "--chirp.duration", 2,
            "--limits.force", 1, "--out", tmp_path / "cli", check=False)
    assert p.returncode == 3
    assert (tmp_path / "py/timeseries.csv").read_bytes() == (tmp_path / "cli/timeseries.csv").read_bytes()
    assert load_metrics(tmp_path / "cli")["interlock"] == r.metrics["interlock"]


def interrupted_child(script):
    """A Python child running script, sent SIGINT 1 s after it prints "ready".
    The child takes SIGINT's default whatever this process inherited: a
    shell's background job starts with SIGINT ignored, which Python keeps."""
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         env=os.environ | {"PYTHONPATH": os.pathsep.join(sys.path)},
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    assert p.stdout.readline().strip() == "ready"
    time.sleep(1.0)
    p.send_signal(signal.SIGINT)
    return p


def test_ctrl_c_stops_a_run_as_interrupted_and_the_next_run_is_not_stopped():
    script = textwrap.dedent("""
        import sys, vrths
        slow = {"chirp.duration": 60, "reference.substeps": 500}  # seconds of wall time
        print("ready", flush=True)
        r = vrths.chirp(controller="drc", engine="reference", **slow)
        print(r.status, r.stop["reason"] if r.stop else "", r.series.rows, flush=True)
        r = vrths.chirp(controller="drc", engine="reference", **{"chirp.duration": 0.5})
        print(r.status, flush=True)
        class Slow:
            def update(self, x, y):
                return x
        r = vrths.chirp(controller=Slow(), engine="reference", **slow)
        print(r.status, flush=True)
    """)
    p = interrupted_child(script)
    first = p.stdout.readline().split()
    second = p.stdout.readline().strip()
    time.sleep(1.0)
    p.send_signal(signal.SIGINT)  # inside the Python controller this time
    third = p.stdout.readline().strip()
    _, err = p.communicate(timeout=60)
    assert p.returncode == 0, err
    assert first[:2] == ["interrupted", "SIGINT"] and 0 < int(first[2]) < 60 * 1000
    assert second == "ok"
    assert third == "interrupted"


def test_threads_run_cases_concurrently_with_the_same_results():
    kws = [dict(controller="drc", **SHORT, **{"run.seed": 3}),
           dict(controller="outer", **SHORT, **{"run.seed": 4, "sensors.noise": "on"})]
    sequential = [vrths.chirp(**kw) for kw in kws]
    results = [None, None]

    def run(i):
        results[i] = vrths.chirp(**kws[i])

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for s, r in zip(sequential, results):
        assert s.columns == r.columns
        for c in s.columns:
            assert np.array_equal(s[c], r[c]), c
        assert s.metrics["J2_nrms_percent"] == r.metrics["J2_nrms_percent"]


def test_a_run_releases_the_gil():
    done = threading.Event()
    result = []

    def run():
        result.append(vrths.chirp(controller="drc", engine="reference", **{"chirp.duration": 60}))
        done.set()

    t = threading.Thread(target=run)
    t.start()
    spins = 0
    while not done.is_set():  # Python runs here while the case runs
        spins += 1
    t.join()
    assert result[0].status == "ok"
    assert spins > 1000


# --- design, robustness, controllers, sweep, plug-ins ---------------------------------------


def test_design_equals_the_cli(binary):
    report = vrths.design(controller="drc")
    assert report == json.loads(cli(binary, "design", "--controller", "drc").stdout)
    with pytest.raises(ValueError, match="controller"):
        vrths.design(controller="standard")


def test_controllers_lists_the_cli_names(binary):
    names = [line.split()[0] for line in cli(binary, "controllers").stdout.splitlines()]
    assert list(vrths.controllers()) == names


def test_robustness(tmp_path, binary):
    r = vrths.robustness(samples=3, out=tmp_path / "py", controller="drc", **{"chirp.duration": 1})
    assert r["status"] == "ok" and r["draws"] == 3 and r["engine"] == "reference"
    assert len(r["table"]["J2_nrms_percent"]) == 3 and r["table"]["status"] == ["ok"] * 3
    assert set(r["rows"]) >= {"J1_delay_ms", "J2_nrms_percent", "J3_peak_percent"}
    cli(binary, "robustness", "--samples", 3, "--controller", "drc", "--chirp.duration", 1, "--out", tmp_path / "cli")
    assert (tmp_path / "py/robustness.csv").read_bytes() == (tmp_path / "cli/robustness.csv").read_bytes()


def test_sweep_equals_single_runs(tmp_path):
    axes = {"run.seed": [1, 2], "controller": ["outer", "drc"]}
    rs = vrths.sweep({"engine": "reference", "chirp.duration": 1, "sensors.noise": "on"}, axes, workers=2,
                     out=tmp_path, command="chirp")
    assert [r.parameters for r in rs] == [{"run.seed": s, "controller": c}
                                          for s in ("1", "2") for c in ("outer", "drc")]
    for i, r in enumerate(rs):
        single = vrths.chirp(engine="reference", **{"chirp.duration": 1, "sensors.noise": "on"},
                             controller=r.parameters["controller"], run_seed=int(r.parameters["run.seed"]))
        assert r.status == "ok"
        assert np.array_equal(r["x_table"], single["x_table"])
        assert (tmp_path / "cases" / f"{i:04d}" / "metrics.json").exists()
    bad = vrths.sweep({"engine": "reference", "chirp.duration": 1}, {"limits.force": [1, 70000]})
    assert [r.status for r in bad] == ["interlock", "ok"]


def test_sweep_linked_keys_follow_their_axis(binary, tmp_path):
    """linked= is a study file's [linked]: the same table as the CLI's sweep of that file."""
    study = tmp_path / "linked.ini"
    study.write_text("[base]\nengine = reference\nchirp.duration = 0.5\nsensors.noise = on\n"
                     "[axes]\ncontroller = outer,drc\n[linked]\nrun.seed = controller: 3,5\n"
                     "[sweep]\ncommand = chirp\n")
    cli(binary, "sweep", "--study", study, "--out", tmp_path / "cli", "--workers", 1)
    base = {"engine": "reference", "chirp.duration": 0.5, "sensors.noise": "on"}
    for linked in ({"run.seed": ("controller", [3, 5])}, {"run.seed": "controller: 3,5"}):
        out = tmp_path / ("py" + str(type(linked["run.seed"]).__name__))
        rs = vrths.sweep(base, {"controller": ["outer", "drc"]}, command="chirp", linked=linked, out=out)
        assert physics_table(out / "results.csv") == physics_table(tmp_path / "cli" / "results.csv")
        for r, seed in zip(rs, (3, 5)):  # each case's seed is its controller's
            single = vrths.chirp(base, controller=r.parameters["controller"], run_seed=seed)
            assert np.array_equal(r["x_table"], single["x_table"])
    with pytest.raises(ValueError, match="run.seed.*one per value of controller"):
        vrths.sweep(base, {"controller": ["outer", "drc"]}, command="chirp", linked={"run.seed": ("controller", [3])})
    with pytest.raises(ValueError, match="naming a listed axis"):
        vrths.sweep(base, {"controller": ["outer", "drc"]}, command="chirp", linked={"run.seed": ("tables", [3, 5])})


def timing_column(name):
    """The columns of results.csv that measure the machine (tests/SweepSupport.h's timingColumn)."""
    return "wall_time" in name or "real_time_factor" in name


def physics_table(path):
    """results.csv without its timing columns, one list per row."""
    rows = [line.split(",") for line in pathlib.Path(path).read_text().splitlines()]
    keep = [not timing_column(name) for name in rows[0]]
    return [[v for v, k in zip(row, keep) if k] for row in rows]


# 16 half-second chirps: two controllers, two noise seeds, the default force
# limit and 1 N (an interlock at once), a chirp its own run rejects (bad-input).
STUDY = """[base]
engine = reference
chirp.duration = 0.5
sensors.noise = on
[axes]
controller = outer,drc
run.seed = 1:2
limits.force = 70000,1
chirp.f1 = 5,0.05
[sweep]
command = chirp
"""


def test_sweep_of_a_study_equals_the_cli_sweep(binary, tmp_path):
    study = tmp_path / "study.ini"
    study.write_text(STUDY)
    cli(binary, "sweep", "--study", study, "--out", tmp_path / "cli", "--workers", 2)
    rs = vrths.sweep(study=study, out=tmp_path / "py", workers=2)
    table = physics_table(tmp_path / "cli" / "results.csv")
    assert len(table) == 17 and table[0][:6] == ["case", "controller", "run.seed", "limits.force", "chirp.f1",
                                                  "status"]
    assert {row[5] for row in table[1:]} == {"ok", "interlock", "bad-input"}
    assert physics_table(tmp_path / "py" / "results.csv") == table
    assert (tmp_path / "py" / "summary.md").read_text() == (tmp_path / "cli" / "summary.md").read_text()
    assert (tmp_path / "py" / "study.ini").read_text() == STUDY
    # the returned results are the table's rows, in case order
    assert [r.status for r in rs] == [row[5] for row in table[1:]]
    assert [r.parameters["controller"] for r in rs] == [row[1] for row in table[1:]]
    for i, r in enumerate(rs):
        case = f"cases/{i:04d}"
        assert (tmp_path / "py" / case / "case.ini").read_text() == (tmp_path / "cli" / case / "case.ini").read_text()
        if r.status == "ok":
            assert r.series.rows == 501
            assert r.metrics["J2_nrms_percent"] == load_metrics(tmp_path / "cli" / case)["J2_nrms_percent"]
    # the same cases as axes on a base configuration (the part of --config FILE)
    base = {"engine": "reference", "chirp.duration": 0.5, "sensors.noise": "on"}
    axes = {"controller": ["outer", "drc"], "run.seed": [1, 2], "limits.force": [70000, 1], "chirp.f1": [5, 0.05]}
    vrths.sweep(base, axes, command="chirp", out=tmp_path / "axes")
    assert physics_table(tmp_path / "axes" / "results.csv") == table


def test_sweep_runs_vbi_unless_told_and_checks_every_case_first(tmp_path):
    kw = {"engine": "reference", "bridge.spans": 24, "bridge.modes": 4, "run.lead_out": 0.1}
    r, = vrths.sweep(kw, {"controller": ["drc"]})
    assert r.command == "vbi" and r.status == "ok" and "midspan_1" in r.columns
    # a base that makes one case invalid (2 cars: 8 axles) is refused before anything is written
    with pytest.raises(ValueError, match="train.physical_axle.*case 1"):
        vrths.sweep(dict(kw, train="constant", **{"train.cars": 2}), {"train.physical_axle": [1, 9]},
                    out=tmp_path / "refused")
    assert not (tmp_path / "refused").exists()


def test_sweep_larger_than_its_disk_is_refused_before_anything_is_written(tmp_path):
    # a million cases of 1e8 rows each (sweep.save = all): petabytes, more than any disk
    # (were it started, each case would trip limits.stroke at once: kilobytes, not gigabytes)
    study = tmp_path / "huge.ini"
    study.write_text("[base]\nengine = reference\nchirp.duration = 100000\nsweep.save = all\n"
                     "limits.stroke = 1e-7\n"
                     "[axes]\nrun.seed = 1:1000000\n[sweep]\ncommand = chirp\n")
    with pytest.raises(ValueError, match=r"needs about [0-9.]+ PiB .* has [0-9.]+ [KMGTP]?i?B free"):
        vrths.sweep(study=str(study), out=tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_plugin_controller(root):
    plugin = os.environ.get("VRTHS_PLUGIN")
    if not plugin:
        pytest.skip("VRTHS_PLUGIN not set")
    vrths.load_plugin(plugin)
    assert "extrap" in vrths.controllers()
    r = vrths.chirp(controller="extrap", **SHORT)
    assert r.status == "ok" and r.metrics["controller"] == "extrap"


# --- examples -------------------------------------------------------------------------------


@pytest.mark.parametrize("script,png", [("python_controller.py", "python_controller.png"),
                                        ("parameter_study.py", "parameter_study.png")])
def test_examples_run_and_write_their_png(root, tmp_path, script, png):
    env = os.environ | {"PYTHONPATH": os.pathsep.join(sys.path), "VRTHS_EXAMPLE_SHORT": "1"}
    p = subprocess.run([sys.executable, str(root / "docs" / "examples" / script), str(tmp_path)],
                       capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 0, p.stderr
    assert (tmp_path / png).stat().st_size > 1000
