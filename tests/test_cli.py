# SPDX-License-Identifier: MIT
import pytest
from xcsrr import cli


def test_demo_learns_and_prints(capsys):
    out = cli.demo(steps=3000, seed=2)
    text = capsys.readouterr().out
    assert "exploit mean |a - a*|" in text and "IF x0 in" in text
    assert out["exploit_mean_abs_error"] < 0.6 * out["random_mean_abs_error"]


def test_bad_arguments_exit_with_usage():
    with pytest.raises(SystemExit) as e:
        cli.main(["demo", "--steps", "0"])
    assert e.value.code == 2
    with pytest.raises(SystemExit):
        cli.main(["nonsense"])
