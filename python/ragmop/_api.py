"""The functions of the module: simulate, run, study, dispersions, read_oem."""

import json
import os

from . import _core, _tables
from ._case import as_case
from ._errors import ValidationError
from ._flight import Flight, Result


def _valid_json(case):
    case = as_case(case)
    issues = case.validate()
    if issues:
        raise ValidationError(issues)
    return case.to_json()


def _out(out):
    return None if out is None else os.fspath(out)


def simulate(case, out=None):
    """Flies the case's nominal (``ragmop simulate``): a Flight. With ``out`` the files
    of ``ragmop simulate --out`` are written there too."""
    return Flight(_core.simulate(_valid_json(case), _out(out)))


def run(case, workers=0, progress=None, out=None):
    """Optimises the case (``ragmop run``) on ``workers`` in-process slots (0: one per
    core): a Result. ``progress(record)`` is called after every iteration with a dict
    (iteration, step_kind, payoff, worst_error_in_end, max_pcon, qy, e2, optimality,
    trajectories, ...); returning False stops the run (status "aborted"). With
    ``out`` the files of ``ragmop run --out`` are written there."""
    text = _valid_json(case)
    core = _core.run(text, int(workers), progress, _out(out))
    return Result(core, _core.problem(text))


def study(study, workers=0, out=None):
    """Runs a trade study file (``ragmop study``): the study.csv table (a pandas
    DataFrame, or a numpy structured array without pandas). study.csv rounds numbers to
    10 significant digits; the DataFrame's ``attrs["study"]`` is the study.json content,
    each case's summary values in full."""
    core = _core.study(os.fspath(study), int(workers), _out(out))
    t = _tables.table(core["csv"])
    if hasattr(t, "attrs"):
        t.attrs["study"] = json.loads(core["json"])
    return t


def dispersions(file, workers=0, out=None):
    """Runs a dispersion analysis file (``ragmop dispersions``): the samples.csv table
    (DataFrame or structured array). Its statistics.json content is the table's
    ``attrs["statistics"]`` (DataFrame) or not kept (structured array): pass ``out``."""
    core = _core.dispersions(os.fspath(file), int(workers), _out(out))
    t = _tables.table(core["csv"])
    if hasattr(t, "attrs"):
        t.attrs["statistics"] = json.loads(core["statistics"])
    return t


def read_oem(path):
    """A trajectory.oem read back by the C++ reader: {"header": {...}, "segments":
    [{"metadata": {...}, "epochs": [...], "states": [(x, y, z, vx, vy, vz) km, km/s]}]}."""
    return _core.read_oem(os.fspath(path))
