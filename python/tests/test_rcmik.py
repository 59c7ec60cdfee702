"""The rcmik Python package against the rcmik command line (ctest: python_test).

Environment (set by python/CMakeLists.txt): PYTHONPATH with build/python,
RCMIK_BIN (the rcmik executable), RCMIK_DATA_DIR (the source tree's data/).
"""

import csv
import json
import os
import subprocess
import sys

import numpy as np
import pytest
import yaml

import rcmik

DATA = os.environ.get("RCMIK_DATA_DIR", os.path.join(os.path.dirname(__file__), "../../data"))
BIN = os.environ.get("RCMIK_BIN", os.path.join(os.path.dirname(__file__), "../../build/bin/rcmik"))
KC1 = os.path.join(DATA, "urdf", "kc1.urdf")
KC2 = os.path.join(DATA, "urdf", "kc2.urdf")
KC2_HELIX = os.path.join(DATA, "scenarios", "kc2_helix_rcm.yaml")
TROCAR = [0.406, -0.024, 0.415]
Q_KC1 = [0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.0, 0.0]
Q_KC2 = [0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.1, -0.1, 0.05, 0.2]


def run_cli(*args, check=True):
    proc = subprocess.run([BIN, *args], capture_output=True, text=True)
    if check and proc.returncode != 0:
        raise AssertionError(f"rcmik {' '.join(args)} exited {proc.returncode}: {proc.stderr}")
    return proc


def assert_same_report(py, cli):
    """A kinematics() dict equals the command line's JSON (arrays exactly)."""
    assert list(py.keys()) == list(cli.keys())
    for key, expected in cli.items():
        value = py[key]
        if isinstance(expected, dict):
            assert_same_report(value, expected)
        elif key == "joints":
            assert value == expected
        elif isinstance(expected, list):
            assert isinstance(value, np.ndarray)
            np.testing.assert_array_equal(value, np.array(expected))
        else:
            assert value == expected, key


def test_import_and_solvers():
    names = [name for name, _ in rcmik.solvers()]
    listed = [line.split("\t")[0] for line in run_cli("solvers").stdout.splitlines()]
    assert names == listed
    assert "hqp" in names and "nsp" in names
    assert all(isinstance(d, str) and d for _, d in rcmik.solvers())


def test_chain():
    chain = rcmik.load_chain(KC2, "base_link", "link_ee")
    assert chain.n == 11
    assert len(chain.joint_names) == 11 and chain.joint_names[0] == "joint_1"
    assert chain.lower.shape == (11,) and chain.upper.shape == (11,)
    assert np.all(chain.lower < chain.upper)


@pytest.mark.parametrize(
    "urdf,q,rcm",
    [
        (KC1, Q_KC1, ("interface_link", "pitch_link")),
        (KC2, Q_KC2, ("interface_link", "pitch_link_1")),
        (KC2, Q_KC2, None),
    ],
)
def test_kinematics_matches_command_line(urdf, q, rcm):
    chain = rcmik.load_chain(urdf, "base_link", "link_ee")
    args = ["kinematics", "--urdf", urdf, "--base", "base_link", "--tip", "link_ee",
            "--q", ",".join(repr(v) for v in q)]
    if rcm:
        args += ["--trocar", ",".join(repr(v) for v in TROCAR),
                 "--shaft-from", rcm[0], "--shaft-to", rcm[1]]
        py = rcmik.kinematics(chain, np.array(q), trocar=TROCAR, shaft=rcm)
    else:
        py = rcmik.kinematics(chain, q)
    cli = json.loads(run_cli(*args).stdout)
    assert_same_report(py, cli)
    n = chain.n
    assert py["position"].shape == (3,) and py["rotation"].shape == (3, 3)
    assert py["jacobian"].shape == (6, n) and py["manipulability_gradient"].shape == (n,)
    if rcm:
        assert py["rcm"]["point"].shape == (3,) and py["rcm"]["jacobian"].shape == (3, n)


def read_points_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


def without_times(summary):
    return {k: v for k, v in summary.items() if k != "solve_us"}


@pytest.fixture(scope="module")
def kc2_helix(tmp_path_factory):
    """kc2_helix_rcm.yaml with a 1 s time budget per point, so that its runs
    end on the iteration and convergence rules alone and are identical from
    run to run whatever the machine's load (README: time_budget points are
    not)."""
    with open(KC2_HELIX) as f:
        keys = yaml.safe_load(f)
    keys["chain"]["urdf"] = os.path.realpath(KC2)
    keys["solver"]["max_time_ms"] = 1000.0
    path = tmp_path_factory.mktemp("scenario") / "kc2_helix_rcm.yaml"
    path.write_text(yaml.safe_dump(keys, sort_keys=False))
    return str(path), keys


@pytest.mark.parametrize("solver", ["hqp", "nsp"])
def test_track_matches_command_line(solver, kc2_helix, tmp_path):
    scenario_file, _ = kc2_helix
    py = rcmik.track(scenario_file, solver, points=20)
    cli = json.loads(run_cli("track", "--scenario", scenario_file, "--solver", solver,
                             "--points", "20", "--out", str(tmp_path)).stdout)
    rows = read_points_csv(tmp_path / "points.csv")
    assert list(py.summary.keys()) == list(cli.keys())
    assert without_times(py.summary) == without_times(cli)
    assert set(py.summary["solve_us"]) == {"mean", "median", "p95", "max"}

    points = py.points
    n = 11
    assert points["q"].shape == (20, n)
    header = list(rows[0].keys())
    expected_keys = [h for h in header if not h.startswith("q_")] + ["q"]
    assert list(points.keys()) == expected_keys
    for i, row in enumerate(rows):
        assert points["index"][i] == int(row["index"])
        assert points["status"][i] == row["status"]
        assert points["iterations"][i] == int(row["iterations"])
        assert points["manipulability"][i] == float(row["manipulability"])
        assert points["rcm_error_m"][i] == float(row["rcm_error_m"])
        assert points["pose_error"][i] == float(row["pose_error"])
        assert bool(points["limit_violation"][i]) == (row["limit_violation"] == "1")
        assert row["min_clearance_m"] == "" and np.isnan(points["min_clearance_m"][i])
        q_csv = np.array([float(row[f"q_{j + 1}"]) for j in range(n)])
        np.testing.assert_array_equal(points["q"][i], q_csv)


def test_scenario_from_dict_equals_file(kc2_helix):
    scenario_file, keys = kc2_helix
    with open(KC2_HELIX) as f:
        relative = yaml.safe_load(f)["chain"]["urdf"]
    # against base_dir; a pathlib.Path is a path (it was yaml's RepresenterError)
    import pathlib

    keys = dict(keys, chain=dict(keys["chain"], urdf=pathlib.Path(relative)))
    keys["path"] = dict(keys["path"], center=np.array(keys["path"]["center"]))  # numpy is fine
    scenario = rcmik.scenario_from_dict(keys, base_dir=os.path.dirname(KC2_HELIX),
                                        name="kc2_helix_rcm")
    assert scenario.name == "kc2_helix_rcm"
    assert scenario.urdf == os.path.realpath(KC2)
    from_dict = rcmik.track(scenario, "hqp", manipulability=False, points=5)
    from_file = rcmik.track(rcmik.load_scenario(scenario_file), "hqp", manipulability=False,
                            points=5)
    assert without_times(from_dict.summary) == without_times(from_file.summary)
    np.testing.assert_array_equal(from_dict.points["q"], from_file.points["q"])
    assert from_dict.summary["manipulability"] is False
    assert from_dict.summary["statuses"]["converged"] == 5


def cli_error(*args):
    proc = run_cli(*args, check=False)
    assert proc.returncode in (2, 3), proc.stderr
    assert proc.stderr.startswith("rcmik: ")
    return proc.stderr[len("rcmik: "):].strip()


def test_bad_scenario_same_message_as_command_line(tmp_path):
    with open(KC2_HELIX) as f:
        keys = yaml.safe_load(f)
    keys["chain"]["urdf"] = KC2
    keys["solver"]["gains"] = {"K_t1": "abc"}
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(keys))
    with pytest.raises(ValueError) as error:
        rcmik.load_scenario(str(bad))
    message = str(error.value)
    assert str(bad) in message and "solver.gains.K_t1" in message
    assert message == cli_error("track", "--scenario", str(bad), "--solver", "hqp")

    with pytest.raises(ValueError, match=r"^<dict>: solver\.gains\.K_t1: expected a number"):
        rcmik.scenario_from_dict(keys)
    keys["solver"] = {"gains_typo": {}}
    with pytest.raises(ValueError, match=r"^mine: solver\.gains_typo: unknown key"):
        rcmik.scenario_from_dict(keys, name="mine")
    with pytest.raises(ValueError, match="missing.yaml: scenario file not found"):
        rcmik.load_scenario(tmp_path / "missing.yaml")


def test_bad_input_raises_value_error():
    with pytest.raises(ValueError) as error:
        rcmik.load_chain(KC2, "base_link", "no_such_link")
    assert "no_such_link" in str(error.value)
    assert str(error.value) == cli_error("kinematics", "--urdf", KC2, "--base", "base_link",
                                         "--tip", "no_such_link", "--q", "0")
    chain = rcmik.load_chain(KC2, "base_link", "link_ee")
    with pytest.raises(ValueError, match="q: expected 11 values, got 3"):
        rcmik.kinematics(chain, [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="no_link"):
        rcmik.kinematics(chain, Q_KC2, trocar=TROCAR, shaft=("interface_link", "no_link"))
    with pytest.raises(ValueError, match="trocar needs shaft"):
        rcmik.kinematics(chain, Q_KC2, trocar=TROCAR)
    with pytest.raises(ValueError) as error:
        rcmik.track(KC2_HELIX, "no_such_solver", points=2)
    # The command line's message, naming the argument instead of its flag.
    assert str(error.value) == cli_error("track", "--scenario", KC2_HELIX, "--solver",
                                         "no_such_solver", "--points", "2").replace(
                                             "--solver: ", "solver: ", 1)
    with pytest.raises(ValueError, match="points: must be between 1 and 1000000 \\(got 0\\)"):
        rcmik.track(KC2_HELIX, "hqp", points=0)
    # The upper bound in the same words (it was the library's "points override").
    with pytest.raises(ValueError, match="points: must be between 1 and 1000000 \\(got 1000001\\)"):
        rcmik.track(KC2_HELIX, "hqp", points=1000001)
    with pytest.raises(ValueError, match="settings.bogus: unknown key"):
        rcmik.Solver("hqp", chain, settings={"bogus": 1})
    # Every solver: key of a scenario file is a settings key (this one was refused).
    rcmik.Solver("hqp3", chain, settings={"objective_curvature": False})
    with pytest.raises(ValueError, match="settings.objective_curvature: expected a bool"):
        rcmik.Solver("hqp3", chain, settings={"objective_curvature": 0})
    with pytest.raises(ValueError, match="settings.gains.K_x: unknown gain"):
        rcmik.Solver("hqp", chain, settings={"gains": {"K_x": 1.0}})
    rcmik.Solver("hqp", chain, settings={"gains": {"K_t1": 2.0}, "max_iterations": 50})
    with pytest.raises(ValueError, match="K_d1"):
        rcmik.Solver("hqp", chain, settings={"gains": {"K_d1": 0.0}})
    # Checked before the stack is built from them (it had said "0 would leave
    # the RCM task out" for -1 and NaN).
    with pytest.raises(ValueError, match=r"settings\.gains\.K_t2 must be a finite number >= 0"):
        rcmik.Solver("hqp", chain, settings={"gains": {"K_t2": -1.0}})
    with pytest.raises(ValueError, match=r"settings\.gains\.K_t2 must be a finite number >= 0"):
        rcmik.Solver("hqp", chain, settings={"gains": {"K_t2": float("nan")}})
    with pytest.raises(ValueError, match="max_time_ms"):
        rcmik.Solver("hqp", chain, settings={"max_time_ms": -1.0})
    with pytest.raises(ValueError, match="solver: "):
        rcmik.Solver("no_such_solver", chain)
    # Numbers out of an int's range and bools are refused by name (they were
    # pybind11's RuntimeError / TypeError, or taken as 1).
    with pytest.raises(ValueError, match="settings.max_iterations: integer out of range"):
        rcmik.Solver("hqp", chain, settings={"max_iterations": 2**31})
    with pytest.raises(ValueError, match="points: integer out of range"):
        rcmik.track(KC2_HELIX, "hqp", points=2**40)
    with pytest.raises(ValueError, match="points: expected an integer, got True"):
        rcmik.track(KC2_HELIX, "hqp", points=True)
    with pytest.raises(ValueError, match=r"shaft: expected \(shaft_from, shaft_to\)"):
        rcmik.kinematics(chain, Q_KC2, trocar=TROCAR, shaft=("interface_link",))
    # A non-number inside a vector argument (it segfaulted) or a complex one.
    for bad in (["a"] * 11, "abc", [1.0, "a"], {"a": 1}, [object()] * 11):
        with pytest.raises(ValueError, match="q: expected a sequence of numbers"):
            rcmik.kinematics(chain, bad)
    with pytest.raises(ValueError, match="q: .* got complex values"):
        rcmik.kinematics(chain, np.zeros(11) + 1j)
    solver = rcmik.Solver("hqp", chain)
    target = rcmik.kinematics(chain, Q_KC2)
    with pytest.raises(ValueError, match="target_position: expected a sequence of numbers"):
        solver.solve(["a", "b", "c"], target["rotation"], Q_KC2)
    with pytest.raises(ValueError, match="target_rotation: expected a 3 x 3 matrix"):
        solver.solve(target["position"], [["a"] * 3] * 3, Q_KC2)
    with pytest.raises(ValueError, match="seed: expected a sequence of numbers"):
        solver.solve(target["position"], target["rotation"], [None, "x"])
    with pytest.raises(ValueError, match="set_trocar: the solver was made without an rcm"):
        solver.set_trocar(TROCAR)


def test_objects_without_init_are_refused():
    """Cls.__new__(Cls) makes an object pybind11 never constructed: reading
    it had crashed the interpreter (a helper's sweep); each is a TypeError."""
    for cls, how in ((rcmik.Chain, "load_chain"), (rcmik.Scenario, "load_scenario"),
                     (rcmik.TrackResult, "track")):
        with pytest.raises(TypeError, match=how):
            cls.__new__(cls)
    solver = rcmik.Solver.__new__(rcmik.Solver)
    for use in (lambda: solver.name, lambda: solver.set_trocar([0.0, 0.0, 0.0]),
                lambda: solver.solve([0.0, 0.0, 0.0], np.eye(3), [0.0] * 9)):
        with pytest.raises(TypeError, match="__init__ was never called"):
            use()


def test_argument_types(kc2_helix):
    """numpy integers and paths are taken as Python's are; arguments of the
    wrong kind are ValueErrors naming the argument (from a helper's sweep:
    np.int64 was 'expected an integer, got 3', the others pybind11's or
    dict()'s TypeError)."""
    import pathlib

    chain = rcmik.load_chain(pathlib.Path(KC2), "base_link", "link_ee")
    assert chain.n == 11
    # Booleans are not joint values (numpy read True as 1.0); a non-finite
    # value is named by its index.
    for q in ([True] + [0.0] * 10, np.zeros(11, dtype=bool)):
        with pytest.raises(ValueError, match="q: expected a sequence of numbers, got booleans"):
            rcmik.kinematics(chain, q)
    # Nor are strings, however given (numpy parsed them as numbers; a helper's sweep).
    for q in (["0.0"] * 11, np.zeros(11).astype(str), np.zeros(11).astype(bytes),
              np.array([0.0] * 10 + ["0.0"], dtype=object)):
        with pytest.raises(ValueError, match="q: expected a sequence of numbers, got strings"):
            rcmik.kinematics(chain, q)
    with pytest.raises(ValueError, match=r"q\[3\]: non-finite value"):
        rcmik.kinematics(chain, [0.0] * 3 + [float("nan")] + [0.0] * 7)
    result = rcmik.track(KC2_HELIX, "hqp", manipulability=np.False_, points=np.int64(3))
    assert result.summary["points"] == 3 and result.summary["manipulability"] is False
    rcmik.Solver("hqp", chain, settings={"max_iterations": np.int64(5), "dt": np.int32(1),
                                         "manipulability": np.True_})
    # numpy's float32 is a number too (it was "expected a number, got 1e-05").
    rcmik.Solver("hqp", chain, settings={"max_error": np.float32(1e-5),
                                         "gains": {"K_d1": np.float32(0.1)}})
    with pytest.raises(ValueError, match=r"settings.max_error: expected a number, got '1e-5' \(str\)"):
        rcmik.Solver("hqp", chain, settings={"max_error": "1e-5"})
    with pytest.raises(ValueError, match="points: expected an integer, got 3.0"):
        rcmik.track(KC2_HELIX, "hqp", points=np.float64(3.0))
    with pytest.raises(ValueError, match="settings.max_iterations: expected an integer"):
        rcmik.Solver("hqp", chain, settings={"max_iterations": np.True_})
    with pytest.raises(ValueError, match="manipulability: expected None, True or False, got 'on'"):
        rcmik.track(KC2_HELIX, "hqp", manipulability="on", points=2)
    # An unknown solver is named as track's argument, not as the CLI's --solver.
    with pytest.raises(ValueError, match=r"^solver: unknown solver 'bogus'"):
        rcmik.track(KC2_HELIX, "bogus", points=2)
    # A NUL had cut the path short (the file before it was loaded), an empty
    # stack text had been the paper's stack, base_dir=5 a TypeError.
    with pytest.raises(ValueError, match="urdf: the path .* holds a NUL character"):
        rcmik.load_chain(KC2 + "\0/does/not/exist", "base_link", "link_ee")
    with pytest.raises(ValueError, match="Solver tasks: empty text"):
        rcmik.Solver("hqp", chain, tasks="  ")
    with pytest.raises(ValueError, match="base_dir: expected a file path"):
        rcmik.scenario_from_dict({"description": "x"}, base_dir=5)
    with pytest.raises(ValueError, match=r"rcm: expected None or a dict"):
        rcmik.Solver("hqp", chain, [1, 2, 3])
    with pytest.raises(ValueError, match="rcm.shaft_from: expected a link name"):
        rcmik.Solver("hqp", chain, {"trocar": TROCAR, "shaft_from": 1, "shaft_to": "x"})
    with pytest.raises(ValueError, match="settings: expected None or a dict"):
        rcmik.Solver("hqp", chain, None, [1])
    with pytest.raises(ValueError, match="settings.gains: expected a dict"):
        rcmik.Solver("hqp", chain, settings={"gains": 1.0})
    with pytest.raises(ValueError, match="settings: keys must be strings"):
        rcmik.Solver("hqp", chain, settings={1: 1.0})
    with pytest.raises(ValueError, match="tip: expected a link name"):
        rcmik.load_chain(KC2, "base_link", None)
    # None for a path, a chain or a name is named too (a helper's sweep: it
    # was pybind's TypeError, a dump of the signatures).
    with pytest.raises(ValueError, match="urdf: expected a file path, got None"):
        rcmik.load_chain(None, "base_link", "link_ee")
    with pytest.raises(ValueError, match="chain: expected a Chain"):
        rcmik.Solver("hqp", None)
    with pytest.raises(ValueError, match="name: expected a solver name, got None"):
        rcmik.Solver(None, chain)
    with pytest.raises(ValueError, match="scenario: expected a file path, got None"):
        rcmik.track(None, "hqp")
    with pytest.raises(ValueError, match="solver: expected a solver name, got None"):
        rcmik.track(KC2_HELIX, None)
    # A number given as a Python string is a quoted number, however written
    # ('1e-5' was taken as a number, '0.00001' refused).
    _, keys = kc2_helix
    for text in ("1e-5", "1e3", "0.00001", "10"):
        bad = dict(keys, solver=dict(keys["solver"], max_error=text))
        with pytest.raises(ValueError, match="solver.max_error: expected a number, got the string"):
            rcmik.scenario_from_dict(bad)
    # Values YAML would write as something else are refused by key (a helper's
    # sweep: bytes became a base64 !!binary file name, a set "a mapping").
    for bad, message in ((dict(keys, chain=dict(keys["chain"], urdf=b"kc2.urdf")),
                          "chain.urdf: expected a string, number, bool, list or dict, got bytes"),
                         (dict(keys, q0=set(keys["q0"])), "q0: expected a string, .* got set"),
                         (dict(keys, q0=[0.0, 1j]), r"q0\[1\]: expected .* got complex")):
        with pytest.raises(ValueError, match=message):
            rcmik.scenario_from_dict(bad)
    with pytest.raises(ValueError, match=r"tasks\[1\]\[0\].type: expected .* got bytes"):
        rcmik.Solver("hqp", chain, tasks=[["rcm"], [{"type": b"pose"}]])


@pytest.mark.parametrize("name", ["hqp", "nsp", "ceres"])
def test_solver_object(name, kc2_helix):
    if name not in dict(rcmik.solvers()):
        pytest.skip(f"solver {name!r} is not in this build (its backend is off)")
    chain = rcmik.load_chain(KC2, "base_link", "link_ee")
    rcm = {"trocar": TROCAR, "shaft_from": "interface_link", "shaft_to": "pitch_link_1"}
    # A reachable target: the tip at a configuration solved onto the RCM.
    start = rcmik.track(kc2_helix[0], "hqp", manipulability=False, points=2).points["q"][0]
    target = rcmik.kinematics(chain, start)
    solver = rcmik.Solver(name, chain, rcm=rcm, settings={"manipulability": False,
                                                          "max_time_ms": 50.0})
    assert solver.name == name
    seed = start + 0.01
    result = solver.solve(target["position"], target["rotation"], seed)
    assert result["status"] == "converged", result
    assert result["q"].shape == (11,)
    assert result["pose_error"] < 1e-5 and result["rcm_error"] < 1e-5
    check = rcmik.kinematics(chain, result["q"], trocar=TROCAR,
                             shaft=("interface_link", "pitch_link_1"))
    np.testing.assert_allclose(check["position"], target["position"], atol=1e-5)
    assert check["rcm"]["error"] == pytest.approx(result["rcm_error"], abs=1e-12)
    assert result["shaft_fraction"] == pytest.approx(check["rcm"]["shaft_fraction"], abs=1e-12)
    assert result["manipulability"] == pytest.approx(check["manipulability"], rel=1e-9)
    assert result["solve_time_us"] > 0 and result["iterations"] >= 0
    with pytest.raises(ValueError, match="target_rotation: not a rotation"):
        solver.solve(target["position"], 2 * target["rotation"], seed)
    with pytest.raises(ValueError, match="seed: expected 11 values"):
        solver.solve(target["position"], target["rotation"], seed[:3])
    # A seed outside the limits is refused, as in an `rcmik ik` seeds file.
    outside = start.copy()
    outside[0] = chain.upper[0] + 1.0
    with pytest.raises(ValueError, match=r"seed\[0\] \(joint joint_1\): .* is outside the "
                                         r"joint limits"):
        solver.solve(target["position"], target["rotation"], outside)


def test_solve_with_carry_is_track(tmp_path):
    """solve(..., carry=True) over a path's targets, each seeded with the last
    answer, is `track`, which carries the optimisation phase's state from
    point to point: the same q at every point. Without it each solve starts
    that phase afresh, and the q differ for some solver (a helper's sweep: a
    Python loop could not reproduce track with the optimisation on)."""
    chain = rcmik.load_chain(KC2, "base_link", "link_ee")
    q0 = np.array(Q_KC2)
    start = rcmik.kinematics(chain, q0)
    rotation = np.array(start["rotation"])
    positions = [np.array(start["position"]) + [0.0, 0.004 * i, 0.002 * i] for i in range(1, 7)]
    # The rotation as a quaternion (qw, qx, qy, qz) for the path file.
    w = 0.5 * np.sqrt(max(0.0, 1.0 + np.trace(rotation)))
    quaternion = [w, (rotation[2, 1] - rotation[1, 2]) / (4 * w),
                  (rotation[0, 2] - rotation[2, 0]) / (4 * w), (rotation[1, 0] - rotation[0, 1]) / (4 * w)]
    path = tmp_path / "path.csv"
    path.write_text("x,y,z,qw,qx,qy,qz\n" + "".join(
        ",".join("%.17g" % v for v in list(p) + quaternion) + "\n" for p in positions))
    scenario = rcmik.scenario_from_dict({
        "chain": {"urdf": KC2, "base": "base_link", "tip": "link_ee"}, "q0": list(q0),
        "path": {"type": "csv", "file": str(path)}, "solver": {"max_time_ms": 1.0e6}})
    differs_without = []
    for name in ("hqp", "hqp3", "nsp"):
        tracked = rcmik.track(scenario, name, manipulability=True).points["q"]
        for carry in (True, False):
            solver = rcmik.Solver(name, chain, settings={"max_time_ms": 1.0e6})
            seed, qs = q0, []
            for position in positions:
                result = solver.solve(position, rotation, seed, carry=carry)
                qs.append(result["q"])
                if result["status"] in ("converged", "fallback"):
                    seed = result["q"]
            gap = np.abs(np.array(qs) - tracked).max()
            if carry:
                assert gap < 1e-9, (name, gap)
            else:
                differs_without.append(gap > 1e-6)
    assert any(differs_without), "the path no longer shows what carry changes"
    with pytest.raises(ValueError, match="carry: expected True or False"):
        solver.solve(positions[0], rotation, q0, carry="yes")


def test_solver_with_a_stack_matches_command_line(tmp_path):
    """Solver(tasks=...) takes a scenario file's stack, as `rcmik ik --tasks`.

    On KC-2 with the RCM, a tip position 1 cm off q0's with the identity
    rotation: the paper's stack stalls on the rotation (measured: position
    1.7 cm off, pose error 0.017), [[rcm], [position]] converges with the position and RCM
    met by forward kinematics; the list, the YAML text and the command line
    give the same q.
    """
    chain = rcmik.load_chain(KC2, "base_link", "link_ee")
    rcm = {"trocar": TROCAR, "shaft_from": "interface_link", "shaft_to": "pitch_link_1"}
    shaft = (rcm["shaft_from"], rcm["shaft_to"])
    q0 = np.array(Q_KC2)
    position = np.array(rcmik.kinematics(chain, q0)["position"]) + [0.01, 0.0, -0.01]
    rotation = np.eye(3)
    settings = {"manipulability": False, "max_time_ms": 1000.0}  # as the ik run below
    paper = rcmik.Solver("hqp", chain, rcm, settings).solve(position, rotation, q0)
    assert paper["status"] != "converged"
    as_list = rcmik.Solver("hqp", chain, rcm, settings, tasks=[["rcm"], ["position"]]).solve(
        position, rotation, q0)
    as_text = rcmik.Solver("hqp", chain, rcm, settings, tasks="[[rcm], [position]]").solve(
        position, rotation, q0)
    assert as_list["status"] == "converged", as_list
    check = rcmik.kinematics(chain, as_list["q"], trocar=TROCAR, shaft=shaft)
    assert np.linalg.norm(np.array(check["position"]) - position) < 1e-5
    assert check["rcm"]["error"] < 1e-5
    assert as_list["pose_error"] > 0.1  # the rotation is not a task
    np.testing.assert_array_equal(as_text["q"], as_list["q"])

    targets = tmp_path / "targets.csv"
    targets.write_text("%.17g,%.17g,%.17g,1,0,0,0\n" % tuple(position))
    seeds = tmp_path / "seeds.csv"
    seeds.write_text(",".join("%.17g" % v for v in q0) + "\n")
    run_cli("ik", "--urdf", KC2, "--base", "base_link", "--tip", "link_ee", "--targets",
            str(targets), "--seeds", str(seeds), "--solver", "hqp", "--max-time-ms", "1000",
            "--trocar", ",".join(map(str, TROCAR)), "--shaft-from", shaft[0], "--shaft-to",
            shaft[1], "--tasks", "[[rcm], [position]]", "--out", str(tmp_path))
    with open(tmp_path / "results.csv") as f:
        row = next(csv.DictReader(f))
    assert row["status"] == as_list["status"]
    np.testing.assert_array_equal([float(row[f"q_{i + 1}"]) for i in range(chain.n)],
                                  as_list["q"])

    with pytest.raises(ValueError, match=r"Solver tasks: tasks\[1\]\[0\]: unknown task type "
                                         r"'bogus'"):
        rcmik.Solver("hqp", chain, rcm, tasks=[["rcm"], ["bogus"]])
    with pytest.raises(ValueError, match=r"Solver tasks: tasks\[0\]\[0\]: rcm: no RCM is given"):
        rcmik.Solver("hqp", chain, tasks=[["rcm"], ["position"]])
    with pytest.raises(ValueError, match="Solver tasks: expected a list"):
        rcmik.Solver("hqp", chain, rcm, tasks=3)
    plane = {"type": "distance", "frame": "link_ee", "plane": {"point": [0, 0, 0],
                                                               "normal": [0, 0, 1]}}
    with pytest.raises(ValueError, match="nsp: constraints\\[0\\] 'distance' is an inequality"):
        rcmik.Solver("nsp", chain, rcm, constraints=[plane])
    with pytest.raises(ValueError, match=r"Solver constraints: constraints\[0\]: distance.frame: "
                                         r"link 'nowhere'"):
        rcmik.Solver("hqp", chain, rcm, constraints=[dict(plane, frame="nowhere")])

    # min_clearance: the tip's height over the plane z = 0.1 by forward
    # kinematics of q; inf without a distance task or constraint.
    raised = dict(plane, plane={"point": [0, 0, 0.1], "normal": [0, 0, 1]})
    held = rcmik.Solver("hqp", chain, rcm, settings, constraints=[raised]).solve(
        position, rotation, q0)
    height = rcmik.kinematics(chain, held["q"])["position"][2] - 0.1
    assert held["min_clearance"] == pytest.approx(height, abs=1e-12)
    assert as_list["min_clearance"] == float("inf")


INSERTION_URDF = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "data",
                              "insertion_shaft_vanishes.urdf")


def test_seed_where_the_shaft_vanishes():
    """A seed at which the shaft frames coincide is refused, as in `rcmik ik`."""
    chain = rcmik.load_chain(INSERTION_URDF, "base", "tip")
    solver = rcmik.Solver("hqp", chain, {"trocar": [0, 0, 0.4], "shaft_from": "a",
                                         "shaft_to": "b"})
    with pytest.raises(ValueError, match="seed: the shaft frames' origins coincide at this seed"):
        solver.solve([0.1, 0, 0.5], np.eye(3), [0.0, 0.0, 0.0])
    result = solver.solve([0.1, 0, 0.5], np.eye(3), [0.0, 0.05, 0.0])
    assert np.isfinite(result["rcm_error"])
    assert np.isnan(rcmik.Solver("hqp", chain).solve([0.1, 0, 0.5], np.eye(3),
                                                     [0.0, 0.05, 0.0])["shaft_fraction"])


# Run in a fresh interpreter, so that the threads are the first to make
# numpy arrays (pybind11 initialises numpy's C API lazily) and a crash of
# the linear solver (MUMPS, under ipopt) fails the test instead of pytest.
THREADS_SCRIPT = r"""
import sys, threading
import numpy as np
import rcmik
scenario, urdf, name = sys.argv[1], sys.argv[2], sys.argv[3]
points = {}
def track(k):
    points[k] = rcmik.track(scenario, name, points=5).summary["points"]
threads = [threading.Thread(target=track, args=(k,)) for k in range(2)]
for t in threads: t.start()
for t in threads: t.join()
chain = rcmik.load_chain(urdf, "base_link", "link_ee")
q = np.array([0.0, -0.17, 0.0, 1.31, 0.0, 1.57, 0.0, 0.1, -0.1, 0.05, 0.2])
target = rcmik.kinematics(chain, q)
shared = rcmik.Solver(name, chain)
statuses = []
def solve():
    for _ in range(20):
        r = shared.solve(target["position"], target["rotation"], q + 0.01)
        assert np.isfinite(r["q"]).all()
        statuses.append(r["status"])
threads = [threading.Thread(target=solve) for _ in range(2)]
for t in threads: t.start()
for t in threads: t.join()
print(points[0], points[1], len(statuses), sorted(set(statuses)))
"""


@pytest.mark.parametrize("name", ["ipopt", "hqp"])
def test_solvers_in_threads(name, tmp_path):
    """Two threads: each its own track, then one Solver shared (solves serialised)."""
    if name not in dict(rcmik.solvers()):
        pytest.skip(f"solver {name!r} is not in this build (its backend is off)")
    script = tmp_path / "threads.py"
    script.write_text(THREADS_SCRIPT)
    proc = subprocess.run([sys.executable, str(script), KC2_HELIX, KC2, name],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    words = proc.stdout.split()
    assert words[:3] == ["5", "5", "40"], proc.stdout
    # A solve that waited for the other thread's ipopt call may end on its
    # clock (fallback, time_budget); none may fail otherwise.
    for status in ("numerical_error", "infeasible"):
        assert status not in proc.stdout, proc.stdout

