"""Start-up: what each entry point imports, the compiled kernel's cache and announcement, and
the bit-identical replacements made so that a command imports less.

The import checks run in a new interpreter each: this test process has long imported
everything.
"""

import json
import os
import shutil
import stat
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from scipy import signal

from ridecli import road, stability
from ridecli.solvers import kernel
from ridecli.solvers import time as time_solver

ROOT = Path(__file__).resolve().parents[2]

#: Modules no command may load unless it uses them: the compiled kernel's compiler, the
#: plotting library (hundreds of milliseconds each) and Dask (only ``--executor dask``).
NEVER_ON_START = ("numba", "matplotlib", "dask", "distributed")

#: scipy submodules only some computations need (0.2-0.6 s each on import).
SCIPY_EXTRAS = ("scipy.signal", "scipy.integrate", "scipy.stats", "scipy.optimize")

#: The compile announcement's fixed part.
ANNOUNCEMENT = "compiling the simulation kernel, once per install"


def loaded_after(code):
    """Names in ``sys.modules`` after running ``code`` in a new interpreter (its stdout)."""
    program = textwrap.dedent(code) + textwrap.dedent("""
        import sys
        print("\\n".join(sorted(sys.modules)), file=sys.__stdout__)
    """)
    run = subprocess.run([sys.executable, "-c", program], capture_output=True, text=True,
                         cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)}, timeout=120)
    assert run.returncode == 0, run.stderr
    loaded = set(run.stdout.split())
    assert "sys" in loaded, "the program ended before it listed the modules"  # never vacuous
    return loaded


def command(*arguments):
    """Code that runs ``ride ARGUMENTS`` as the console script does, whatever the CLI's layout
    (its output to a throwaway buffer; SystemExit is the normal end of a command: the console
    script's ``os._exit`` is turned into it, so that the modules can be listed after it)."""
    return f"""
        import contextlib, io, os, runpy, sys
        def _end(code):
            raise SystemExit(code)
        os._exit = _end
        sys.argv = ["ride", *{list(arguments)!r}]
        with contextlib.redirect_stdout(io.StringIO()):
            try:
                runpy.run_module("ridecli", run_name="__main__")
            except SystemExit as end:
                assert end.code in (0, None), end.code
    """


def test_import_ridecli_is_light():
    loaded = loaded_after("import ridecli")
    assert not loaded & {*NEVER_ON_START, "scipy", "pydantic", "yaml", "typer", "rich"}


def test_import_config_loads_neither_numba_nor_matplotlib():
    loaded = loaded_after("import ridecli.config")
    assert not loaded & {*NEVER_ON_START, *SCIPY_EXTRAS}


def test_help_loads_neither_numba_nor_matplotlib():
    loaded = loaded_after(command("--help"))
    assert not loaded & {*NEVER_ON_START, "scipy", "pydantic"}


@pytest.mark.slow
def test_frequency_simulation_loads_only_what_it_uses():
    loaded = loaded_after(command("simulate", "--method", "frequency", "--damping",
                                  "equivalent", "--speeds", "60"))
    assert not loaded & {*NEVER_ON_START, *SCIPY_EXTRAS}


@pytest.mark.slow
def test_frf_without_out_loads_neither_the_kernel_nor_the_plots():
    loaded = loaded_after(command("frf", "--damping", "nonlinear", "--frequencies", "1:10:5"))
    assert not loaded & {*NEVER_ON_START, *SCIPY_EXTRAS}


@pytest.mark.slow
def test_road_export_loads_neither_the_kernel_nor_the_plots(tmp_path):
    """``ride road`` draws the profile ride simulate drives over without numba: the compiled
    recursion is only for callers that run the kernel (it cost ``ride road`` 0.4 s)."""
    loaded = loaded_after(command("-q", "road", "--out", str(tmp_path / "road")))
    assert not loaded & {*NEVER_ON_START, *SCIPY_EXTRAS}


def test_first_order_recursion_is_lfilter_bit_for_bit(monkeypatch):
    rng = np.random.default_rng(4)
    for shape in [(1, 1), (1, 2), (3, 20_001)]:
        x = rng.standard_normal(shape) * 1e-3
        for rho in (0.9997, 0.5, 0.0):
            expected = signal.lfilter([1.0], [1.0, -rho], x, axis=1)
            assert np.array_equal(road.first_order_recursion(x, rho), expected)
    monkeypatch.setattr(road, "PYTHON_RECURSION_LIMIT", 0)  # the lfilter branch
    assert np.array_equal(road.first_order_recursion(x, 0.9997),
                          signal.lfilter([1.0], [1.0, -0.9997], x, axis=1))


@pytest.mark.slow
def test_stability_table_searched_from_inside_is_the_full_search():
    angles, radii = stability._boundary_table()
    assert np.array_equal(radii, stability._boundary(angles))  # the whole grid searched
    searched = np.linspace(0.0, 3.5, 3501)[stability._SEARCHED]
    assert searched[0] < radii.min() and radii.max() < searched[-1]


def test_warmup_loads_the_kernel_for_its_one_signature():
    seconds = time_solver.warmup()
    assert seconds >= 0.0
    assert kernel.load(lambda: pytest.fail("announced without compiling")) is False
    for compiled in kernel.KERNELS:
        assert [tuple(signature) for signature in compiled.signatures] == [kernel.KERNEL_SIGNATURE]


def _read_only_copy(destination):
    """The package copied to ``destination``, with nothing writable in it: file modes
    read-only, and ``solvers/__pycache__`` a regular file, so that even root (whom modes do
    not stop) cannot put numba's cache beside the kernel."""
    package = destination / "ridecli"
    shutil.copytree(ROOT / "ridecli", package,
                    ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    (package / "solvers" / "__pycache__").write_bytes(b"")
    for path in sorted(package.rglob("*"), reverse=True) + [package]:
        mode = path.stat().st_mode
        path.chmod(mode & ~(stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH))
    return package


@pytest.mark.slow
def test_kernel_cache_in_the_user_directory_when_the_package_is_read_only(tmp_path):
    package = _read_only_copy(tmp_path / "site")
    before = sorted(p.relative_to(package) for p in package.rglob("*"))
    home = tmp_path / "home"
    home.mkdir()
    environment = {key: value for key, value in os.environ.items()
                   if not key.startswith("NUMBA_")}
    environment.update(PYTHONPATH=str(tmp_path / "site"), HOME=str(home),
                       XDG_CACHE_HOME=str(home / "cache"), PYTHONDONTWRITEBYTECODE="1")
    runs = []
    try:
        for _ in range(2):  # a short drive: the first compiles, the second loads the cache
            runs.append(subprocess.run(
                [sys.executable, "-m", "ridecli", "simulate", "--set", "run.duration=3",
                 "--set", "run.transient=1"], capture_output=True, text=True,
                cwd=home, env=environment, timeout=600))
    finally:
        for path in [package, *package.rglob("*")]:
            path.chmod(path.stat().st_mode | stat.S_IWUSR)
    assert [run.returncode for run in runs] == [0, 0], runs[-1].stderr
    assert runs[0].stderr.count(ANNOUNCEMENT) == 1
    assert "compiling" not in runs[1].stderr
    for compiled in kernel.KERNELS:  # both, the one compiled by a second interpreter too
        assert list((home / "cache" / "numba").rglob(f"kernel.{compiled.__name__}-*.nbc"))
    assert sorted(p.relative_to(package) for p in package.rglob("*")) == before


@pytest.mark.slow
def test_a_read_only_install_without_any_writable_cache_still_simulates(tmp_path):
    """No cache beside the package, none in the user's cache directory (a regular file stands
    where numba would make it, which root cannot write into either), no NUMBA_CACHE_DIR:
    numba's cache=True raised at import ("cannot cache function"), a traceback; the kernel
    and the road's recursion now compile in the process, with the announcement that says so."""
    package = _read_only_copy(tmp_path / "site")
    home = tmp_path / "home"
    home.mkdir()
    (home / "cache").write_bytes(b"")  # XDG_CACHE_HOME/numba cannot be made
    environment = {key: value for key, value in os.environ.items()
                   if not key.startswith("NUMBA_")}
    environment.update(PYTHONPATH=str(tmp_path / "site"), HOME=str(home),
                       XDG_CACHE_HOME=str(home / "cache"), PYTHONDONTWRITEBYTECODE="1")
    command = [sys.executable, "-m", "ridecli", "simulate", "--set", "run.duration=3",
               "--set", "run.transient=1", "--json"]
    try:
        run = subprocess.run(command, capture_output=True, text=True, cwd=home,
                             env=environment, timeout=600)
    finally:
        for path in [package, *package.rglob("*")]:
            path.chmod(path.stat().st_mode | stat.S_IWUSR)
    assert run.returncode == 0, run.stderr
    assert "Traceback" not in run.stderr
    assert "in every run (no writable cache directory)" in run.stderr
    # the same run by this checkout, its kernel from the cache: compiled in the process, the
    # kernel computes the same bits
    cached = subprocess.run(command, capture_output=True, text=True, cwd=home, timeout=600,
                            env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert cached.returncode == 0, cached.stderr
    assert json.loads(run.stdout)["rows"] == json.loads(cached.stdout)["rows"]
