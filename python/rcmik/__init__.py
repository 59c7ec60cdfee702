"""rcmik: constrained inverse kinematics of surgical robots, from Python.

The functions mirror the command line (README.md, "Python"):

    chain = rcmik.load_chain(urdf, base, tip)        # .joint_names, .lower, .upper, .n
    rcmik.kinematics(chain, q, trocar=None, shaft=None)  # `rcmik kinematics` as numpy
    rcmik.solvers()                                  # [(name, description), ...]
    scenario = rcmik.load_scenario(path)             # or rcmik.scenario_from_dict(d)
    result = rcmik.track(scenario, "hqp")            # .summary (`rcmik track`), .points
    solver = rcmik.Solver("hqp", chain, rcm=None, settings=None, tasks=None, constraints=None)
    solver.solve(target_position, target_rotation, seed)

Bad input (files, keys, links, sizes) raises ValueError with the command
line's message.
"""

import os

from ._rcmik import Chain, Scenario, TrackResult, kinematics, solvers
from ._rcmik import _Solver
from ._rcmik import load_chain as _load_chain
from ._rcmik import load_scenario as _load_scenario
from ._rcmik import _scenario_from_yaml, _track

__all__ = [
    "Chain",
    "Scenario",
    "Solver",
    "TrackResult",
    "kinematics",
    "load_chain",
    "load_scenario",
    "scenario_from_dict",
    "solvers",
    "track",
]


def _path(value, key):
    """A file path argument as a str; ValueError naming `key` otherwise (a
    NUL in it had cut the path short: open() refuses one too)."""
    path = os.fspath(value) if isinstance(value, (str, os.PathLike)) else None
    if not isinstance(path, str):
        raise ValueError(f"{key}: expected a file path, got {value!r}")
    if "\0" in path:
        raise ValueError(f"{key}: the path {path!r} holds a NUL character")
    return path


def _name(value, key, what):
    """A name argument (a link, a solver); ValueError naming `key` otherwise."""
    if not isinstance(value, str):
        raise ValueError(f"{key}: expected {what}, got {value!r}")
    return value


def load_chain(urdf, base, tip):
    """The chain of a URDF file from link `base` to link `tip`."""
    return _load_chain(_path(urdf, "urdf"), _name(base, "base", "a link name"),
                       _name(tip, "tip", "a link name"))


def load_scenario(path):
    """A scenario file (docs/scenarios.md lists the keys)."""
    return _load_scenario(_path(path, "path"))


def scenario_from_dict(d, base_dir=None, name="<dict>"):
    """A scenario from the keys of a scenario file as a dict.

    The dict is written as YAML and read by the scenario file loader, so the
    keys, checks and messages are those of a file; `name` stands for the file
    in messages, and the scenario's name (Scenario.name, the summaries'
    "scenario") is its stem, as for a file: "a/b.yaml" gives "b". Relative paths (chain.urdf, path.file)
    resolve against `base_dir` (default: the current directory).
    """
    import yaml  # python3-yaml

    if not isinstance(d, dict):
        raise ValueError(f"{name}: expected a dict of scenario keys, got {type(d).__name__}")
    text = yaml.dump(_plain(d), Dumper=_quoting_dumper(), default_flow_style=None,
                     sort_keys=False)
    return _scenario_from_yaml(text, name, _path(base_dir, "base_dir") if base_dir is not None else "")


def track(scenario, solver, manipulability=None, points=None):
    """`rcmik track`: follows the scenario's path with one solver.

    `scenario`: a Scenario or a scenario file path; `manipulability`: None
    (the scenario's setting), True or False; `points`: resamples the path.
    Returns a TrackResult: .summary is the dict `rcmik track` prints, .points
    a dict of numpy arrays keyed like points.csv's columns (q as (N, n)).
    """
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(_path(scenario, "scenario"))
    return _track(scenario, _name(solver, "solver", "a solver name"), manipulability, points)


class Solver(_Solver):
    """One solver set up for a chain, for control loops.

    `rcm`: None or {"trocar": [x, y, z], "shaft_from": link, "shaft_to":
    link}; `settings`: a dict of a scenario file's `solver:` keys
    (docs/scenarios.md "solver"), each left out at its default there: so
    the manipulability optimisation is on unless settings has
    "manipulability": False (`rcmik ik` has it off unless --manipulability
    on); `tasks` and `constraints`: what a scenario file's keys of
    those names hold, as lists (e.g. [["rcm"], ["position"]]) or YAML text;
    None: the solver's arrangement of the paper's tasks (`rcmik ik --tasks`
    reads the same). solve(target_position, target_rotation, seed) returns
    a dict: q, status, iterations, pose_error, rcm_error, manipulability,
    shaft_fraction (NaN without an rcm), min_clearance (m; inf without a
    distance task or constraint), solve_time_us, limit_clamps,
    limit_violation, clock_cut, message (Solver.solve's docstring).
    """

    def __init__(self, name, chain, rcm=None, settings=None, tasks=None, constraints=None):
        if not isinstance(chain, Chain):
            raise ValueError(f"chain: expected a Chain (rcmik.load_chain), got {chain!r}")
        super().__init__(_name(name, "name", "a solver name"), chain, rcm, settings, _yaml_text(tasks, "tasks"),
                         _yaml_text(constraints, "constraints"))


def _yaml_text(value, key):
    """A stack argument of Solver as the YAML text of a scenario file's value."""
    if value is None:
        return ""
    if isinstance(value, str):
        if not value.strip():  # had been read as None: the paper's stack
            raise ValueError(f"Solver {key}: empty text (None gives the default)")
        return value
    if not isinstance(value, (list, tuple)):
        raise ValueError(f"Solver {key}: expected a list (or YAML text), got {type(value).__name__}")
    import yaml  # python3-yaml

    return yaml.dump(_plain(value, key), Dumper=_quoting_dumper(), default_flow_style=True)


def _quoting_dumper():
    """A YAML dumper that quotes every string, so that a Python str is read
    as a string, as a quoted value of a scenario file is: PyYAML leaves
    '1e-5' unquoted (YAML 1.1 reads it as a string), and the loader would
    take it for a number, while it quotes '0.00001'."""
    import yaml  # python3-yaml

    class QuotingDumper(yaml.SafeDumper):
        pass

    QuotingDumper.add_representer(
        str, lambda dumper, s: dumper.represent_scalar("tag:yaml.org,2002:str", s, style='"'))
    return QuotingDumper


def _plain(value, key=""):
    """numpy scalars and arrays, and paths, in a scenario dict as plain Python values;
    any other value that is not a str, number, bool, None, list, tuple or dict (bytes, a
    set, an object) is refused, naming its key, before YAML would write it as something else
    (bytes as a base64 !!binary, a set as a mapping)."""
    def at(sub):
        return f"{key}.{sub}" if key else str(sub)

    if isinstance(value, dict):
        return {k: _plain(v, at(k)) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v, f"{key}[{i}]") for i, v in enumerate(value)]
    if hasattr(value, "tolist"):  # numpy array or scalar
        return _plain(value.tolist(), key)
    if isinstance(value, os.PathLike):  # pathlib.Path: a path as a file has it
        return os.fspath(value)
    if value is None or isinstance(value, (str, bool, int, float)):
        return value
    raise ValueError(f"{key or 'value'}: expected a string, number, bool, list or dict, "
                     f"got {type(value).__name__}")
