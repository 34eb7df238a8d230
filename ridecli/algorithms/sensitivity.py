"""Global sensitivity indices of a batched function over a box, by SALib.

Sobol first- and total-order indices from Saltelli's sampling scheme (a scrambled Sobol'
sequence, ``N (d + 2)`` evaluations without second-order indices) with the Saltelli (2010)
first-order and Jansen total-order estimators and bootstrap confidence intervals; Morris
elementary-effects screening (``N (d + 1)`` evaluations) as the cheap alternative. Both come
from SALib (Herman & Usher, JOSS 2017), which has both methods behind one interface; see
``docs/sensitivity.md`` for why it was preferred to ``scipy.stats.sobol_indices``.

The function knows nothing of vehicles: ``function(X)`` maps designs ``(n, d)`` in the box to
responses ``(n, k)``. Every random draw (the Sobol' scrambling, Morris trajectories, bootstrap
resamples) comes from numpy Generators seeded by :class:`numpy.random.SeedSequence` streams of
one seed, so the same seed gives the same indices to the bit.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from ridecli.errors import RideError

#: Sensitivity methods: name -> what it computes.
METHODS = {"sobol": "Sobol first- and total-order indices (Saltelli sampling)",
           "morris": "Morris elementary-effects screening"}

#: Bootstrap resamples of the confidence intervals.
RESAMPLES = 200

#: Confidence level of the intervals.
CONFIDENCE = 0.95

#: Grid levels of the Morris trajectories (the usual even p = 4, step p / (2 (p - 1))).
MORRIS_LEVELS = 4


@dataclass
class Indices:
    """Sensitivity indices of k responses to d variables.

    Attributes
    ----------
    method : str
        ``sobol`` or ``morris``.
    values : dict
        Index name -> ndarray (d, k): ``s1``, ``s1_conf``, ``st``, ``st_conf`` (Sobol; a
        ``_conf`` is the half-width of the 95 % bootstrap interval) or ``mu``, ``mu_star``,
        ``mu_star_conf``, ``sigma`` (Morris, elementary effects per unit of the normalised range
        [0, 1], in the response's unit).
    evaluations : int
        Function evaluations used.
    """

    method: str
    values: dict
    evaluations: int


def _salib_problem(lower, upper):
    names = [f"x{i}" for i in range(len(lower))]
    return {"num_vars": len(lower), "names": names,
            "bounds": [[float(low), float(high)] for low, high in zip(lower, upper,
                                                                       strict=True)]}


def _seed(sequence):
    """A positive int seed from a SeedSequence (SALib's Sobol analysis falls back to numpy's
    global state for seed 0, so 0 is never passed)."""
    return int(sequence.generate_state(1, dtype=np.uint32)[0]) | 1


def _salib(part):
    """SALib's ``morris`` and ``sobol`` modules of ``part`` (``sample`` or ``analyze``), or one
    clear line saying how to get SALib (an optional extra: it brings pandas)."""
    import importlib

    try:
        return tuple(importlib.import_module(f"SALib.{part}.{name}")
                     for name in ("morris", "sobol"))
    except ImportError:
        raise RideError("ride sensitivity needs SALib: pip install 'ridecli[sensitivity]'") \
            from None


def sample(method, lower, upper, samples, seed):
    """The designs a method evaluates.

    Parameters
    ----------
    method : {"sobol", "morris"}
    lower, upper : array_like (d,)
        The box.
    samples : int
        Sobol: the base sample N (a power of 2 keeps the Sobol' sequence balanced);
        Morris: the number of trajectories.
    seed : int

    Returns
    -------
    ndarray (n, d)
        ``N (d + 2)`` designs for Sobol, ``N (d + 1)`` for Morris.
    """
    morris, sobol = _salib("sample")
    problem = _salib_problem(lower, upper)
    rng = np.random.default_rng(np.random.SeedSequence([seed, 0]))
    if method == "sobol":
        with warnings.catch_warnings():  # the caller notes a sample that is not a power of 2
            warnings.filterwarnings("ignore", "The balance properties", UserWarning)
            return sobol.sample(problem, samples, calc_second_order=False, scramble=True,
                                seed=rng)
    return morris.sample(problem, samples, num_levels=MORRIS_LEVELS, seed=rng)


def analyse(method, lower, upper, designs, responses, seed):
    """Indices of each response column from the designs :func:`sample` gave.

    Parameters
    ----------
    designs : ndarray (n, d)
    responses : ndarray (n, k)
    seed : int
        The seed given to :func:`sample`; response k's bootstrap draws from the stream
        ``SeedSequence([seed, 1, k])`` (the designs from ``[seed, 0]``).

    Returns
    -------
    Indices
    """
    morris, sobol = _salib("analyze")
    problem = _salib_problem(lower, upper)
    responses = np.asarray(responses, dtype=float).reshape(len(designs), -1)
    keys = (("s1", "S1"), ("s1_conf", "S1_conf"), ("st", "ST"), ("st_conf", "ST_conf")) \
        if method == "sobol" else (("mu", "mu"), ("mu_star", "mu_star"),
                                   ("mu_star_conf", "mu_star_conf"), ("sigma", "sigma"))
    values = {key: np.empty((problem["num_vars"], responses.shape[1])) for key, _ in keys}
    for k in range(responses.shape[1]):
        stream = np.random.SeedSequence([seed, 1, k])  # response k's bootstrap
        column = np.ascontiguousarray(responses[:, k])
        if method == "sobol":
            found = sobol.analyze(problem, column, calc_second_order=False,
                                  num_resamples=RESAMPLES, conf_level=CONFIDENCE,
                                  seed=_seed(stream))
        else:
            found = morris.analyze(problem, designs, column, num_resamples=RESAMPLES,
                                   conf_level=CONFIDENCE, num_levels=MORRIS_LEVELS,
                                   seed=np.random.default_rng(stream))
        for key, name in keys:
            values[key][:, k] = np.asarray(found[name], dtype=float)
    return Indices(method=method, values=values, evaluations=len(designs))


def evaluations(method, samples, dimensions):
    """Designs a method evaluates: ``N (d + 2)`` for Sobol, ``N (d + 1)`` for Morris."""
    return samples * (dimensions + (2 if method == "sobol" else 1))


def _call(function, designs):
    return np.asarray(function(designs), dtype=float).reshape(len(designs), -1)


def evaluate(function, designs, batch=None, done=None, progress=None, saved=None):
    """The responses of every design, in chunks of ``batch``, continuing a checkpoint.

    Parameters
    ----------
    function : callable
        ``function(X)``: designs (n, d) -> responses (n, k).
    designs : ndarray (n, d)
    batch : int, optional
        Designs per call of ``function`` (default: all at once); chunk ``j`` is always the
        designs ``j batch`` to ``(j + 1) batch``, so a resumed run makes the same calls.
    done : ndarray (m, k), optional
        The responses of the first ``m`` designs (a checkpoint of an earlier run, ``m`` a
        multiple of ``batch``); its last chunk is evaluated again and must give the same
        values to the bit (evaluations are deterministic).
    progress : callable, optional
        ``progress(done, total)`` after each call of ``function``.
    saved : callable, optional
        ``saved(responses)``, the responses (m, k) so far, after each call (a checkpoint).

    Returns
    -------
    ndarray (n, k)

    Raises
    ------
    CheckpointError
        ``done`` does not fit the designs, or its last chunk does not replay to the bit.
    """
    from ridecli.algorithms.base import CheckpointError

    size = batch or len(designs)
    parts, start = [], 0
    if done is not None and len(done):
        done = np.asarray(done, dtype=float)
        if done.ndim != 2 or len(done) > len(designs) or (
                len(done) % size and len(done) != len(designs)):
            raise CheckpointError(f"checkpoint of {done.shape} responses does not fit "
                                  f"{len(designs)} designs in chunks of {size}; delete it to "
                                  "start again")
        last = (len(done) - 1) // size * size
        again = _call(function, designs[last:len(done)])
        if again.shape != done[last:].shape or again.tobytes() != done[last:].tobytes():
            raise CheckpointError(f"checkpoint values do not match a re-evaluation (chunk "
                                  f"{last // size + 1}): edited or from another version; "
                                  "delete it to start again")
        parts, start = [done], len(done)
    for first in range(start, len(designs), size):
        chunk = designs[first:first + size]
        parts.append(_call(function, chunk))
        if saved is not None:
            saved(np.concatenate(parts))
        if progress is not None:
            progress(first + len(chunk), len(designs))
    return np.concatenate(parts)


def indices(function, lower, upper, method="sobol", samples=1024, seed=0, batch=None,
            progress=None, done=None, saved=None):
    """Sensitivity indices of a batched function over a box.

    Parameters
    ----------
    function : callable
        ``function(X)``: designs (n, d) -> responses (n, k) (or (n,) for one response).
    lower, upper : array_like (d,)
    method : {"sobol", "morris"}
    samples : int
        See :func:`sample`.
    seed : int
    batch, progress, done, saved
        Chunks, progress and checkpoint of the evaluations (:func:`evaluate`).

    Returns
    -------
    Indices
    """
    if method not in METHODS:
        raise ValueError(f"expected a method of {', '.join(METHODS)}, got {method!r}")
    designs = sample(method, lower, upper, samples, seed)
    responses = evaluate(function, designs, batch, done, progress, saved)
    return analyse(method, lower, upper, designs, responses, seed)
