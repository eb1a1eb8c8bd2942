"""ragmop.Client against a real ragmop-coordinator and ragmop-worker on loopback DDS
(DDS domain 191 + RAGMOP_TEST_DOMAIN_OFFSET, the embedded loopback configuration)."""

import json
import os
import subprocess
import time

import pytest

from conftest import BIN, DEMO, cli, without_wall_time

DOMAIN = 191 + int(os.environ.get("RAGMOP_TEST_DOMAIN_OFFSET", "0"))


def wait_for(path, text, seconds):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if path.exists() and text in path.read_text(errors="replace"):
            return True
        time.sleep(0.1)
    return False


@pytest.fixture
def services(tmp_path, monkeypatch):
    monkeypatch.setenv("RAGMOP_DDS_DOMAIN", str(DOMAIN))
    env = dict(os.environ, RAGMOP_DDS_DOMAIN=str(DOMAIN))
    env.pop("CYCLONEDDS_URI", None)  # the embedded loopback configuration
    monkeypatch.delenv("CYCLONEDDS_URI", raising=False)
    logs = {n: tmp_path / f"{n}.log" for n in ("coordinator", "worker")}
    procs = []
    with open(logs["coordinator"], "w") as log:
        procs.append(subprocess.Popen([str(BIN / "ragmop-coordinator"), "--results", str(tmp_path / "results"),
                                       "--no-http"], stdout=log, stderr=subprocess.STDOUT, env=env))
    assert wait_for(logs["coordinator"], "results in", 30), logs["coordinator"].read_text()
    with open(logs["worker"], "w") as log:
        procs.append(subprocess.Popen([str(BIN / "ragmop-worker"), "--slots", "2", "--id", "pyw"], stdout=log,
                                      stderr=subprocess.STDOUT, env=env))
    assert wait_for(logs["coordinator"], "worker pyw joined", 30), logs["coordinator"].read_text()
    yield tmp_path
    for p in procs:
        p.terminate()
    for p in procs:
        try:
            p.wait(timeout=20)
        except subprocess.TimeoutExpired:
            p.kill()


def test_client_round_trip(services, tmp_path):
    import ragmop

    client = ragmop.Client()
    assert client.domain_id == DOMAIN
    workers = client.workers(listen_s=2.0)
    assert [w["worker_id"] for w in workers] == ["pyw"]
    assert workers[0]["slots"] == 2

    case_id = client.submit(ragmop.Case.load(DEMO))
    records = list(client.watch(case_id, timeout_s=120))
    assert "result" in records[-1]
    progress, result = records[:-1], records[-1]["result"]
    assert progress and all(r["case_id"] == case_id for r in progress)
    assert [r["iteration"] for r in progress] == sorted(r["iteration"] for r in progress)
    assert result["status"] == "converged" and result["exit_code"] == 0

    # The coordinator's answer is the embedded run's, bit for bit (any worker count).
    embedded = ragmop.run(ragmop.Case.load(DEMO), workers=1).summary
    for key in ("status", "payoff", "parameters", "constraints"):
        assert result["summary"][key] == embedded[key], key

    listed = {c["case_id"]: c for c in client.cases(listen_s=2.0)}
    assert listed[case_id]["state"] == "finished"

    files = client.fetch(case_id, tmp_path / "fetched")
    names = {p.name for p in files}
    assert {"summary.json", "trajectory.csv"} <= names
    fetched = json.loads((tmp_path / "fetched" / "summary.json").read_text())
    assert without_wall_time(fetched)["payoff"] == embedded["payoff"]


def test_client_rejection_is_a_validation_error(services):
    import ragmop

    bad = ragmop.Case.load(DEMO).set("/launch/liftoff_mass_kg", -1.0)
    with pytest.raises(ragmop.ValidationError) as e:
        ragmop.Client().submit(bad)
    assert any(p == "/launch/liftoff_mass_kg" for p, _ in e.value.issues)
