"""README.md's Python block, run as it stands, and docs/RESULTS.md's table of the car's study,
every cell (the front page and the results cannot drift)."""
import os
import re

import pytest

import vrths


def test_readme_python_block_runs_and_does_what_it_says(root, tmp_path, monkeypatch):
    text = (root / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) == 1
    monkeypatch.chdir(tmp_path)
    ns = {}
    exec(compile(blocks[0], "README.md", "exec"), ns)
    r, cfg = ns["r"], ns["cfg"]
    assert r.status == "ok" and r.metrics["controller"] == "drc"
    assert len(r["x_table"]) == r.metrics["samples"]
    # The vbi run's config.ini read back: the key the block set, the engine it chose.
    assert cfg["table.kp"] == 0.3 and cfg["engine"] == "reference"
    assert (tmp_path / "runs" / "v" / "standard" / "timeseries.csv").exists()
    lead = vrths.chirp(controller=ns["Lead"](), engine="reference", **{"chirp.duration": 1})
    assert lead.metrics["controller"] == "python:Lead"


@pytest.mark.skipif(os.environ.get("VRTHS_SANITIZED") == "1",
                    reason="60 car cases: minutes under the sanitizers; the plain suite runs it")
def test_readme_car_study_table_is_what_the_study_gives(root):
    """RESULTS.md's table of the car's study, every cell, is studies/car.ini run now (the reference engine, 60 cases)."""
    text = (root / "docs" / "RESULTS.md").read_text()
    rows = re.findall(r"^\| (smooth|german-low), (\d+) km/h \| (\d) \|(.*)\|$", text, re.M)
    assert len(rows) == 12
    results = vrths.sweep(study=str(root / "studies" / "car.ini"), workers=2)
    assert len(results) == 60 and {r.status for r in results} == {"ok"}
    case = {(r.parameters["irregularity"], r.parameters["run.speed_kmh"], r.parameters["tables"],
             r.parameters["controller"]): r.metrics for r in results}
    for track, speed, tables, cells in rows:
        for controller, cell in zip(["none", "outer", "drc", "dob", "drc-preview"], cells.split("|")):
            m = case[("none" if track == "smooth" else track, speed, tables, controller)]
            s = m["standard"]
            want = [f"{m['wheelset_nrms_error_percent']:.1f}", f"{s['carbody_acceleration_nrms_error_percent']:.1f}",
                    "–" if tables == "1" else f"{s['carbody_pitch_acceleration_nrms_error_percent']:.1f}"]
            assert [v.strip() for v in cell.split("·")] == want, (track, speed, tables, controller)
