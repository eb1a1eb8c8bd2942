"""ragmop.Client: a running ragmop-coordinator from Python, over the same DDS topics
and configuration rules as ``ragmop submit / watch / cases / workers / fetch``."""

import json
import os
from pathlib import Path

from . import _core
from ._case import Case
from ._errors import ValidationError


def _payload(item):
    """The JSON text a CaseRequest carries: a case as it is; a study or dispersion file
    with its base case inline (as ``ragmop submit`` sends them)."""
    if isinstance(item, Case):
        return item.to_json()
    if isinstance(item, dict):
        return json.dumps(item)
    path = Path(os.fspath(item))
    doc = json.loads(_core.load_json(str(path)))
    is_study = "variations" in doc
    is_dispersions = "inputs" in doc and "samples" in doc and "stages" not in doc
    if (is_study or is_dispersions) and isinstance(doc.get("base"), str):
        base_path = path.parent / doc["base"]
        if is_dispersions:
            doc.setdefault("base_source", str(base_path))
        doc["base"] = json.loads(_core.load_json(str(base_path)))
    return json.dumps(doc)


class Client:
    """``Client(dds_config=None, secure=None)``: one DDS participant of the client role.
    dds_config: a Cyclone DDS XML file (else CYCLONEDDS_URI, else loopback only); secure:
    the folder of a test PKI (README "Security") for the secure profile."""

    def __init__(self, dds_config=None, secure=None, timeout_s=30.0):
        self._session = _core.ClientSession(os.fspath(dds_config) if dds_config else "",
                                            os.fspath(secure) if secure else "")
        self.timeout_s = timeout_s

    @property
    def domain_id(self):
        return self._session.domain_id

    def submit(self, case_or_study):
        """Submits a Case, a case dict, or a case / study / dispersion file; returns the
        id the coordinator gave it. Raises ValidationError when the coordinator
        rejects it (its "POINTER: message" lines as the issues)."""
        reply = self._session.submit(_payload(case_or_study), self.timeout_s)
        if not reply["accepted"]:
            issues = []
            for line in reply["messages"]:
                pointer, _, message = line.partition(": ")
                issues.append(("" if pointer == "/" else pointer, message))
            raise ValidationError(issues)
        return reply["id"]

    def watch(self, id, timeout_s=None):
        """An iterator of the progress records of a case (or of a study's member cases)
        until it has ended; the final record is {"result": ...} with the case's exit
        code, status and summary (or the study's table). timeout_s: give up (TimeoutError)
        when nothing arrives for that long; None waits as long as it runs."""
        idle = 0.0
        while True:
            got = self._session.poll(id, 1.0)
            for record in got["progress"]:
                yield record
            if got["result"] is not None:
                result = dict(got["result"])
                if "summary_json" in result:
                    result["summary"] = json.loads(result.pop("summary_json") or "null")
                yield {"result": result}
                return
            idle = 0.0 if got["progress"] else idle + 1.0
            if timeout_s is not None and idle >= timeout_s:
                raise TimeoutError(f"nothing about {id} for {timeout_s} s: is the coordinator running?")

    def cases(self, listen_s=2.0):
        """The coordinator's cases (id, name, state, iteration, payoff, message, study)."""
        return self._session.cases(listen_s)

    def workers(self, listen_s=2.0):
        """The live workers (id, host, pid, slots, free slots, jobs)."""
        return self._session.workers(listen_s)

    def fetch(self, id, out):
        """Writes every file the coordinator holds for id under out; returns the paths."""
        out = Path(os.fspath(out))
        n = self._session.fetch(id, str(out), self.timeout_s)
        if n < 0:
            raise RuntimeError(f"fetch {id}: the coordinator has no files for it (see the message above)")
        return sorted(p for p in out.rglob("*") if p.is_file())
