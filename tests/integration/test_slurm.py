"""A real single-node Slurm cluster (scripts/slurm/local-cluster.sh): job arrays, dependencies, and the
campaign job scripts of scripts/slurm/. Skipped where Slurm and munge are not installed or not root."""

import json
import os
import shutil
import socket
import subprocess
import tempfile
import time

import h5py
import numpy as np
import pytest

from conftest import BIN, SRC, run, small_manifest

SLURM_SCRIPTS = os.path.join(SRC, "scripts", "slurm")
TOOLS = ("munged", "slurmctld", "slurmd", "sbatch", "squeue", "scontrol")
missing = [t for t in TOOLS if shutil.which(t) is None]
pytestmark = [
    pytest.mark.skipif(bool(missing), reason=f"Slurm not installed (missing {', '.join(missing)}; "
                                             "apt-get install slurm-wlm munge)"),
    pytest.mark.skipif(os.geteuid() != 0, reason="the local Slurm cluster runs its daemons as root"),
]


def free_port_pair():
    """A port p with p and p + 1 both free (slurmctld and slurmd)."""
    for _ in range(50):
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            p = s.getsockname()[1]
        if p >= 65535:
            continue
        try:
            with socket.socket() as a, socket.socket() as b:
                a.bind(("127.0.0.1", p))
                b.bind(("127.0.0.1", p + 1))
            return p
        except OSError:
            continue
    pytest.skip("no free pair of ports for slurmctld and slurmd")


class Cluster:
    def __init__(self, folder, port):
        self.env = dict(os.environ, TOUGHNESS_SLURM_DIR=folder, TOUGHNESS_SLURM_PORT=str(port),
                        SLURM_CONF=os.path.join(folder, "slurm.conf"))

    def script(self, action):
        return subprocess.run(["bash", os.path.join(SLURM_SCRIPTS, "local-cluster.sh"), action],
                              capture_output=True, text=True, env=self.env, timeout=120)

    def sbatch(self, *args, env=None):
        p = subprocess.run(["sbatch", "--parsable", *args], capture_output=True, text=True,
                           env=dict(self.env, **(env or {})), timeout=60)
        assert p.returncode == 0, p.stderr
        return p.stdout.strip().split(";")[0]

    def wait(self, *job_ids, timeout=120):
        """Waits until none of the jobs is pending or running; returns {job id: [states of its tasks]}."""
        ids = ",".join(job_ids)
        deadline = time.monotonic() + timeout
        while True:
            q = subprocess.run(["squeue", "-h", "-j", ids, "-o", "%i %T"], capture_output=True, text=True,
                               env=self.env, timeout=30)
            if q.returncode == 0 and not q.stdout.strip():
                break
            assert time.monotonic() < deadline, f"jobs {ids} still queued after {timeout} s:\n{q.stdout}{q.stderr}"
            time.sleep(0.5)
        states = {}
        for j in job_ids:
            out = subprocess.run(["scontrol", "-o", "show", "job", j], capture_output=True, text=True,
                                 env=self.env, timeout=30).stdout
            states[j] = [field.split("=", 1)[1] for line in out.splitlines() for field in line.split()
                         if field.startswith("JobState=")]
        return states


@pytest.fixture(scope="module")
def cluster():
    folder = tempfile.mkdtemp(prefix="tslurm-")  # short: munge and slurmd put sockets in it
    c = Cluster(folder, free_port_pair())
    started = time.monotonic()
    p = c.script("start")
    if p.returncode != 0:
        c.script("stop")
        pytest.fail(f"local-cluster.sh start failed:\n{p.stdout}{p.stderr}")
    print(f"local Slurm cluster up in {time.monotonic() - started:.1f} s")
    yield c
    p = c.script("stop")
    assert p.returncode == 0, p.stderr
    assert not os.path.exists(folder)


def test_start_is_idempotent_and_status_sees_the_node(cluster):
    p = cluster.script("start")
    assert p.returncode == 0 and "already running" in p.stdout, p.stdout + p.stderr
    p = cluster.script("status")
    assert p.returncode == 0, p.stdout + p.stderr
    assert "slurmd: running" in p.stdout


def test_array_tasks_then_a_dependent_job(cluster, tmp_path):
    out = tmp_path / "with space"
    out.mkdir()
    array = cluster.sbatch("--array=0-2", f"--output={out}/array-%A_%a.out", "--wrap",
                           f'echo "$(hostname) $SLURM_ARRAY_TASK_ID of $SLURM_ARRAY_TASK_COUNT" '
                           f'> "{out}/task-$SLURM_ARRAY_TASK_ID.txt"')
    after = cluster.sbatch(f"--dependency=afterok:{array}", f"--output={out}/after.out", "--wrap",
                           f'cat "{out}"/task-*.txt > "{out}/all.txt"')
    states = cluster.wait(array, after)
    assert states[array] == ["COMPLETED"] * 3 and states[after] == ["COMPLETED"], states
    lines = (out / "all.txt").read_text().splitlines()
    host = socket.gethostname().split(".")[0]
    assert lines == [f"{host} {i} of 3" for i in range(3)]


def test_a_failed_array_task_cancels_the_dependent_job(cluster, tmp_path):
    array = cluster.sbatch("--array=0-1", f"--output={tmp_path}/%A_%a.out", "--wrap",
                           'exit "$SLURM_ARRAY_TASK_ID"')
    after = cluster.sbatch(f"--dependency=afterok:{array}", "--kill-on-invalid-dep=yes",
                           f"--output={tmp_path}/after.out", "--wrap", f'touch "{tmp_path}/ran"')
    states = cluster.wait(array, after)
    assert sorted(states[array]) == ["COMPLETED", "FAILED"], states
    assert states[after] == ["CANCELLED"], states
    assert not (tmp_path / "ran").exists()


def summary_by_index(path):
    with h5py.File(path, "r") as f:
        s = f["summary"][:]
    names = [n for n in s.dtype.names if n not in ("wall_time", "peak_memory")]
    return s[names][np.argsort(s["index"])]


# The real check of submit-campaign.sh: the array's shards and the dependent merge job on the local Slurm
# give the results of one run.
def test_sharded_campaign_merges_into_the_results_of_one_run(cluster, tmp_path):
    folder = tmp_path / "a campaign"
    folder.mkdir()
    manifest = folder / "small.json"
    manifest.write_text(json.dumps(small_manifest(n_crack=3)))  # 6 cases
    output = folder / "merged results.h5"
    p = subprocess.run(["bash", os.path.join(SLURM_SCRIPTS, "submit-campaign.sh"), str(manifest), str(output),
                        "--shards", "3"], capture_output=True, text=True, timeout=60,
                       env=dict(cluster.env, TOUGHNESS_BIN=shutil.which(BIN) or BIN))
    assert p.returncode == 0, p.stderr
    ids = dict(line.split("=", 1) for line in p.stdout.split())
    states = cluster.wait(ids["array_job"], ids["merge_job"], timeout=300)
    parts = folder / "merged results.parts"
    logs = "".join(f"--- {f.name}:\n{f.read_text()}" for f in sorted(parts.glob("slurm-*.out")))
    assert states[ids["array_job"]] == ["COMPLETED"] * 3, f"{states}\n{logs}"
    assert states[ids["merge_job"]] == ["COMPLETED"], f"{states}\n{logs}"
    assert sorted(f.name for f in parts.glob("part-*.h5")) == ["part-0.h5", "part-1.h5", "part-2.h5"]
    reference = tmp_path / "reference.h5"
    run("run", str(manifest), "-o", str(reference), "-q", check=0)
    with h5py.File(output, "r") as f:
        assert f.attrs["n_cases"] == 6 and f.attrs["n_done"] == 6 and f.attrs["n_failed"] == 0
    assert np.array_equal(summary_by_index(output), summary_by_index(reference))


# campaign-mpi.sh on the local Slurm: one allocation of two tasks runs the MPI task farm, whose results
# are those of one process.
def test_mpi_job_runs_the_task_farm(cluster, tmp_path):
    version = json.loads(run("version", "--json", check=0).stdout)
    if not version.get("mpi") or shutil.which("mpirun") is None:
        pytest.skip("this build has no MPI task farm")
    manifest = tmp_path / "small.json"
    manifest.write_text(json.dumps(small_manifest(n_crack=3)))  # 6 cases
    output = tmp_path / "farm.h5"
    env = {"MANIFEST": str(manifest), "OUTPUT": str(output), "TOUGHNESS_BIN": shutil.which(BIN) or BIN,
           "OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1"}
    job = cluster.sbatch("--ntasks=2", f"--output={tmp_path}/mpi-%j.out",
                         os.path.join(SLURM_SCRIPTS, "campaign-mpi.sh"), "--json", env=env)
    states = cluster.wait(job, timeout=300)
    log = "".join(f.read_text() for f in tmp_path.glob("mpi-*.out"))
    assert states[job] == ["COMPLETED"], f"{states}\n{log}"
    summary = json.loads(log[log.index("{"):log.rindex("}") + 1])
    assert summary["farm"]["ranks"] == 2 and summary["done"] == 6, log
    reference = tmp_path / "reference.h5"
    run("run", str(manifest), "-o", str(reference), "-q", check=0)
    assert np.array_equal(summary_by_index(output), summary_by_index(reference))
