# SPDX-License-Identifier: MIT
"""The three disjoint sets of held-out sequences (selection, validation, test) and the
rule that code that chooses (studies/) never reaches validation or test sequences: a
static scan of studies/ and a runtime guard."""
import ast
import importlib.util
import pathlib

import pytest
from xcsrr import experiment, seeds

ROOT = pathlib.Path(__file__).resolve().parents[1]
#: What a study may not name: the validation and test sets and their seed functions.
FORBIDDEN = {"VALIDATION", "TEST", "validation_seed", "eval_seed", "VALIDATION_SEED_BASE",
             "TEST_SEED_BASE", "TEST_INDEX0", "TEST_SEEDS", "VALID_SEEDS", "valid_seed"}


def forbidden_uses(source: str) -> list:
    """The forbidden seed names a Python source reaches: imported from xcsrr.seeds (or
    xcsrr.sim, which re-exports the test base) or read as an attribute of any module."""
    tree = ast.parse(source)
    hits = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module in ("xcsrr.seeds", "xcsrr.sim"):
            hits += [a.name for a in node.names if a.name in FORBIDDEN or a.name == "*"]
        elif isinstance(node, ast.Attribute) and node.attr in FORBIDDEN:
            hits.append(node.attr)
    return hits


def _main_calls_selecting(source: str) -> bool:
    # The `if __name__ == "__main__":` block calls selecting() before anything else.
    for node in ast.parse(source).body:
        if isinstance(node, ast.If) and "__main__" in ast.unparse(node.test):
            first = node.body[0]
            return (isinstance(first, ast.Expr) and isinstance(first.value, ast.Call)
                    and ast.unparse(first.value.func).endswith("selecting"))
    return False


STUDIES = sorted((ROOT / "studies").glob("*.py"))


def test_the_three_sets_are_disjoint_and_apart_from_training():
    sel, val, test = set(seeds.SELECTION), set(seeds.VALIDATION), set(seeds.TEST)
    assert len(sel) == len(seeds.SELECTION) >= 10 and len(val) == 10 and len(test) == 30
    assert not (sel & val or sel & test or val & test)
    assert {seeds.set_of(s) for s in sel} == {"selection"}
    assert {seeds.set_of(s) for s in val} == {"validation"}
    assert {seeds.set_of(s) for s in test} == {"test"}
    assert seeds.set_of(seeds.train_seed(10 ** 6)) == "train"
    assert seeds.set_of(seeds.IDENT_SEED_BASE + 3) == "ident"
    # The test set is fresh: not the sequences eval_seed(0..4) read before the split.
    assert not test & {seeds.TEST_SEED_BASE + j for j in range(5)}
    assert seeds.selection_seed(0) == seeds.VALID_SEED_BASE  # the former validation base
    with pytest.raises(ValueError, match="out of range"):
        seeds.selection_seed(-1)


@pytest.mark.parametrize("path", STUDIES, ids=lambda p: p.name)
def test_no_study_names_a_validation_or_test_seed(path):
    src = path.read_text()
    assert forbidden_uses(src) == [], path.name
    assert _main_calls_selecting(src), f"{path.name}: its entry point must call selecting()"


def test_the_scan_catches_a_study_that_reads_a_test_seed():
    assert forbidden_uses("from xcsrr.seeds import eval_seed\np.reset(eval_seed(3))\n") == [
        "eval_seed"]
    assert forbidden_uses("import xcsrr\nx = xcsrr.seeds.TEST[0]\n") == ["TEST"]
    assert forbidden_uses("from xcsrr.seeds import *\n") == ["*"]
    assert forbidden_uses("from xcsrr.seeds import SELECTION, selection_seed\n") == []
    assert not _main_calls_selecting("def main():\n    pass\n\n"
                                     "if __name__ == '__main__':\n    main()\n")


def test_a_chooser_cannot_reach_validation_or_test(monkeypatch):
    monkeypatch.delenv(seeds.SELECTING_ENV, raising=False)
    assert not seeds.is_selecting()
    seeds.check_reachable(seeds.TEST + seeds.VALIDATION)  # the experiment may
    monkeypatch.setenv(seeds.SELECTING_ENV, "1")  # what selecting() sets, for workers too
    assert seeds.is_selecting()
    with pytest.raises(RuntimeError, match="out of reach"):
        seeds.validation_seed(0)
    with pytest.raises(RuntimeError, match="out of reach"):
        seeds.eval_seed(100)
    with pytest.raises(RuntimeError, match="test and validation"):
        seeds.check_reachable([seeds.SELECTION[0], seeds.VALIDATION[0], seeds.TEST[0]])
    seeds.check_reachable(seeds.SELECTION + (seeds.train_seed(3),))
    # The experiment's own tasks read the test set: a chooser cannot run them.
    cfg = experiment.default_config(quick=True)
    spec = experiment.plan(cfg, ["locked"])["headline"]["fixed"]["locked"]
    with pytest.raises(RuntimeError, match="out of reach"):
        experiment.run_task(spec)
    # The learning suite's torso row runs on selection sequences only, past the guard.
    path = ROOT / "studies" / "learning_suite.py"
    mod_spec = importlib.util.spec_from_file_location("learning_suite_seeds", path)
    suite = importlib.util.module_from_spec(mod_spec)
    mod_spec.loader.exec_module(suite)
    import xcsrr
    learn, locked = suite.torso_specs(0, xcsrr.Params())
    for s in (learn, locked):
        used = s["test_seeds"] + s["valid_seeds"] + s.get("curve_seeds", [])
        assert used and set(used) <= set(seeds.SELECTION)
        seeds.check_reachable(used)
    assert learn["controller"] == "xcsrr_model"
    out = experiment.run_task(dict(locked, test_steps=50))
    assert len(out["test"]) == 5


def test_the_paper_claim_is_judged_on_a_reward_only_learner():
    # The paper's claim is about learning from the sensor's reward: its learner must be in
    # the class of nn and the constant it is compared with.
    from xcsrr.controllers import INFORMATION
    from xcsrr.experiment.protocol import PAPER_CLAIM_LEARNER
    assert INFORMATION[PAPER_CLAIM_LEARNER] == "reward"
    assert INFORMATION["nn"] == INFORMATION["constant"] == "reward"
