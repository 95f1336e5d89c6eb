"""Every command in Python (issue 27 item 2): vrths.excite, identify, tune, track,
study, bench and controllers() against the CLI with the same keys, bit for bit
where the CLI writes the same files."""
import json
import math
import pathlib

import numpy as np
import pytest

import vrths
from test_vrths import cli, load_metrics

TIMING = {"wall_time_s", "real_time_factor"}


def without(d, keys):
    """d without the keys, at every level (the wall-clock fields)."""
    return {k: without(v, keys) if isinstance(v, dict) else v for k, v in d.items() if k not in keys}


@pytest.fixture(scope="module")
def record(binary, tmp_path_factory):
    """A 2 s multisine recording by the CLI (2001 samples, above identify's 500)."""
    d = tmp_path_factory.mktemp("excite") / "cli"
    cli(binary, "excite", "--signal", "multisine", "--excite.duration", 2, "--out", d)
    return d


def test_excite_equals_cli_bit_for_bit(record, tmp_path):
    r = vrths.excite(signal="multisine", out=tmp_path / "py", excite_duration=2)
    assert r.status == "ok" and r.series.rows == 2001
    for f in ("timeseries.csv", "config.ini"):
        assert (tmp_path / "py" / f).read_bytes() == (record / f).read_bytes(), f
    m = load_metrics(record)
    assert without(r.metrics, TIMING) == without(m, TIMING)
    # open loop on the bare table by default, as the CLI
    assert m["controller"] == "none" and m["reference"] == "excite:multisine"
    cfg = vrths.Config.from_ini(record / "config.ini")
    assert cfg["controller"] == "none" and cfg["specimen"] == "off"
    with pytest.raises(ValueError, match="signal"):
        vrths.excite(signal="sine")


def test_identify_equals_cli_and_takes_arrays(binary, record, tmp_path):
    d_cli, d_py = tmp_path / "cli", tmp_path / "py"
    cli(binary, "identify", "--data", record / "timeseries.csv", "--model", "eq5", "--out", d_cli)
    i = vrths.identify(data=record / "timeseries.csv", model="eq5", out=d_py)
    assert (d_py / "identified.ini").read_bytes() == (d_cli / "identified.ini").read_bytes()
    j_cli = json.loads((d_cli / "identified.json").read_text())
    assert without(json.loads((d_py / "identified.json").read_text()), TIMING) == without(j_cli, TIMING)
    assert without(i, TIMING | {"config", "response", "files", "exit_status"}) == without(j_cli, TIMING)
    assert i["usable"] and i["exit_status"] == 0 and "eq13" not in i
    # the identified Config is the input with identified.ini's keys on top
    ini = vrths.Config.from_ini(d_cli / "identified.ini")
    for k in ("model.a31", "model.a32", "model.a33", "model.b3"):
        assert i["config"][k] == ini[k] != vrths.Config()[k]
    # the same record as arrays (the CSV's numbers) fits to the same values
    csv = np.genfromtxt(record / "timeseries.csv", delimiter=",", names=True)
    arrays = {n: csv[n] for n in ("t", "u_cmd", "x_table_meas", "a_table_meas")}
    a = vrths.identify(data=arrays, model="eq5")
    assert a["eq5"]["parameters"] == i["eq5"]["parameters"] and a["files"] == []
    # the response is Eq. 5's to the recorded command, as long as the record
    assert len(a["response"]["eq5"]["x"]) == len(arrays["t"])
    # a dict is checked as a file is: a short column, a missing one
    with pytest.raises(ValueError, match="x_table_meas"):
        vrths.identify(data={**arrays, "x_table_meas": arrays["x_table_meas"][:-1]}, model="eq5")
    with pytest.raises(ValueError, match="u_cmd"):
        vrths.identify(data={"t": arrays["t"], "x_table_meas": arrays["x_table_meas"]})


def test_constrained_tune_and_pareto_equal_cli(binary, tmp_path):
    keys = ["--controller", "outer", "--budget", 10, "--starts", 1, "--chirp.duration", 1,
            "--params", "kalman.process_noise_rms"]
    bound = "command_noise_rms<=1.2e-5"
    cli(binary, "tune", *keys, "--constraint", bound, "--out", tmp_path / "cli")
    t = vrths.tune(controller="outer", budget=10, starts=1, chirp_duration=1, params="kalman.process_noise_rms",
                   constraint=bound, out=tmp_path / "py")
    assert (tmp_path / "py/best.ini").read_bytes() == (tmp_path / "cli/best.ini").read_bytes()
    j = json.loads((tmp_path / "cli/tune.json").read_text())
    assert t["summary"]["constraints"] == j["constraints"] and t["active"] == j["active"]
    # the best meets its bound: its run's command noise, measured again
    assert vrths.chirp(t["best"]).metrics["command_noise_rms"] <= 1.2e-5
    with pytest.raises(ValueError, match="constraint"):
        vrths.tune(controller="outer", budget=10, constraint="command_noise_rms")
    # the front: the same pareto.json (but its wall time) from both
    front = ["--pareto", 2, "--held-out", 2]
    cli(binary, "tune", *keys, *front, "--out", tmp_path / "cli_front")
    f = vrths.tune(controller="outer", budget=10, starts=1, chirp_duration=1, params="kalman.process_noise_rms",
                   pareto=2, held_out=2, out=tmp_path / "py_front")
    jf = json.loads((tmp_path / "cli_front/pareto.json").read_text())
    assert without(f, TIMING | {"files"}) == without(jf, TIMING)
    assert [len(x["points"]) for x in jf["fronts"]] == [2]
    # each point's noise is its best's run's, measured again from its tuning's best.ini
    for i, p in enumerate(jf["fronts"][0]["points"]):
        best = str(tmp_path / f"cli_front/outer_{i}/best.ini")
        assert p["command_noise_rms"] == pytest.approx(vrths.chirp(best).metrics["command_noise_rms"], rel=1e-12)
    assert (tmp_path / "py_front/pareto.png").exists()
    # the figure drawn again from pareto.json
    cli(binary, "plot", "--run", tmp_path / "cli_front")
    assert (tmp_path / "cli_front/plots/pareto.png").stat().st_size > 1000


def test_identify_in_the_wrong_units_is_not_a_configuration(binary, record, tmp_path):
    p = cli(binary, "identify", "--data", record / "timeseries.csv", "--model", "eq5", "--units", "x=cm",
            "--out", tmp_path / "cli", check=False)
    i = vrths.identify(data=record / "timeseries.csv", model="eq5", units={"x": "cm"}, out=tmp_path / "py")
    assert p.returncode == i["exit_status"] == 3
    assert not i["usable"] and i["problems"] and i["config"] is None
    assert not (tmp_path / "py/identified.ini").exists() and (tmp_path / "py/identified.rejected.ini").exists()
    assert (tmp_path / "py/identified.rejected.ini").read_bytes() == \
        (tmp_path / "cli/identified.rejected.ini").read_bytes()


def test_tune_equals_cli_and_its_best_config_reproduces_its_objective(binary, tmp_path):
    keys = ["--controller", "outer", "--budget", 6, "--chirp.duration", 1]
    cli(binary, "tune", *keys, "--out", tmp_path / "cli")
    t = vrths.tune(controller="outer", budget=6, chirp_duration=1, out=tmp_path / "py")
    assert (tmp_path / "py/best.ini").read_bytes() == (tmp_path / "cli/best.ini").read_bytes()
    j = json.loads((tmp_path / "cli/tune.json").read_text())
    assert t["status"] == "ok" and t["engine"] == "reference" and t["exit_status"] == 0
    ev = t["evaluations"]
    assert len(ev["objective"]) == len(j["evaluations"]) == 6
    for k, e in enumerate(j["evaluations"]):
        assert ev["stage"][k] == e["stage"] and ev["objective"][k] == e["objective"]
        for name in t["params"]:
            assert ev[name][k] == e["values"][name]
    assert isinstance(ev["objective"], np.ndarray)
    b = t["best_index"]
    assert t["best_objective"] == ev["objective"][b] == np.nanmin(ev["objective"])
    # the best settings as a Config: a chirp run on them gives the best objective
    r = vrths.chirp(t["best"])
    assert r.metrics["J2_nrms_percent"] == t["best_objective"] == t["best_nominal"]
    assert all(t["best"][name] == pytest.approx(v, rel=1e-12) for name, v in t["best_values"].items()
               if name in vrths.keys())


def test_track_equals_cli(binary, tmp_path, monkeypatch):
    cli(binary, "track", "--irregularity", "german-low", "--out", tmp_path / "cli")
    t = vrths.track(irregularity="german-low", out=tmp_path / "py")
    f = "track_profile.csv"
    assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes()
    csv = np.loadtxt(tmp_path / "cli" / f, delimiter=",", skiprows=1)
    assert np.array_equal(t["x"], csv[:, 0]) and np.array_equal(t["z"], csv[:, 1])
    assert t["rms"] == pytest.approx(np.std(t["z"]), rel=1e-12)
    assert (tmp_path / "py/track_psd.png").exists() and t["kind"] == "german-low"
    # without out nothing is written, the same profile returned
    monkeypatch.chdir(tmp_path / "py")
    before = sorted(pathlib.Path(".").rglob("*"))
    bare = vrths.track(irregularity="german-low")
    assert sorted(pathlib.Path(".").rglob("*")) == before and bare["files"] == []
    assert np.array_equal(bare["z"], t["z"]) and np.array_equal(bare["psd"]["psd"], t["psd"]["psd"])
    with pytest.raises(ValueError, match="irregularity"):
        vrths.track(irregularity="none")
    with pytest.raises(ValueError, match="size"):
        vrths.track(irregularity="german-low", out=tmp_path / "s", size="10x10")


def test_study_equals_cli(binary, tmp_path):
    cli(binary, "study", "--chirp.duration", 1, "--engine", "reference", "--out", tmp_path / "cli")
    s = vrths.study(out=tmp_path / "py", **{"chirp.duration": 1, "engine": "reference"})
    assert s["exit_status"] == 0 and s["runs_ok"] == len(s["runs"]) == 7 and not s["problems"]
    assert {r["name"] for r in s["runs"]} == {p.name for p in (tmp_path / "cli").iterdir() if p.is_dir()}
    for r in s["runs"]:
        d_py, d_cli = tmp_path / "py" / r["name"], tmp_path / "cli" / r["name"]
        assert (d_py / "timeseries.csv").read_bytes() == (d_cli / "timeseries.csv").read_bytes(), r["name"]
        assert without(r["metrics"], TIMING) == without(load_metrics(d_cli), TIMING), r["name"]
    assert sorted(s["figures"]) == sorted(p.stem for p in (tmp_path / "cli").glob("*.png"))
    assert pathlib.Path(s["report"]).read_text().startswith("# vrths study")


def test_bench_runs_its_binary_and_measures_in_process(tmp_path):
    # /bin/false as the binary: every whole run fails at once (and says so);
    # the per-sample costs are timed in this process all the same.
    b = vrths.bench(binary="/bin/false", repeat=1, samples=200, out=tmp_path)
    assert b["runs"] and all(r["status"] == "failed" for r in b["runs"])
    assert b["sweep_throughput"]["sweep"]["status"] == "failed"
    assert b["per_sample"] and all(p["median_us"] > 0 for p in b["per_sample"].values())
    assert (tmp_path / "latency.png").exists() and str(tmp_path / "latency.png") in b["files"]
    with pytest.raises(ValueError, match="repeat"):
        vrths.bench(binary="/bin/false", repeat=0, out=tmp_path / "no")
    assert not (tmp_path / "no").exists()


def test_controllers_have_the_cli_tunables_and_specimen_knowledge(binary):
    c = vrths.controllers()
    lines = cli(binary, "controllers").stdout.splitlines()
    assert list(c) == [l.split()[0] for l in lines]
    for l in lines:
        name = l.split()[0]
        assert c[name]["uses_specimen_knowledge"] == l.endswith("[uses specimen knowledge]")
        assert l.split(None, 1)[1].startswith(c[name]["description"])
    rows = [l.split() for l in cli(binary, "controllers", "--tunables").stdout.splitlines()[1:]]
    assert rows == [[n, t["name"], t["scale"], f"{t['lower']:g}", f"{t['upper']:g}", t["unit"]] + t["help"].split()
                    for n, v in c.items() for t in v["tunables"]]
    # the upper bounds at the configured rate, as --control.rate_hz does
    slow = vrths.controllers(**{"control.rate_hz": 200})
    assert slow["outer"]["tunables"][0]["upper"] < c["outer"]["tunables"][0]["upper"]
    assert c["standard"]["kind"] == "standard model" and c["standard"]["tunables"] == []
