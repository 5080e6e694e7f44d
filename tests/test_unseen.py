# SPDX-License-Identifier: MIT
"""The plumbing of studies/unseen.py (problems the learning suite does not hold): one
problem of each family at tiny budgets, the table, the JSON and the refusal of a name it
does not know."""
import importlib.util
import json
import pathlib

import pytest

pytest.importorskip("sklearn")
pytest.importorskip("gymnasium")

_path = pathlib.Path(__file__).resolve().parents[1] / "studies" / "unseen.py"
_spec = importlib.util.spec_from_file_location("unseen", _path)
unseen = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(unseen)


def test_unseen_runs_each_family_and_writes_its_table(tmp_path, capsys):
    out = tmp_path / "u.json"
    names = "clf_moons,reg_step1d,bandit_arm1d,nav2d,cartpole"
    assert unseen.main(["--quick", "--seeds", "1", "--no-xcsf", "--only", names,
                        "--out", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert list(doc["summary"]) == names.split(",") and doc["seeds"] == [1]
    s = doc["summary"]
    assert {"logistic", "knn", "majority"} <= set(s["clf_moons"])
    assert 0.0 <= s["clf_moons"]["score"] <= 1.0 and "mean" in s["reg_step1d"]
    assert s["bandit_arm1d"]["random"] == 0.0 and s["bandit_arm1d"]["best_constant"] > 0.9
    assert s["nav2d"]["straight"] > s["nav2d"]["random"]  # the oracle line reaches the goal
    # the heuristic balances the pole far longer than random pushes (about 22 steps)
    assert s["cartpole"]["heuristic"] > 3 * s["cartpole"]["random"]
    table = capsys.readouterr().out
    assert all(f"| {n} |" in table for n in names.split(","))


def test_unseen_refuses_an_unknown_problem():
    with pytest.raises(SystemExit):
        unseen.main(["--only", "no_such_problem"])
