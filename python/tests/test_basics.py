"""The issue's example, line by line, checked against the C library, the CLI and physics."""
import csv
import io
import math
import os

import numpy as np
import pytest

import elbowsim

SCENE = "scenes/elbow.yaml"


def test_load_with_set_applies_the_override():
    m = elbowsim.load(SCENE, set={"experiment.gravity": [0, 0, 0], "experiment.duration": 0.5})
    assert m.duration == 0.5 and m.steps == 500 and m.timestep == 0.001
    assert "biceps_radius" in m.muscles and len(m.muscles) == 9
    assert m.columns[:2] == ("time_s", "flexion_deg")
    # gravity off: no potential energy and the passive arm barely moves; with the scene's
    # gravity (0, -9.81, 0) the forearm falls
    s0 = elbowsim.load(SCENE, set={"experiment.gravity": [0, 0, 0]}).simulate()
    s1 = elbowsim.load(SCENE).simulate()
    s0.step(200)
    s1.step(200)
    assert s0.state()["potential_energy_J"] == 0.0 and s1.state()["potential_energy_J"] < -1.0
    assert abs(s0.q[0] - 90.0) < 0.2
    assert s1.q[0] < 70.0


def test_simulate_and_Simulation_are_the_same():
    m = elbowsim.load(SCENE, set={"experiment.gravity": [0, 0, 0]})
    a, b = m.simulate(), elbowsim.Simulation(m)
    for s in (a, b):
        s.set_current("biceps_radius", 27.0)
        s.step(300)
    assert np.array_equal(a.q, b.q) and np.array_equal(a.qdot, b.qdot)


def test_step_matches_the_cli_csv_bit_for_bit(cli, tmp_path):
    """sim.step(n) is the C library's stepping: every row of `elbowsim run` is reproduced,
    read back from the CSV bit for bit."""
    res = elbowsim.run("scenes/biceps_impulse.yaml", set={"experiment.duration": 1.0})
    cli("run", "scenes/biceps_impulse.yaml", "--set", "experiment.duration=1.0", "--set",
        f"output.root={tmp_path}", "--no-plots", "-q")
    with open(tmp_path / "biceps_impulse" / "timeseries.csv") as f:
        rows = list(csv.reader(f))
    assert tuple(rows[0]) == res.columns
    assert len(rows) - 1 == len(res) == 101
    # every CSV number is the shortest text that reads back as the same double
    for r, row in enumerate(rows[1:]):
        got = np.array([res[c][r] for c in res.columns], dtype=np.float64)
        csv_values = np.array([float(x) for x in row], dtype=np.float64)
        same = (got.view(np.uint64) == csv_values.view(np.uint64)) | (np.isnan(got) & np.isnan(csv_values))
        assert same.all(), f"row {r}: {[c for c, ok in zip(res.columns, same) if not ok]}"


def test_set_current_drives_that_muscles_neuron():
    m = elbowsim.load(SCENE, set={"experiment.gravity": [0, 0, 0]})
    sim = m.simulate()
    sim.set_current("biceps_radius", 27.0)
    sim.step(1000)
    # the stimulated biceps contracts and flexes the elbow; the triceps stays unexcited
    mu = sim.muscles
    assert mu["biceps_radius"].tension > 0.5
    assert mu["biceps_radius"].activation > 0.3 > mu["triceps"].activation
    # the triceps is stretched by the flexion (passive force only)
    assert mu["triceps"].length > m.simulate().muscles["triceps"].length
    assert sim.q[0] > 95.0
    # a neuron name works the same as its muscle's
    n = m.neurons[m._muscle_neuron(m.muscles.index("biceps_radius"))]
    other = m.simulate()
    other.set_current(n, 27.0)
    other.step(1000)
    assert np.array_equal(other.q, sim.q)


def test_time_q_qdot_are_views_in_degrees():
    m = elbowsim.load(SCENE, set={"experiment.gravity": [0, 0, 0]})
    sim = m.simulate()
    q, qdot = sim.q, sim.qdot
    assert isinstance(q, np.ndarray) and q.shape == (2,) and q.dtype == np.float64
    assert not q.flags.writeable and not q.flags.owndata and q.base is not None
    assert sim.q is q  # the same view every time, not a copy
    sim.set_current("biceps_radius", 27.0)
    sim.step(500)
    st = sim.state()
    assert sim.time == pytest.approx(0.5, abs=1e-12) and st["time"] == sim.time
    # the old references moved with the simulation, in degrees and deg/s
    assert q[0] == math.degrees(st["flexion_rad"]) and q[1] == math.degrees(st["pronation_rad"])
    assert qdot[0] == math.degrees(st["flexion_rate_rad_s"])
    assert qdot[1] == math.degrees(st["pronation_rate_rad_s"])
    with pytest.raises(ValueError):
        q[0] = 1.0
    for name in ("q", "qdot", "time"):
        assert "deg" in elbowsim.Simulation.__dict__.get(name, getattr(elbowsim._elbowsim.Simulation, name)).__doc__ \
            or name == "time"
    assert "[s]" in elbowsim._elbowsim.Simulation.time.__doc__


def test_muscles_match_the_csv_columns_and_are_views():
    m = elbowsim.load(SCENE, set={"experiment.gravity": [0, 0, 0]})
    sim = m.simulate()
    tension = sim.muscles.tension
    sim.set_current("biceps_radius", 27.0)
    sim.step(700)
    row = dict(zip(m.columns, sim.row()))
    for name in m.muscles:
        mu = sim.muscles[name]
        assert mu.tension == row[f"{name}_tension_N"]
        assert mu.length == row[f"{name}_length_m"]
        assert mu.speed == row[f"{name}_speed_m_s"]
        assert mu.activation == row[f"{name}_activation"]
        assert mu.moment_arm == row[f"{name}_moment_arm_flexion_m"]
        assert mu.moment_arm_pronation == row[f"{name}_moment_arm_pronation_m"]
        assert mu.voltage == row[f"{name}_voltage_mV"]
    assert tension[m.muscles.index("biceps_radius")] == sim.muscles["biceps_radius"].tension
    assert not tension.flags.writeable
    assert sim.muscles["biceps_radius"].moment_arm > 0 > sim.muscles["triceps"].moment_arm


def test_set_load_by_name_acts_like_the_scene_load():
    """set_load("palm", force) applies that force at the load's point: the same as the scene's
    own palm load of the same force (weight_kg 2 = 19.62 N down) after it switches on."""
    m = elbowsim.load("examples/hold_pose.yaml", set={"experiment.duration": 1.5})
    scene_load = m.simulate()
    scene_load.step(1500)  # the palm load is on from t = 1 s
    assert scene_load.load_force("palm") == pytest.approx((0, -2 * 9.81, 0))
    api = m.simulate()
    api.set_load("palm", force=[0, 0, 0])
    api.step(1000)
    api.set_load("palm", force=[0, -2 * 9.81, 0])
    api.step(500)
    assert api.load_force("palm") == scene_load.load_force("palm")
    assert np.allclose(api.q, scene_load.q, atol=1e-9, rtol=0)
    api.set_load("palm", force=None)  # back to the profile
    api.set_load("palm", [0, -19.6, 0])


def test_run_is_a_structured_array_with_the_csv_columns():
    res = elbowsim.run("scenes/biceps_impulse.yaml")
    assert isinstance(res, np.ndarray) and isinstance(res, elbowsim.RunResult)
    assert res.dtype.names == elbowsim.load("scenes/biceps_impulse.yaml").columns
    assert len(res) == 12000 // 10 + 1
    flex = res["flexion_deg"]
    assert flex.shape == (1201,)
    assert res["time_s"][0] == 0.0 and res["time_s"][-1] == pytest.approx(12.0)
    # the impulse flexes the elbow, and it returns towards 90 deg after the stimulus ends
    assert flex.max() > 120 and abs(flex[-1] - 90) < abs(flex.max() - 90) / 4


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    res = elbowsim.run("scenes/biceps_impulse.yaml", set={"experiment.duration": 0.5})
    df = res.to_pandas()
    assert isinstance(df, pd.DataFrame) and list(df.columns) == list(res.columns)
    assert np.array_equal(df["flexion_deg"].to_numpy(), res["flexion_deg"])


def test_to_pandas_without_pandas_says_what_to_install(monkeypatch):
    import builtins
    real = builtins.__import__

    def no_pandas(name, *a, **k):
        if name == "pandas":
            raise ImportError("No module named 'pandas'")
        return real(name, *a, **k)
    res = elbowsim.run("scenes/biceps_impulse.yaml", set={"experiment.duration": 0.05})
    monkeypatch.setattr(builtins, "__import__", no_pandas)
    with pytest.raises(ImportError, match="python3-pandas"):
        res.to_pandas()


@pytest.mark.parametrize("coordinate,step", [("flexion", 5), ("pronation", 10), ("flexion", 2.5)])
def test_moment_arms_equal_the_cli_table(cli, coordinate, step):
    m = elbowsim.load(SCENE)
    t = m.moment_arms(coordinate, step_deg=step)
    out = cli("moment-arms", SCENE, "--coordinate", coordinate, "--step", str(step)).stdout
    lines = [l for l in out.splitlines() if not l.startswith("#")]
    rows = list(csv.reader(io.StringIO("\n".join(lines))))
    assert tuple(rows[0]) == t.dtype.names
    assert len(rows) - 1 == len(t)
    for r, row in enumerate(rows[1:]):
        assert "%.1f" % t[f"{coordinate}_deg"][r] == row[0]
        assert ["%.4f" % t[n][r] for n in m.muscles] == row[1:]


def test_render_returns_an_rgb_image():
    m = elbowsim.load(SCENE, set={"experiment.gravity": [0, 0, 0]})
    sim = m.simulate()
    try:
        img = sim.render(width=640, height=480, view="side")
    except elbowsim.RenderError as e:
        pytest.skip(f"no renderer in this build: {e}")
    assert img.shape == (480, 640, 3) and img.dtype == np.uint8
    bg = img[0, 0]
    assert (img != bg).any(axis=2).mean() > 0.01  # the arm is drawn on the background
    # deterministic, and it follows the state
    assert np.array_equal(img, sim.render(width=640, height=480, view="side"))
    sim.set_current("biceps_radius", 27.0)
    sim.step(1500)
    assert not np.array_equal(img, sim.render(width=640, height=480, view="side"))
    small = sim.render(width=64, height=48, view="front")
    assert small.shape == (48, 64, 3)
    assert sim.render(32, 32, None).shape == (32, 32, 3)  # the scene's camera


def test_reset_is_bit_identical():
    m = elbowsim.load(SCENE, set={"experiment.gravity": [0, 0, 0]})
    sim = m.simulate()
    sim.set_current("biceps_radius", 27.0)
    sim.step(400)
    a = sim.row()
    sim.reset()
    assert sim.time == 0.0 and sim.q[0] == pytest.approx(90.0, abs=1e-9)
    sim.set_current("biceps_radius", 27.0)
    sim.step(400)
    assert np.array_equal(a, sim.row())


def test_package_docs_name_units():
    for name in ("set_current", "set_load", "set_body_force", "step", "render"):
        doc = getattr(elbowsim.Simulation, name).__doc__
        assert doc and ("[" in doc or "GIL" in doc), name
    assert "[nA]" in elbowsim.Simulation.set_current.__doc__
    assert "[N]" in elbowsim.Simulation.set_load.__doc__
    for q, (k, unit, _) in elbowsim.MUSCLE_QUANTITIES.items():
        assert (f"[{unit}]" in getattr(elbowsim.Muscle, q).__doc__) == bool(unit)
    for f in (elbowsim.load, elbowsim.run, elbowsim.Model.moment_arms, elbowsim.RunResult.to_pandas):
        assert f.__doc__


def test_set_excitation_overrides_and_gives_back():
    m = elbowsim.load("scenes/elbow_hill.yaml", set={"experiment.gravity": [0, 0, 0]})
    sim, ref = m.simulate(), m.simulate()
    sim.set_excitation("triceps", 0.5)
    assert sim.muscles["triceps"].excitation == 0.5  # the view refreshed by the setter
    sim.step(200)
    ref.step(200)
    assert sim.muscles["triceps"].activation > 0.3 > ref.muscles["triceps"].activation
    assert sim.q[0] < ref.q[0]  # the extensor extends the elbow
    sim.set_excitation("triceps", None)
    assert sim.muscles["triceps"].excitation == ref.muscles["triceps"].excitation


def test_every_public_name_has_a_docstring():
    for obj in (elbowsim, elbowsim.Model, elbowsim.Simulation, elbowsim.Muscles, elbowsim.Muscle, elbowsim.RunResult):
        names = obj.__all__ if obj is elbowsim else [n for n in vars(obj) if not n.startswith("_")]
        for base in getattr(obj, "__mro__", ())[1:2]:
            if base.__module__.startswith("elbowsim"):
                names += [n for n in vars(base) if not n.startswith("_")]
        for n in names:
            if n in ("index", "name", "keys", "scene", "__version__"):
                continue
            doc = getattr(getattr(obj, n), "__doc__", None) if obj is not elbowsim else getattr(elbowsim, n).__doc__
            assert doc and doc.strip(), f"{getattr(obj, '__name__', obj)}.{n} has no docstring"
