"""vrths.seismic (issue 36 item 6): the RTHS benchmark's seismic case from Python against
`vrths seismic` with the same keys, its bad input as the CLI names it, its columns
against the criteria's definitions, and the reference structure against a solution of
the frame's equation computed here from the shipped partition matrices."""
import json
import signal
import subprocess
import textwrap
import time

import numpy as np
import pytest
import scipy.linalg

import vrths
from test_vrths import cli, interrupted_child, load_metrics

TIMING = {"wall_time_s", "real_time_factor"}
SECONDS = 8.0  # El Centro's first 8 s: its motion starts at 5 s (the record's leading zeros)


@pytest.fixture(scope="module")
def record(root, tmp_path_factory):
    """The first SECONDS of the shipped El Centro record as a CSV (t, a_g), unscaled."""
    rows = np.loadtxt(root / "studies/benchmark/el_centro.csv", delimiter=",", skiprows=1)
    path = tmp_path_factory.mktemp("record") / "el_centro_short.csv"
    with open(path, "w") as f:
        f.write("t,a_g\n")
        for t, a in rows[rows[:, 0] <= SECONDS]:
            f.write(f"{t!r},{a!r}\n")
    return path


def without(d, keys):
    return {k: v for k, v in d.items() if k not in keys}


@pytest.mark.parametrize("actuator", ["plant", "ideal"])
def test_seismic_equals_cli_bit_for_bit(tmp_path, binary, record, actuator):
    d_cli, d_py = tmp_path / "cli", tmp_path / "py"
    cli(binary, "seismic", "--record", "file", "--seismic.file", record, "--partition", 2,
        "--seismic.actuator", actuator, "--engine", "reference", "--out", d_cli)
    r = vrths.seismic(record="file", file=record, partition=2, actuator=actuator, engine="reference",
                      out=d_py)
    assert r.status == "ok" and r.command == "seismic" and r.exit_status == 0
    for f in ("timeseries.csv", "config.ini"):
        assert (d_py / f).read_bytes() == (d_cli / f).read_bytes(), f
    m = load_metrics(d_cli)
    assert without(r.metrics, TIMING) == without(m, TIMING)
    assert without(load_metrics(d_py), TIMING) == without(m, TIMING)
    # the criteria, unrounded, and the case as metrics.json has them
    assert r.benchmark == m["benchmark"] and list(r.benchmark) == [f"J{j}" for j in range(1, 10)]
    assert all(isinstance(v, float) for v in r.benchmark.values())
    assert r.seismic == m["seismic"]
    assert r.seismic["actuator"] == actuator and r.seismic["partition"] == "2"
    # the columns: NumPy arrays, one row per sample, the CSV's header
    header = (d_cli / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert r.columns == header
    for c in ("x_n_1", "x_n_2", "x_n_3", "x_ref_1", "x_ref_2", "x_ref_3"):
        assert isinstance(r[c], np.ndarray) and r[c].shape == (r.series.rows,)
    assert r.series.rows == int(SECONDS * 4096) + 1  # the command's 4096 Hz


def test_seismic_defaults_are_the_clis(tmp_path, binary, record):
    """No keys but the record: pi-lead on the benchmark plant and spring at 4096 Hz, the
    benchmark's noise, as `vrths seismic` (config.ini byte for byte)."""
    cli(binary, "seismic", "--record", "file", "--seismic.file", record, "--out", tmp_path / "cli",
        "--engine", "reference")
    r = vrths.seismic(record="file", seismic_file=record, engine="reference", out=tmp_path / "py")
    assert (tmp_path / "py/config.ini").read_bytes() == (tmp_path / "cli/config.ini").read_bytes()
    cfg = vrths.Config.from_ini(tmp_path / "py/config.ini")
    assert (cfg["controller"], cfg["actuator.model"], cfg["specimen"]) == ("pi-lead", "benchmark", "spring")
    # the benchmark's force-noise covariance 1.16e-3 N^2 s held over a sample: sigma = sqrt(cov * rate), 12 digits
    assert cfg["control.rate_hz"] == 4096 and abs(cfg["sensors.force_rms"] / (1.16e-3 * 4096) ** 0.5 - 1) < 1e-11
    assert r.metrics["controller"] == "pi-lead" and r.seismic["intensity"] == 0.4
    # a key given wins over the command's default, as on the command line
    k = vrths.seismic(record="file", file=record, engine="reference", actuator="ideal", control_rate_hz=2048)
    assert k.seismic["rate_hz"] == 2048 and k.series.rows == int(SECONDS * 2048) + 1


def test_seismic_columns_give_the_criteria(record):
    """J1-J9 recomputed here from the result's columns by the benchmark's definitions
    (models/BenchmarkCriteria.h): x_m the measured displacement, read before the A/D."""
    r = vrths.seismic(record="file", file=record, engine="reference")
    xm = r["x_table_meas"]
    xn, xr = [r[f"x_n_{i}"] for i in (1, 2, 3)], [r[f"x_ref_{i}"] for i in (1, 2, 3)]
    assert np.array_equal(r["x_ref"], xn[0])  # the target is the substructure's floor 1

    def nrms(a, b):
        return 100 * np.std(a - b) / np.std(b)

    def peak(a, b):
        return 100 * np.max(np.abs(a - b)) / np.max(np.abs(b))

    n = len(xm)
    corr = [np.corrcoef(xm[d:], xn[0][:n - d])[0, 1] for d in range(50)]
    J = [1000 * np.argmax(corr) / 4096, nrms(xm, xn[0]), peak(xm, xn[0]), nrms(xm, xr[0]), peak(xm, xr[0]),
         nrms(xn[1], xr[1]), nrms(xn[2], xr[2]), peak(xn[1], xr[1]), peak(xn[2], xr[2])]
    got = [r.benchmark[f"J{j}"] for j in range(1, 10)]
    assert got[0] == J[0]
    np.testing.assert_allclose(got[1:], J[1:], rtol=1e-9)
    assert 0 < got[1] < 100  # pi-lead tracks: a real number, not a degenerate one


def test_reference_structure_solves_the_frames_equation(root, record):
    """The reference structure's floors against M x'' + C x' + K x = -M 1 a_g solved here:
    partitions.json's case 3, the record x 0.3 interpolated linearly, held over each
    1/4096 s sample (docs/MODEL.md section 18), stepped exactly with SciPy's expm."""
    r = vrths.seismic(record="file", file=record, partition=3, intensity=0.3, actuator="ideal")
    case = json.loads((root / "studies/benchmark/partitions.json").read_text())["cases"]["3"]
    M, K, C = (np.array(case[k]) for k in ("M", "K", "C"))
    rows = np.loadtxt(record, delimiter=",", skiprows=1)
    Ts = 1 / 4096
    t = np.arange(int(np.floor(rows[-1, 0] / Ts)) + 1) * Ts
    ag = 0.3 * np.interp(t, rows[:, 0], rows[:, 1])
    n = 3
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    B = np.concatenate([np.zeros(n), -np.ones(n)])
    aug = np.zeros((2 * n + 1, 2 * n + 1))
    aug[:2 * n, :2 * n], aug[:2 * n, 2 * n] = A, B
    E = scipy.linalg.expm(aug * Ts)
    Phi, Gamma = E[:2 * n, :2 * n], E[:2 * n, 2 * n]
    z = np.zeros(2 * n)
    x = np.empty((len(t), n))
    for k in range(len(t)):
        x[k] = z[:n]
        z = Phi @ z + Gamma * ag[k]
    assert np.array_equal(r["t"], t) and np.allclose(r["a_g"], ag, rtol=0, atol=1e-15)
    for i in range(n):
        got = r[f"x_ref_{i + 1}"]
        assert np.max(np.abs(x[:, i])) > 1e-4  # the record moves the frame (millimetres)
        assert np.max(np.abs(got - x[:, i])) <= 1e-9 * np.max(np.abs(x[:, i])), f"floor {i + 1}"
    # and the ideal actuator's specimen follows floor 1 exactly (J1-J3 zero)
    assert np.array_equal(r["x_m"], r["x_n_1"]) and r.benchmark["J2"] == 0


BAD = [
    ({"record": "nosuch"}, ["--record", "nosuch"]),
    ({"partition": 5}, ["--partition", "5"]),
    ({"intensity": -1}, ["--seismic.intensity", "-1"]),
    ({"actuator": "bogus"}, ["--seismic.actuator", "bogus"]),
    ({"record": "file"}, ["--record", "file"]),
    ({"partition": "file"}, ["--partition", "file"]),
    ({"file": "x.csv"}, ["--seismic.file", "x.csv"]),
    ({"specimen": "quarter"}, ["--specimen", "quarter"]),
    ({"converter_step": -1}, ["--seismic.converter_step", "-1"]),
    ({"controller": "nosuch"}, ["--controller", "nosuch"]),
]


@pytest.mark.parametrize("keys,args", BAD, ids=[a[0] + "=" + a[1] for _, a in BAD])
def test_seismic_bad_input_raises_the_clis_error(tmp_path, binary, keys, args):
    p = cli(binary, "seismic", *args, "--out", tmp_path / "cli", check=False)
    assert p.returncode == 2 and p.stderr.count("\n") == 1, p.stderr
    message = p.stderr.strip().removeprefix("vrths: ")
    with pytest.raises(ValueError) as e:
        vrths.seismic(out=tmp_path / "py", **keys)
    assert str(e.value) == message
    assert not (tmp_path / "py").exists() and not (tmp_path / "cli").exists()  # nothing written


def test_seismic_refuses_what_the_cli_refuses(tmp_path):
    # a key twice (record= and seismic_record=), as --record with --seismic.record
    with pytest.raises(ValueError, match="'kobe' for record: seismic_record= is given too"):
        vrths.seismic(record="kobe", seismic_record="kobe", out=tmp_path / "a")
    # the case sets chirp.* from the record: a chirp key would change nothing
    with pytest.raises(ValueError, match="'2' for chirp.duration: not read by vrths.seismic"):
        vrths.seismic(chirp_duration=2, out=tmp_path / "b")
    with pytest.raises(TypeError, match="registered name"):
        vrths.seismic(controller=lambda x_ref, y: 0.0)
    assert not (tmp_path / "a").exists() and not (tmp_path / "b").exists()


def interrupted_seismic(tmp_path, keys):
    """vrths.seismic(out=tmp_path/run, **keys) in a child sent SIGINT, then a short ideal run
    that the stop request must not stop: the first run's rows and its metrics.json."""
    script = textwrap.dedent("""
        import vrths
        print("ready", flush=True)
        r = vrths.seismic(out=%r, **%r)
        print(r.status, r.stop["reason"] if r.stop else "", r.series.rows, flush=True)
        r = vrths.seismic(engine="reference", actuator="ideal", record="kobe")
        print(r.status, flush=True)
    """ % (str(tmp_path / "run"), keys))
    p = interrupted_child(script)
    first = p.stdout.readline().split()
    second = p.stdout.readline().strip()
    _, err = p.communicate(timeout=120)
    assert p.returncode == 0, err
    assert first[:2] == ["interrupted", "SIGINT"] and int(first[2]) > 0, first
    assert second == "ok"
    m = load_metrics(tmp_path / "run")  # the samples so far written, their criteria with them
    assert m["status"] == "interrupted" and set(m["benchmark"]) == {f"J{j}" for j in range(1, 10)}
    return int(first[2]), m


def test_ctrl_c_stops_the_loop_as_interrupted_and_the_next_run_is_not_stopped(tmp_path):
    rows, _ = interrupted_seismic(tmp_path, {"engine": "reference", "reference.substeps": 200})  # minutes
    assert rows < 168674


def test_robustness_takes_the_seismic_case_as_the_cli(tmp_path, binary, record):
    cli(binary, "robustness", "--case", "seismic", "--samples", 2, "--record", "file", "--seismic.file", record,
        "--out", tmp_path / "cli")
    r = vrths.robustness(case="seismic", samples=2, out=tmp_path / "py", seismic_record="file",
                         seismic_file=str(record))
    assert r["summary"]["case"] == "seismic" and r["summary"]["controller"] == "pi-lead"
    assert set(r["rows"]) == {f"J{j}" for j in range(1, 10)}
    assert (tmp_path / "py" / "robustness.csv").read_bytes() == (tmp_path / "cli" / "robustness.csv").read_bytes()
    m = json.loads((tmp_path / "cli" / "robustness.json").read_text())
    assert without(r["summary"], {"wall_time_s"}) == without(m, {"wall_time_s"})


def test_tune_takes_the_seismic_case_as_the_cli(tmp_path, binary, record):
    cli(binary, "tune", "--case", "seismic", "--budget", 5, "--workers", 1, "--record", "file", "--seismic.file",
        record, "--out", tmp_path / "cli")
    t = vrths.tune(case="seismic", budget=5, workers=1, seismic_record="file", seismic_file=str(record),
                   out=tmp_path / "py")
    m = json.loads((tmp_path / "cli" / "tune.json").read_text())
    assert t["case"] == "seismic" and t["summary"]["metric"] == "benchmark.J2" == m["metric"]
    assert t["summary"]["best"]["objective"] == m["best"]["objective"]
    assert [e["objective"] for e in t["summary"]["evaluations"]] == [e["objective"] for e in m["evaluations"]]


def test_sweep_runs_the_seismic_case_with_its_defaults(tmp_path, record):
    base = {"engine": "reference", "seismic.record": "file", "seismic.file": str(record)}
    rs = vrths.sweep(base, {"seismic.partition": [1, 2]}, command="seismic", workers=1, out=tmp_path)
    single = vrths.seismic(record="file", file=record, partition=2, engine="reference")
    for r in rs:
        assert r.status == "ok" and r.command == "seismic", r.message
        # `vrths seismic`'s defaults, the study setting none of them
        assert r.metrics["sample_rate_hz"] == 4096 and r.metrics["controller"] == "pi-lead"
        assert set(r.benchmark) == {f"J{j}" for j in range(1, 10)}
    assert rs[1].benchmark == single.benchmark
    assert np.array_equal(rs[1]["x_n_1"], single["x_n_1"])


def test_ctrl_c_stops_the_ideal_seismic_run_as_interrupted(tmp_path, binary):
    # El Centro at 32 x the benchmark's rate: its loop alone (5.4e6 samples) takes about 4 s on an idle
    # 2-core machine, so both signals (1 s and 1.5 s in) arrive inside it; 8 x ran to its end first
    rate = 131072
    rows, m = interrupted_seismic(tmp_path, {"actuator": "ideal", "control_rate_hz": rate})
    assert rows < 168674 // 4096 * rate
    assert m["interrupted"]["signal"] == "SIGINT" and m["interrupted"]["during"] == "run"
    assert (tmp_path / "run" / "timeseries.csv").read_text().count("\n") - 1 == rows
    # The CLI's: exit 130, the same files.
    c = subprocess.Popen([binary, "seismic", "--seismic.actuator", "ideal", "--control.rate_hz", str(rate), "--out",
                          str(tmp_path / "cli")], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(1.5)
    c.send_signal(signal.SIGINT)
    _, err = c.communicate(timeout=120)
    assert c.returncode == 130, err
    m = load_metrics(tmp_path / "cli")
    assert m["status"] == "interrupted" and m["interrupted"]["signal"] == "SIGINT"
