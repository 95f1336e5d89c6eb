"""README.md's Python block, run as it stands (the front page cannot drift)."""
import re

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
