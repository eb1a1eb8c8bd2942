"""Flight (one trajectory) and Result (one optimisation) of the Python module."""

import json

import numpy as np

from . import _tables
from ._case import Case


class Flight:
    """A flown trajectory.

    ``columns``: the trajectory.csv column names. ``flight[name]`` (or ``flight.rows[name]``)
    is that column over the print and event rows as a numpy array (``event`` holds the
    summary.json event names, "" for a periodic print); ``flight.dense[name]`` the same
    over the dense rows of trajectory-dense.csv (prints, events and integrator steps).
    ``events``: a list of dicts (event name, time and the row of each event point).
    ``payoff`` and ``weights``: summary.json's blocks (None when absent); ``summary``
    the whole summary.json content.
    """

    def __init__(self, core):
        self.status = core["status"]
        self.message = core["message"]
        self.trajectory_csv = core["trajectory_csv"]
        self.columns, self.rows = _tables.columns(core["trajectory_csv"])
        _, self.dense = _tables.columns(core["dense_csv"])
        self.summary = json.loads(core["summary"])
        self.warnings = list(core.get("warnings", []))

    def __getitem__(self, name):
        return self.rows[name]

    def __len__(self):
        return len(self.rows.get("time_s", ()))

    @property
    def ok(self):
        return self.status == "completed"

    @property
    def payoff(self):
        return self.summary.get("payoff")

    @property
    def weights(self):
        return self.summary.get("weights")

    @property
    def events(self):
        out = []
        names = self.rows.get("event", np.array([]))
        for i, name in enumerate(names):
            if name:
                out.append({"event": str(name), **{c: self.rows[c][i] for c in self.columns if c != "event"}})
        return out

    def table(self, dense=False):
        """The rows (or dense rows) as a DataFrame (pandas) or structured array."""
        src = self.dense if dense else self.rows
        if _tables._pd is not None:
            return _tables._pd.DataFrame({c: src[c] for c in self.columns}, columns=self.columns)
        n = len(src["time_s"])
        out = np.empty(n, dtype=[(c, src[c].dtype if src[c].dtype.kind == "f" else object) for c in self.columns])
        for c in self.columns:
            out[c] = src[c]
        return out

    def __repr__(self):
        return f"ragmop.Flight({self.status!r}, {len(self)} rows)"


def _at_targets(summary):
    """φ − Σ tf_i e_i: the payoff with every constraint met (first order), from the
    trade factors (payoff per unit of constraint) and the errors; summary.json's own
    payoff.at_targets when it has one."""
    payoff = summary.get("payoff") or {}
    if "at_targets" in payoff:
        return payoff["at_targets"]
    value = payoff.get("value")
    if value is None:
        return None
    total = value
    for c in summary.get("constraints") or []:
        tf = (c.get("trade_factor") or {}).get("value")
        err = c.get("error")
        if tf is None or err is None:
            return None
        total -= tf * err
    return total


class Result:
    """An optimisation run (``ragmop.run``).

    ``status`` / ``message`` / ``converged``; ``payoff`` (value in its unit),
    ``payoff_unit``; ``at_targets`` (payoff corrected to the constraint targets);
    ``parameters`` (dicts: name, unit, initial, optimized, lower, upper);
    ``constraints`` (dicts: name, unit, value, target, error, tolerance, trade_factor,
    active); ``optimality`` (summary.json's block); ``iterations`` (iterations.csv as a
    structured array); ``flight`` (the final Flight); ``converged_case()`` (a Case of the
    final parameters, converged-case.json); ``summary`` (the whole summary.json).
    """

    def __init__(self, core, problem):
        self.summary = json.loads(core["summary"])
        self.exit_code = core["exit_code"]
        self.stopped_by_callback = bool(core["stopped_by_callback"])
        self.iterations = _tables.structured(core["iterations_csv"])
        self.iterations_csv = core["iterations_csv"]
        self._converged = json.loads(core["converged_case"])
        self.flight = Flight({**core, "warnings": []})
        s = self.summary
        self.status = s.get("status")
        self.message = s.get("message")
        payoff = s.get("payoff") or {}
        self.payoff = payoff.get("value")
        self.payoff_unit = payoff.get("unit")
        self.at_targets = _at_targets(s)
        self.optimality = s.get("optimality")
        values = {p["name"]: p for p in s.get("parameters") or []}
        self.parameters = []
        for p in problem.get("parameters", []):
            entry = values.get(p["name"], {})
            self.parameters.append({"name": p["name"], "unit": p["unit"], "initial": p["initial"],
                                    "optimized": entry.get("value"), "lower": p["lower"], "upper": p["upper"]})
        self.constraints = []
        for c in s.get("constraints") or []:
            self.constraints.append({"name": c.get("name"), "unit": c.get("unit"), "value": c.get("value"),
                                     "target": c.get("target"), "error": c.get("error"),
                                     "tolerance": c.get("tolerance"),
                                     "trade_factor": (c.get("trade_factor") or {}).get("value"),
                                     "active": c.get("active")})

    @property
    def converged(self):
        return self.status == "converged"

    def converged_case(self):
        return Case(self._converged)

    def __repr__(self):
        return f"ragmop.Result({self.status!r}, payoff={self.payoff!r} {self.payoff_unit or ''})"
