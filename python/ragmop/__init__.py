"""RAGMOP from Python: cases, trajectories, optimisation runs, studies, dispersions and
the coordinator, over the same C++ library as the ``ragmop`` command line (same bits
for the same case and slot count).

    import ragmop
    case = ragmop.Case.load("configs/cases/shuttle-1972-sample.json")
    flight = ragmop.simulate(case)                      # the nominal: numpy columns
    result = ragmop.run(case, workers=2)                # the optimisation
    table = ragmop.study("configs/studies/demo-grid.json", workers=2)

Build: the project's CMake builds this package into ``build/python``
(``PYTHONPATH=build/python python3 -c 'import ragmop'``).
"""

from ._case import Case
from ._errors import ValidationError
from ._flight import Flight, Result
from ._api import simulate, run, study, dispersions, read_oem
from ._client import Client

__all__ = ["Case", "ValidationError", "Flight", "Result", "simulate", "run", "study", "dispersions",
           "read_oem", "Client"]
