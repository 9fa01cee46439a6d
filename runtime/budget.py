"""What a case will cost, checked before anything is allocated.

    estimate(case)   Estimate(memory_bytes, steps)
    check(case)      raise CaseError when the mesh needs more memory than the machine has,
                     or the run more time steps than the budget allows

Memory is measured, not derived: building the model takes about 180 KB per element (the
element blocks and the assembly pattern, peak RSS of 20×10 to 160×20 meshes), and a
factorisation up to about 48·n·bandwidth bytes (SuperLU's fill on an 80×40 mesh; the
banded Cholesky needs less). The limits can be raised, for a case that is meant to be
big, with the environment variables ANCF_MAX_MEMORY (a size, e.g. 64G) and ANCF_MAX_STEPS.
"""
import math
import os
import re
from dataclasses import dataclass

from ancf.case import CaseError

BYTES_PER_ELEMENT = 200e3        # model construction, measured ~180 KB, rounded up
FACTOR_BYTES = 48                # per unknown and band column
BASE_BYTES = 150e6               # the interpreter, NumPy, SciPy and the kernels
DEFAULT_MAX_STEPS = 10_000_000   # hours of wall time even on the paper's 6×2 mesh
# Beyond this many steps t + dt no longer tells the times apart in double precision.
HARD_MAX_STEPS = 1e12
MEMORY_ENV, STEPS_ENV = "ANCF_MAX_MEMORY", "ANCF_MAX_STEPS"
_UNITS = {"": 1, "K": 2**10, "M": 2**20, "G": 2**30, "T": 2**40}


@dataclass(frozen=True)
class Estimate:
    memory_bytes: float
    steps: float      # time steps of `ancf run` (t_end / dt)


def estimate(case) -> Estimate:
    n1, n2 = case.mesh.n1, case.mesh.n2
    unknowns = 12.0 * (n1 + 1) * (n2 + 1)
    band = 12.0 * (min(n1, n2) + 2)     # reverse Cuthill–McKee numbers across the short side
    memory = BASE_BYTES + BYTES_PER_ELEMENT * n1 * n2 + FACTOR_BYTES * unknowns * band
    return Estimate(memory, case.solver.t_end / case.solver.dt)


def size_text(n: float) -> str:
    for unit in ("T", "G", "M", "K"):
        if n >= _UNITS[unit]:
            return f"{n / _UNITS[unit]:.3g} {unit}iB"
    return f"{n:.0f} B"


def available_memory() -> float:
    """MemAvailable from /proc/meminfo (else the physical memory), or a container's
    cgroup limit when that is lower."""
    return min(_meminfo(), _cgroup_limit())


def _cgroup_limit() -> float:
    try:
        with open("/sys/fs/cgroup/memory.max") as fh:
            text = fh.read().strip()
        return float(text) if text.isdigit() else float("inf")
    except (OSError, ValueError):
        return float("inf")


def _meminfo() -> float:
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return float("inf")


def _env_limit(name, parse, default):
    text = os.environ.get(name, "").strip()
    if not text:
        return default
    value = parse(text)
    if value is None or not value > 0:
        raise CaseError(f"environment variable {name} = {text!r}: expected "
                        + ("a size such as 64G or 500M" if name == MEMORY_ENV
                           else "a positive number of steps"))
    return value


def _size(text):
    m = re.fullmatch(r"([0-9.]+(?:[eE][+-]?[0-9]+)?)\s*([KMGT]?)(?:i?B)?", text.upper())
    try:
        return float(m.group(1)) * _UNITS[m.group(2)] if m else None
    except ValueError:
        return None


def _count(text):
    try:
        return float(text)
    except ValueError:
        return None


def check(case, *, steps=True) -> Estimate:
    """The estimate, or CaseError naming the key when it is over the budget; `steps`: the
    command integrates in time (only `ancf run` does)."""
    e = estimate(case)
    memory_limit = _env_limit(MEMORY_ENV, _size, None)
    limit = memory_limit if memory_limit is not None else available_memory()
    if e.memory_bytes > limit:
        n1, n2 = case.mesh.n1, case.mesh.n2
        whose = f"set {MEMORY_ENV}" if memory_limit is None else f"raise {MEMORY_ENV} ({size_text(limit)})"
        source = "the budget" if memory_limit is not None else "this machine has available"
        raise CaseError(
            f"[mesh] n1 = {n1}, n2 = {n2}: the {n1} × {n2} mesh needs about "
            f"{size_text(e.memory_bytes)} of memory, more than the {size_text(limit)} {source}; "
            f"use a coarser mesh, or {whose}, e.g. {MEMORY_ENV}={_round_up(e.memory_bytes)}, if you mean it")
    if steps:
        s = case.solver
        step_limit = _env_limit(STEPS_ENV, _count, DEFAULT_MAX_STEPS)
        if e.steps > min(step_limit, HARD_MAX_STEPS):
            if e.steps > HARD_MAX_STEPS:
                hint = (f"more than {HARD_MAX_STEPS:.0e}, beyond which double precision cannot tell "
                        f"the step times apart; use a larger dt or a shorter t_end")
            else:
                hint = (f"more than the budget of {step_limit:.3g}; use a larger dt or a shorter t_end, "
                        f"or set {STEPS_ENV}={_round_up(e.steps, '')} if you mean it")
            raise CaseError(f"[solver] t_end = {s.t_end:g}, dt = {s.dt:g}: {e.steps:.3g} time steps, {hint}")
    return e


def _round_up(n, unit="G"):
    """A value to suggest for a limit: n rounded up to a whole unit."""
    return f"{math.ceil(n / (_UNITS[unit] if unit else 1))}{unit}"
