# SPDX-License-Identifier: MIT
"""The README's two commands stay true: CI runs the test command verbatim, both go
through tools/setup.sh and the project venv, and setup installs every Debian package the
build needs."""
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _commands():
    return re.findall(r"^(bash tools/setup\.sh .*)$", (ROOT / "README.md").read_text(), re.M)


def test_readme_gives_exactly_two_commands_and_ci_runs_the_test_one():
    cmds = _commands()
    assert len(cmds) == 2
    experiment, test = cmds
    assert experiment.startswith("bash tools/setup.sh experiment && .venv/bin/python -m xcsrr")
    assert test == "bash tools/setup.sh test && .venv/bin/python -m pytest -q"
    ci = (ROOT / ".ci" / "run").read_text().strip().splitlines()
    # The README's command, then the separate builds it deselects (pyproject's addopts).
    assert ci[-2:] == [test, ".venv/bin/python -m pytest -q -n 0 -m 'sanitizers or builds'"]
    addopts = re.search(r"^addopts = (.*)$", (ROOT / "pyproject.toml").read_text(), re.M)
    assert "-m 'not sanitizers and not builds'" in addopts.group(1)


def test_setup_installs_what_the_build_finds():
    setup = (ROOT / "tools" / "setup.sh").read_text()
    for pkg in ("libeigen3-dev", "libode-dev", "libosmesa6-dev", "doctest-dev", "clang-format",
                "python3-venv", "cmake", "g++"):
        assert pkg in setup, pkg
    assert "-m venv .venv" in setup and "apt-get update" in setup


def test_readme_usage_names_the_default_exploration():
    # It said "explore: roulette" while the default is epsilon-greedy.
    import xcsrr
    said = re.findall(r"# explore: (\S+)", (ROOT / "README.md").read_text())
    assert said and all(s.startswith(xcsrr.Params().exploration) for s in said), said


def test_setup_offers_the_extras_of_pyproject_and_refuses_others():
    # It advertised an extra "rl" that pip said does not exist; sac pinned torch exactly.
    import subprocess

    import pytest
    tomllib = pytest.importorskip("tomllib")
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"][
        "optional-dependencies"]
    setup = (ROOT / "tools" / "setup.sh").read_text()
    listed = re.search(r'^extras="([^"]*)"$', setup, re.M).group(1).split()
    assert sorted(listed) == sorted(extras)
    usage = re.search(r"^# Usage: .*$", setup, re.M).group(0)
    assert all(f'"{e}"' in usage for e in extras) and '"rl"' not in usage
    assert not any("==" in req for reqs in extras.values() for req in reqs
                   if not req.startswith(("nanobind", "scikit-build")))
    out = subprocess.run(["bash", str(ROOT / "tools" / "setup.sh"), "rl"], capture_output=True,
                         text=True, timeout=30)
    assert out.returncode == 2 and "unknown extra 'rl'" in out.stderr


def test_setup_shows_the_build_progress():
    # pip -q kept the build silent for minutes: ninja's [n/N] steps are shown (every
    # tenth off a terminal) as they come through the pipe.
    import subprocess
    setup = (ROOT / "tools" / "setup.sh").read_text()
    fn = re.search(r"^progress\(\) \{\n.*?^\}\n", setup, re.M | re.S).group(0)
    steps = "".join(f"  [{n}/20] g++ -c x{n}.cpp\n" for n in range(1, 21))
    out = subprocess.run(["bash", "-c", fn + "progress 0"], input="noise\n" + steps
                         + "Successfully installed xcsrr-0.1.0\n", capture_output=True,
                         text=True, timeout=30)
    lines = out.stdout.splitlines()
    assert lines[0] == "setup: build step 2/20" and lines[-2] == "setup: build step 20/20"
    assert len(lines) == 11 and lines[-1] == "setup: Successfully installed xcsrr-0.1.0"


def test_readme_results_are_the_committed_results_file():
    # The README's results block is generated from docs/results/results.json
    # (`xcsrr plot docs/results --readme README.md`): no two places state other numbers.
    import json

    from xcsrr.experiment.report import README_BEGIN, README_END, readme_block
    text = (ROOT / "README.md").read_text()
    out = json.loads((ROOT / "docs" / "results" / "results.json").read_text())
    block = readme_block(out)
    assert text.count(README_BEGIN) == 1 and text.count(README_END) == 1
    assert block in text
    # It holds every controller of the headline and one sentence per information class.
    for name in out["controllers"]:
        assert f"| {name} |" in block, name
    assert block.count("\n- **") == len(out["classes"])
    # The committed report is the same run's.
    report = (ROOT / "docs" / "results" / "report.md").read_text()
    assert out["run"]["command"] in report


def test_readme_quotes_no_sac_or_ppo_figures_without_a_results_file():
    import json
    out = json.loads((ROOT / "docs" / "results" / "results.json").read_text())
    text = (ROOT / "README.md").read_text()
    if "sac" not in out["controllers"]:
        results = text[text.index("## Results"):text.index("## Usage")]
        # figures only from docs/results-sb3, which test_readme_quotes_the_sb3_results_file
        # holds them to
        results = results.replace(results[results.find("Stable-Baselines3's SAC"):
                                          results.find("docs/results-sb3/report.md")], "")
        assert not re.search(r"\b(SAC|PPO)\b[^.]*\d\.\d", results)


def test_readme_headline_is_true_of_the_results_file():
    # The sentence under the table: from the reward only, xcsrr_reward is the best and beats
    # nn and the best constant (paired), its interval holding the paper's 65%; given the
    # model, feedforward_ls beats xcsrr_model; xcsrr_table1 is below the constant.
    import json
    out = json.loads((ROOT / "docs" / "results" / "results.json").read_text())
    text = (ROOT / "README.md").read_text()
    assert ("**From the reward alone a classifier system beats the neural network, as the "
            "paper\nclaims, but with the library's formulation, not the paper's.**") in text
    head, cls = out["controllers"], out["classes"]
    assert cls["reward"]["best"] == "xcsrr_reward"
    for other in ("nn", "constant"):
        assert cls["reward"]["versus"][other]["verdict"] == "better", other
    lo, hi = head["xcsrr_reward"]["ci95"]
    assert lo < 0.65 < hi
    assert f"{100 * head['xcsrr_reward']['mean']:.1f}% [{100 * lo:.1f}, {100 * hi:.1f}]" in text
    assert cls["model"]["best"] == "feedforward_ls"
    assert cls["model"]["versus"]["xcsrr_model"]["verdict"] == "better"
    assert head["xcsrr_table1"]["mean"] < head["constant"]["mean"]


def test_readme_is_short_and_its_links_resolve():
    # A newcomer's page: at most 200 lines, the rest in docs/ behind links that exist.
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) <= 200
    links = re.findall(r"\]\(([^)#]+)\)", text)
    assert {"docs/usage.md", "docs/speed.md", "docs/layout.md"} <= set(links)
    for link in links:
        assert (ROOT / link).exists(), link
    for page in ROOT.glob("docs/**/*.md"):
        for link in re.findall(r"\]\(([^)#:]+)\)", page.read_text()):
            assert (page.parent / link).exists(), (page.name, link)


def test_readme_python_plant_example_runs(capsys):
    # The example of a plant stepped from Python with the counterfactual credit, on a
    # tenth of its training budget.
    pytest = __import__("pytest")
    pytest.importorskip("gymnasium")
    text = (ROOT / "README.md").read_text()
    block = re.search(r"<!-- python-plant-example -->\s*```python\n(.*?)```", text, re.S)
    assert block, "README.md has no example of a Python plant"
    code = block.group(1).replace("33000", "3000")
    assert "3000, model" in code
    exec(compile(code, "README.md", "exec"), {"__name__": "readme"})
    rms = float(capsys.readouterr().out)
    # Measured 1.128 N m after 3000 steps (1.445 with the fixed mutation step, m_adapt=0;
    # 0.951 after the example's 33000 then); the locked torso's is 2.588 N m on the same
    # test sequence.
    assert 1.00 < rms < 1.25


def test_readme_quotes_the_sb3_results_file():
    # The SAC sentence's figures are those of docs/results-sb3 (xcsrr reproduce --sac).
    import json
    import pathlib

    root = pathlib.Path(__file__).resolve().parents[1]
    res = json.loads((root / "docs" / "results-sb3" / "results.json").read_text())
    sac = res["controllers"]["sac"]
    pct = lambda v: f"{100 * v:.1f}"  # noqa: E731
    readme = " ".join((root / "README.md").read_text().split())
    lo, hi = sac["ci95"]
    assert f"reaches {pct(sac['mean'])}% [{pct(lo)}, {pct(hi)}]" in readme
    d = res["classes"]["reward"]["versus"]["sac"]
    assert f"xcsrr_reward +{pct(d['mean'])}% [{pct(d['ci95'][0])}, {pct(d['ci95'][1])}]" in readme
    cpu = res["cost"]["cpu_seconds"]["sac"]["train"]
    assert f"{cpu:.1f} CPU s of training" in readme
    # the same xcsrr_reward bytes as the main run's headline
    main = json.loads((root / "docs" / "results" / "results.json").read_text())
    assert res["controllers"]["xcsrr_reward"]["per_seed"] == \
        main["controllers"]["xcsrr_reward"]["per_seed"]


def test_readme_and_usage_quote_the_model_free_pendulum_files():
    # The model-free Pendulum figures are those of docs/bench (studies/pendulum.py): the
    # defaults, xcsf beside them, and two torque levels with 3-step credit.
    import json
    import pathlib

    root = pathlib.Path(__file__).resolve().parents[1]

    def summary(name):
        return json.loads((root / "docs" / "bench" / name).read_text())["summary"]

    free, xcsf, bang = (summary(f"pendulum_{n}.json")
                        for n in ("model_free", "xcsf", "bang_bang"))
    assert free["learner"] == "XCSRR" and free["agent_options"] == {}
    assert xcsf["learner"] == "xcsf" and xcsf["steps"] == free["steps"] == 100000
    assert bang["agent_options"] == {"action_levels": 2, "credit_window": 3,
                                     "credit_cut": 1e6, "advantage": 0.0}
    assert bang["steps"] == 100000
    assert bang["mean_test_return"] >= -400.0 > free["mean_test_return"]
    assert xcsf["mean_test_return"] < free["mean_test_return"]
    readme = " ".join((root / "README.md").read_text().split())
    usage = " ".join((root / "docs" / "usage.md").read_text().split())
    assert f"-{round(-free['mean_test_return'])} after 100k steps" in readme
    assert f"xcsf {xcsf['mean_test_return']})" in readme
    assert f"reach {bang['mean_test_return']}" in readme
    assert f"gives {bang['mean_test_return']} after 100k steps" in usage
