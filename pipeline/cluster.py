"""The Ray backend of ``pipeline/repro.py``: ``make repro BACKEND=ray`` runs every run of the plan
as a Ray task, on this machine's cores or on a cluster (``RAY_ADDRESS``).

What a task is: one run's ``cmd`` from dvc.yaml (a matrix member: one training or one evaluation
cell) or ``dvc repro --single-item`` of a plain stage, executed by a Ray worker as a process in the
checkout, with the driver's environment (so ``OMP_NUM_THREADS=1``, ``SOURCE_DATE_EPOCH`` and the
virtual environment's ``PATH`` are the same everywhere). The task returns the exit status and the
md5 of every file of the run's outputs; the driver checks that it sees the same bytes and records
the run with ``dvc commit``, exactly as the local backend does, so the two backends give the same
``dvc.lock``. A command's bytes never depend on where it ran: every run is a fixed-seed process.

Sharing between nodes: the checkout (code, ``.venv``, ``data/``) must be the same directory on
every node (NFS or any shared mount at the same path): a run reads its inputs from it and writes
its outputs into it. A worker that does not find the checkout, or whose outputs the driver cannot
see byte for byte, fails the run with a message that says so.

Failures: a task whose worker process dies (a lost node, an OOM kill, ``kill -9``) is retried by
Ray (``--retries`` times). The run's process dies with its worker (``PR_SET_PDEATHSIG``), and the
retried attempt starts the same command again: the trainings resume from their last resume point
(``resume_every`` episodes of params.yaml), so a lost worker costs at most one resume interval and
the final artifacts are those of an uninterrupted run. A run that fails by itself (non-zero exit)
is not retried: that is a bug or bad input, and its log says which.
"""

from __future__ import annotations

import ctypes
import os
import signal
import subprocess
import threading
from pathlib import Path

# the streaming md5 that the artifact checks use (private there: renaming it would touch a dep of
# every stage)
from selfconf.artifacts import _md5

#: Lines the task writes into the run's log, so a reader (and the tests) can see each attempt.
ATTEMPT_TAG = "[ray] attempt in worker pid"


def _die_with_parent() -> None:  # pragma: no cover - runs in the forked child
    """The run's process gets SIGKILL when the Ray worker that started it dies (Linux prctl)."""
    libc = ctypes.CDLL("libc.so.6", use_errno=True)
    libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG = 1


def output_md5s(cwd: str | Path, outs: list[str]) -> dict[str, str]:
    """md5 of every file under the given outputs (files or folders), relative path -> hex digest."""
    root = Path(cwd)
    out: dict[str, str] = {}
    for rel in outs:
        path = root / rel
        files = sorted(p for p in path.rglob("*") if p.is_file()) if path.is_dir() else [path] if path.is_file() else []
        for f in files:
            out[str(f.relative_to(root))] = _md5(f)
    return out


def _task(cmd: str | list[str], cwd: str, env: dict, log_path: str, outs: list[str]) -> dict:
    """Body of the Ray task (runs in a worker, possibly on another node)."""
    import ray

    node = ray.get_runtime_context().get_node_id()
    if not Path(cwd, "dvc.yaml").is_file():
        raise FileNotFoundError(f"node {node}: the checkout {cwd} is not here; it must be shared between "
                                "the nodes at the same path (pipeline/cluster.py)")
    with open(Path(cwd, log_path), "a") as log:
        log.write(f"{ATTEMPT_TAG} {os.getpid()} on node {node}\n")
        log.flush()
        args = ("exec " + cmd) if isinstance(cmd, str) else cmd
        proc = subprocess.Popen(args, cwd=cwd, env=env, stdout=log, stderr=subprocess.STDOUT,
                                shell=isinstance(cmd, str), preexec_fn=_die_with_parent)
        rc = proc.wait()
    return {"rc": rc, "node": node, "md5": output_md5s(cwd, outs) if rc == 0 else {}}


class RayBackend:
    """Runs commands as Ray tasks; the same interface as repro.py's local process backend."""

    def __init__(self, jobs: int, retries: int):
        import logging

        import ray

        self.ray = ray
        address = os.environ.get("RAY_ADDRESS")
        if address:  # join an existing cluster (`ray start --head` / `ray start --address ...`)
            ray.init(address=address, logging_level=logging.WARNING, log_to_driver=False)
        else:  # a local Ray on this machine, as many CPUs as jobs
            ray.init(num_cpus=jobs, include_dashboard=False, logging_level=logging.WARNING, log_to_driver=False)
        self.remote = ray.remote(num_cpus=1, max_retries=retries, retry_exceptions=False)(_task)
        self.lock = threading.Lock()
        self.pending: set = set()
        self.stopping = False
        self.cwd = os.getcwd()

    def describe(self) -> str:
        cpus = int(self.ray.cluster_resources().get("CPU", 0))
        nodes = len([n for n in self.ray.nodes() if n.get("Alive")])
        return f"ray: {nodes} node(s), {cpus} CPU(s)" + (f" at {os.environ['RAY_ADDRESS']}" if os.environ.get("RAY_ADDRESS") else " (local)")

    def run(self, args: str | list[str], log_path: Path, outs: list[str]) -> int:
        """Run ``args`` as one task; its exit status (the outputs' bytes checked against the task's)."""
        from ray.exceptions import TaskCancelledError

        Path(log_path).write_text("")  # the attempts append to it
        with self.lock:
            if self.stopping:
                return 130
            ref = self.remote.remote(args, self.cwd, dict(os.environ), str(log_path), outs)
            self.pending.add(ref)
        try:
            result = self.ray.get(ref)
        except TaskCancelledError:
            return 130
        finally:
            with self.lock:
                self.pending.discard(ref)
        if result["rc"] == 0:
            seen = output_md5s(self.cwd, outs)
            if seen != result["md5"]:
                differ = sorted(set(seen.items()) ^ set(result["md5"].items()))
                with open(log_path, "a") as log:
                    log.write(f"[ray] the outputs written on node {result['node']} are not what the driver sees "
                              f"({differ[:3]}): share the checkout between the nodes at the same path\n")
                return 1
        return result["rc"]

    def stop(self) -> None:
        with self.lock:
            self.stopping = True
            refs = list(self.pending)
        for ref in refs:
            self.ray.cancel(ref, force=True)  # kills the worker; its run dies with it

    def close(self) -> None:
        self.ray.shutdown()
