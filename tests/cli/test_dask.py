"""The Dask executor (issue 14) on real ``dask scheduler`` and ``dask worker`` processes on
127.0.0.1: the same results as the serial run to the bit, a worker killed mid-run changes
nothing, a lost scheduler ends the run in one line with a checkpoint that ``--resume``
continues in this process.

The reference of every comparison is the serial run of the same command and seed: the
executor's claim is exactly that it does not change a bit of it.
"""

import contextlib
import json
import os
import re
import shlex
import signal
import socket
import subprocess
import sys
import threading
import time

import numpy as np
import pytest
from conftest import CONFIGS, ROOT, SHORT, ride

#: Longest wait for the processes to start or a condition to hold [s]: a scheduler and two
#: workers start in 3-5 s on this 2-core machine; six times that absorbs a loaded host.
DEADLINE = 30

QUARTER = ["--vehicle", CONFIGS / "quarter-car.yaml"]
OPTIMISE = [*QUARTER, "--config", CONFIGS / "optimise-quarter-car.yaml", "--algo", "pso",
            "--final-realisations", "1", *SHORT]
PARETO = [*QUARTER, "--config", CONFIGS / "pareto-quarter-car.yaml", "--method", "frequency",
          "--damping", "equivalent", "--budget", "120", "--population", "20"]


def _free_port():
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def _until(condition, what):
    """Poll ``condition()`` until it holds, at most :data:`DEADLINE` seconds."""
    deadline = time.monotonic() + DEADLINE
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.02)


class Cluster:
    """A ``dask scheduler`` and ``dask worker`` processes (no nanny: a killed worker stays
    dead), all on 127.0.0.1; :meth:`stop` kills every one."""

    def __init__(self, workers, folder):
        self.address = f"tcp://127.0.0.1:{_free_port()}"
        environment = {**os.environ, "PYTHONPATH": str(ROOT)}
        self.log = open(folder / "dask.log", "w")  # noqa: SIM115 - closed by stop()
        self.scheduler = subprocess.Popen(
            ["dask", "scheduler", "--host", "127.0.0.1", "--port", self.address.rsplit(":")[-1],
             "--no-dashboard"], env=environment, stdout=self.log, stderr=self.log)
        self.workers = {}
        for _ in range(workers):
            address = f"tcp://127.0.0.1:{_free_port()}"
            self.workers[address] = subprocess.Popen(
                ["dask", "worker", self.address, "--host", "127.0.0.1", "--worker-port",
                 address.rsplit(":")[-1], "--nthreads", "1", "--no-nanny", "--no-dashboard",
                 "--death-timeout", "10"], env=environment, stdout=self.log, stderr=self.log)

    def client(self):
        from distributed import Client

        return Client(self.address, timeout=DEADLINE, set_as_default=False)

    def wait(self):
        with self.client() as client:
            _until(lambda: len(client.nthreads()) == len(self.workers), "the dask workers")

    def stop(self):
        for process in [*self.workers.values(), self.scheduler]:
            with contextlib.suppress(ProcessLookupError):
                process.kill()
            process.wait(timeout=DEADLINE)
        self.log.close()


@pytest.fixture
def cluster(tmp_path):
    """A scheduler and two workers, killed at the end whatever happened."""
    started = Cluster(2, tmp_path)
    try:
        started.wait()
        yield started
    finally:
        started.stop()


def _without_times(document):
    """A JSON document without wall-clock times (the only values a run may change)."""
    if isinstance(document, dict):
        return {key: _without_times(value) for key, value in document.items()
                if key not in ("wall_time", "seconds", "executor", "scheduler")}
    if isinstance(document, list):
        return [_without_times(value) for value in document]
    return document


def _json(result):
    assert result.returncode == 0, result.stderr
    return _without_times(json.loads(result.stdout))


@pytest.mark.slow
def test_pareto_and_sensitivity_on_two_workers_are_the_serial_runs_to_the_bit(cluster):
    serial = _json(ride("pareto", *PARETO, "--json"))
    remote = _json(ride("pareto", *PARETO, "--scheduler", cluster.address, "--json"))
    assert remote == serial
    morris = ["sensitivity", "--method", "morris", "--samples", "8", *QUARTER, "--config",
              CONFIGS / "optimise-quarter-car.yaml", "--json"]
    from_environment = ride(*morris, env={"RIDE_SCHEDULER": cluster.address})
    assert _json(from_environment) == _json(ride(*morris))


@pytest.mark.slow
def test_sweep_and_compare_damping_spread_by_speed_are_the_serial_runs_to_the_bit(cluster):
    """Every speed a task of its own (speed_tasks.py): the same roads, the same values."""
    runs = [["sweep", *QUARTER, "--speeds", "40:100:20", "--realisations", "2", *SHORT],
            ["compare-damping", *QUARTER, "--speeds", "40,80", "--realisations", "2", *SHORT]]
    for arguments in runs:
        serial = _json(ride(*arguments, "--json"))
        assert _json(ride(*arguments, "--scheduler", cluster.address, "--json")) == serial
    local = _json(ride(*runs[0], "--executor", "processes", "--json"))  # the same rows
    assert local == _json(ride(*runs[0], "--json"))


@pytest.mark.slow
def test_a_worker_killed_mid_run_changes_no_bit(cluster):
    """SIGKILL a worker while the scheduler has tasks of the run on it: they run again on
    the other worker and the result is the serial one."""
    victim, process = next(iter(cluster.workers.items()))
    killed = threading.Event()

    def kill_when_busy():
        with cluster.client() as client:
            deadline = time.monotonic() + DEADLINE
            while time.monotonic() < deadline:
                if client.processing(workers=[victim]).get(victim):
                    process.send_signal(signal.SIGKILL)
                    killed.set()
                    return
                time.sleep(0.002)

    killer = threading.Thread(target=kill_when_busy, daemon=True)
    killer.start()
    remote = ride("optimise", *OPTIMISE, "--budget", "1600", "--scheduler", cluster.address,
                  "--json")
    killer.join(timeout=DEADLINE)
    assert killed.is_set(), "the worker never had a task of the run"
    assert process.wait(timeout=DEADLINE) == -signal.SIGKILL
    assert _json(remote) == _json(ride("optimise", *OPTIMISE, "--budget", "1600", "--json"))


@pytest.mark.slow
def test_a_lost_scheduler_ends_the_run_in_one_line_and_resume_continues_here(cluster,
                                                                            tmp_path):
    run = tmp_path / "run"
    checkpoint = run / "checkpoints" / "pso.npz"

    def kill_at_first_checkpoint():
        _until(checkpoint.exists, "the first checkpoint")
        cluster.scheduler.send_signal(signal.SIGKILL)

    killer = threading.Thread(target=kill_at_first_checkpoint, daemon=True)
    killer.start()
    lost = ride("optimise", *OPTIMISE, "--budget", "4000", "--scheduler", cluster.address,
                "--out", run)
    killer.join(timeout=DEADLINE)
    assert lost.returncode == 1, lost.stderr
    lines = lost.stderr.strip().splitlines()
    assert len(lines) == 1 and "the dask scheduler" in lines[0] and "--resume" in lines[0], lines
    assert "Traceback" not in lost.stderr
    resumed = ride("optimise", "--resume", run, "--executor", "serial", "--json")
    serial = ride("optimise", *OPTIMISE, "--budget", "4000", "--json")
    assert _json(resumed)["rows"] == _json(serial)["rows"]


def _readme_cluster_commands():
    """The ``ride`` lines of README's "Running on a cluster" that name its scheduler, as
    (environment, arguments)."""
    text = (ROOT / "README.md").read_text().split("### Running on a cluster", 1)[1]
    block = re.search(r"^```console\n(.*?)^```$", text, flags=re.S | re.M).group(1)
    commands = []
    for line in block.splitlines():
        line = line.split("#")[0].strip()
        if EXAMPLE in line and "ride " in line:
            words = shlex.split(line)
            environment = dict(word.split("=", 1) for word in words[:words.index("ride")])
            commands.append((environment, words[words.index("ride") + 1:]))
    assert len(commands) == 2, block  # a parsing slip, not a pass
    return commands


#: The scheduler's address in README's examples, replaced by the test cluster's.
EXAMPLE = "tcp://head-node:8786"

#: Small budgets for README's commands, as tests/cli/test_cli.py gives its examples.
QUICK = {"sweep": [*SHORT, "--realisations", "2", "--speeds", "40,80"],
         "reproduce": ["--quick", "--budget", "60", "--realisations", "2"]}


@pytest.mark.slow
def test_readme_cluster_examples_run_on_a_scheduler(cluster, tmp_path):
    for environment, arguments in _readme_cluster_commands():
        environment = {key: value.replace(EXAMPLE, cluster.address)
                       for key, value in environment.items()}
        arguments = [word.replace(EXAMPLE, cluster.address) for word in arguments]
        if arguments[0] == "reproduce":
            arguments += ["--out", str(tmp_path / "paper")]
        result = ride(*arguments, *QUICK[arguments[0]], env=environment)
        assert result.returncode == 0, result.stderr


@pytest.mark.slow
def test_a_local_cluster_beside_another_on_this_host_writes_nothing_to_stderr():
    """Port 8787 held (another cluster's scheduler or dashboard, as a test beside this one may
    start): the run's stderr stays empty; distributed's scheduler served its HTTP routes on
    8787 even without a dashboard and warned "Port 8787 is already in use" there."""
    from conftest import ride_process

    with socket.socket() as holder:
        with contextlib.suppress(OSError):  # held by another process already: the same case
            holder.bind(("127.0.0.1", 8787))
            holder.listen()
        run = ride_process("-q", "pareto", *map(str, PARETO), "--executor", "dask", "--workers",
                           "1", "--json")
    assert run.returncode == 0, run.stderr
    assert run.stderr == ""


@pytest.mark.slow
def test_ctrl_c_on_a_local_cluster_exits_130_in_one_line(tmp_path):
    """Ctrl-C mid-run stops the local cluster and says how to continue, nothing else."""
    from conftest import interrupt_when

    run = tmp_path / "run"
    code, stderr = interrupt_when(["pareto", *PARETO[:-4], "--budget", "100000", "--executor",
                                   "dask", "--out", run], run / "pareto-checkpoint.npz")
    assert code == 130, stderr
    assert stderr.strip().splitlines() == [
        f"interrupted: the checkpoint in {run} keeps every finished generation; continue "
        f"with: ride pareto --resume {run}"]


@pytest.mark.slow
def test_a_scheduler_that_does_not_answer_is_one_line(monkeypatch):
    from ridecli.algorithms import dask_executor

    monkeypatch.setattr(dask_executor, "CONNECT_SECONDS", 1)  # nobody listens: no need to wait
    address = f"tcp://127.0.0.1:{_free_port()}"
    result = ride("pareto", *PARETO, "--scheduler", address)
    assert result.returncode == 1
    assert result.stderr.strip() == (
        f"error: dask scheduler {address}: no answer within 1 s (OSError); start it, give "
        "another --scheduler, or --executor serial")


def test_dask_asked_for_without_it_installed_is_one_line(monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed fails
    monkeypatch.delitem(sys.modules, "ridecli.algorithms.dask_executor", raising=False)
    result = ride("pareto", *PARETO, "--executor", "dask")
    assert result.returncode == 1
    assert result.stderr.strip() == (
        "error: --executor dask: the dask executor needs dask.distributed, which is not installed "
        "(pip install 'ridecli[dask]')")


@pytest.mark.parametrize(("arguments", "expected"), [
    (["--executor", "serial", "--scheduler", "tcp://127.0.0.1:1"],
     "[scheduler, executor] a scheduler needs executor 'dask', not 'serial'"),
    (["--workers", "2", "--scheduler", "tcp://127.0.0.1:1"],
     "--workers 2: [workers] expected 1 with a scheduler"),
    (["--scheduler", "tcp://a b"], "[scheduler]"),
])
def test_contradictory_executor_settings_are_one_line(arguments, expected):
    result = ride("pareto", *PARETO, *arguments)
    assert result.returncode == 1, result.stderr
    assert len(result.stderr.strip().splitlines()) == 1 and expected in result.stderr, \
        result.stderr


def test_tasks_never_hold_one_design_of_a_larger_batch():
    """A one-design chunk may differ from the serial run by rounding (executors.py): every
    task of a batch of two or more designs holds two or more, in the batch's order."""
    from ridecli.algorithms.dask_executor import chunks

    for size in range(1, 60):
        designs = np.arange(size * 2.0).reshape(size, 2)
        for threads in (1, 2, 7, 64):
            parts = chunks(designs, threads)
            assert np.array_equal(np.concatenate(parts), designs)
            assert all(len(part) >= min(2, size) for part in parts)


@pytest.mark.parametrize(("config", "overrides", "simulates"), [
    ("pareto-quarter-car.yaml", ["pareto.method=time", "pareto.damping=nonlinear"], True),
    ("pareto-robust-quarter-car.yaml", ["pareto.method=time", "pareto.damping=nonlinear"], True),
    ("pareto-quarter-car.yaml", [], False),
])
def test_workers_warm_the_kernel_for_every_time_method_problem(config, overrides, simulates):
    """The plugin loads the compiled kernel before a worker's first task for a pareto
    problem too, plain or robust, whose settings sit in the problems it wraps (review of
    issue 14: only a problem with its own settings was warmed)."""
    from ridecli import studies
    from ridecli.algorithms.dask_executor import _simulates
    from ridecli.studies import pareto

    setup = studies.load_setup(CONFIGS / "quarter-car.yaml", overrides=overrides,
                               sections=("vehicle", "road", "run", "pareto"),
                               pareto=CONFIGS / config)
    assert _simulates(pareto.problem_of(setup, pareto.load_config(setup))) is simulates
