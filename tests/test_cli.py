# SPDX-License-Identifier: MIT
import pytest
from xcsrr import cli


def test_demo_learns_and_prints(capsys):
    out = cli.demo(steps=3000, seed=2)
    text = capsys.readouterr().out
    assert "exploit mean |a - a*|" in text and "IF x0 in" in text
    assert out["exploit_mean_abs_error"] < 0.6 * out["random_mean_abs_error"]


def test_bad_arguments_exit_with_usage():
    assert cli.main(["demo", "--steps", "0"]) == 2
    with pytest.raises(SystemExit):
        cli.main(["nonsense"])


def _one_line_error(capsys, argv):
    code = cli.main(argv)
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2, err
    assert len(err) == 1 and ": error: " in err[0], err
    return err[0]


@pytest.mark.parametrize("argv,what", [
    (["demo", "--seed", "-1"], "--seed"),
    (["demo", "--seed", str(2**64)], "--seed"),
    (["demo", "--steps", "0"], "--steps"),
    (["demo", "--steps", "-5"], "--steps"),
    (["reproduce", "--quick", "--jobs", "0"], "--jobs"),
    (["reproduce", "--quick", "--jobs", "-3"], "--jobs"),
    (["reproduce", "--quick", "--scheduler", "bogus"], "--scheduler"),
    (["reproduce", "--quick", "--scheduler", "tcp://"], "--scheduler"),
    (["reproduce", "--quick", "--scheduler", "tcp://host:99999"], "port"),
    (["reproduce", "--quick", "--out", ""], "--out"),
    (["reproduce", "--quick", "--out", "/proc/x"], "--out"),
    (["reproduce", "--quick", "--seeds", "0"], "seeds"),
])
def test_bad_argument_is_one_line_and_status_2(capsys, argv, what):
    assert what in _one_line_error(capsys, argv)


def test_out_an_existing_file(capsys, tmp_path):
    f = tmp_path / "f"
    f.write_text("keep")
    assert "not a folder" in _one_line_error(capsys, ["reproduce", "--quick", "--out", str(f)])
    assert f.read_text() == "keep"


def test_unreachable_scheduler_fails_fast(capsys, tmp_path):
    import socket
    import time
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    t0 = time.perf_counter()
    line = _one_line_error(capsys, ["reproduce", "--quick", "--no-progress", "--no-figures",
                                    "--out", str(tmp_path / "o"),
                                    "--scheduler", f"tcp://127.0.0.1:{port}"])
    assert "no Dask scheduler answered" in line
    assert time.perf_counter() - t0 < 20
