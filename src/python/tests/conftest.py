"""Shared fixtures of the package's tests: the motornet binary under test ($MOTORNET, else
build/motornet), its `realize` output, and a small store of the quick campaign."""
import json
import os
import re
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))))
MOTORNET = os.path.abspath(os.environ.get("MOTORNET") or os.path.join(ROOT, "build", "motornet"))


def cli(*args, check=True):
    """`motornet ARGS`: (exit status, stdout, stderr)."""
    p = subprocess.run([MOTORNET, *args], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError("motornet %s: exit %d: %s" % (" ".join(args), p.returncode, p.stderr))
    return p.returncode, p.stdout, p.stderr


def without_wall(text):
    """A realization's JSON text without its run time (the one field that differs by run)."""
    out, n = re.subn(r'"wall_s": [^}]*\}\n?$', "", text)
    assert n == 1, text[-80:]
    return out


@pytest.fixture(scope="session")
def quick_store(tmp_path_factory):
    """jobs/quick.yaml with 3 realizations a point (not 8, for time) run by $MOTORNET: the
    store's path and `summary --csv` of it."""
    d = tmp_path_factory.mktemp("quick")
    with open(os.path.join(ROOT, "jobs", "quick.yaml")) as f:
        text = f.read()
    assert "\nrealizations: 8\n" in text
    job = d / "quick.yaml"
    job.write_text(text.replace("\nrealizations: 8\n", "\nrealizations: 3\n"))
    db = str(d / "quick.db")
    cli("run", str(job), "--db", db, "--quiet", "--threads", "2")
    return db, cli("summary", "--db", db, "--csv")[1]


def cli_json(*args):
    return json.loads(cli("realize", *args)[1])
