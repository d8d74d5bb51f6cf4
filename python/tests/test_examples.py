"""The examples and the README's Python section: the closed-loop numbers the README states,
the headless sweep, and every Python code block of the section run as written."""
import os
import re
import subprocess
import sys

import pytest

import elbowsim

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "examples", "python"))

# the numbers python/README_SECTION.md (the README's "## Python") states
README_WORST_DEVIATION_DEG = 0.55
README_SETTLING_TIME_S = 0.0


def python_section():
    """The README's "## Python" section if it has one, else python/README_SECTION.md."""
    with open(os.path.join(ROOT, "README.md")) as f:
        readme = f.read()
    m = re.search(r"^## Python\b.*?(?=^## |\Z)", readme, re.S | re.M)
    if m:
        return "README.md", m.group(0)
    with open(os.path.join(ROOT, "python", "README_SECTION.md")) as f:
        return "python/README_SECTION.md", f.read()


def test_hold_against_load_meets_the_readme_numbers():
    import hold_against_load as h
    r = h.hold()
    assert round(r["worst_deviation_deg"], 2) == README_WORST_DEVIATION_DEG
    assert round(r["settling_time_s"], 2) == README_SETTLING_TIME_S
    assert abs(r["final_error_deg"]) < h.SETTLE_BAND_DEG  # it holds 90 deg within the band
    # the README's numbers appear there as stated
    where, text = python_section()
    assert f"worst\n  deviation {README_WORST_DEVIATION_DEG} deg" in text or \
        f"deviation {README_WORST_DEVIATION_DEG} deg" in text.replace("\n  ", " "), where
    assert f"{README_SETTLING_TIME_S} s after it" in text.replace("\n  ", " "), where


def test_hold_against_load_script_prints_them():
    p = subprocess.run([sys.executable, "examples/python/hold_against_load.py"], cwd=ROOT, capture_output=True,
                       text=True, env=dict(os.environ))
    assert p.returncode == 0, p.stderr
    out = dict(l.split("=") for l in p.stdout.splitlines() if "=" in l and " " not in l)
    assert round(float(out["worst_deviation_deg"]), 2) == README_WORST_DEVIATION_DEG
    assert round(float(out["settling_time_s"]), 2) == README_SETTLING_TIME_S


def test_without_control_the_load_drops_the_arm():
    """The test can fail: with zero gains the same scene does not hold 90 deg."""
    import hold_against_load as h
    r = h.hold(kp=0.0, kd=0.0)
    assert r["worst_deviation_deg"] > 5 * README_WORST_DEVIATION_DEG


def test_sweep_plots_headless(tmp_path):
    out = tmp_path / "sweep.png"
    env = dict(os.environ)
    env.pop("DISPLAY", None)
    p = subprocess.run([sys.executable, "examples/python/sweep.py", "--out", str(out), "--amplitudes", "10,27",
                        "--duration", "3"], cwd=ROOT, capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr
    with open(out, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    peaks = dict(re.findall(r"amplitude_nA=(\S+) peak_flexion_deg=(\S+)", p.stdout))
    assert float(peaks["27"]) > float(peaks["10"]) > 90.0  # more current, more flexion


def test_sweep_threads_match_serial_runs():
    import sweep
    par = sweep.sweep([10.0, 27.0], workers=2, duration=1.0)
    for a, res in par.items():
        ref = sweep.one_run(a, duration=1.0)
        assert (res.view("f8") == ref.view("f8")).all()


def test_readme_python_snippets_run_as_written():
    where, text = python_section()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) >= 2, where
    # the example, every line of it
    for line in ['elbowsim.load("scenes/elbow.yaml", set={"experiment.gravity": [0, 0, 0]})',
                 'sim.set_current("biceps_radius", 27.0)', "sim.step(1000)", "sim.time, sim.q, sim.qdot",
                 'sim.muscles["biceps_radius"].tension', 'set_load("palm", force=[0, -19.6, 0])',
                 'elbowsim.run("scenes/biceps_impulse.yaml")', 'res["flexion_deg"]; res.to_pandas()',
                 'm.moment_arms("flexion", step_deg=5)', 'sim.render(width=640, height=480, view="side")']:
        assert line in text, line
    ns = {}
    for code in blocks:
        exec(compile(code, where, "exec"), ns)
    assert ns["img"].shape == (480, 640, 3)
    assert ns["res"]["flexion_deg"].shape == (1201,)
