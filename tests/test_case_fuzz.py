"""Generated case dicts around the bundled cases: parsing either accepts a case that then
builds, or raises CaseError naming a key; never another exception, never a long wait."""
import copy
import math
import os
import time
import warnings
from contextlib import contextmanager
from pathlib import Path

import tomllib
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from ancf import case as case_module
from ancf.case import CaseError, bundled_cases, load_case, parse_case
from ancf.system import system_of

BASES = {name: tomllib.loads(Path(load_case(name).source).read_text()) for name, _ in bundled_cases()}
KEYS = sorted({k for d in BASES.values() for table in d.values() if isinstance(table, dict) for k in table}
              | {k for d in BASES.values() for table in d.values() if isinstance(table, list)
                 for entry in table for k in entry} | {"n1", "n2", "tol", "count", "about", "every",
                                                       "vtk_every",
                                                       "plot", "alpha", "beta1", "beta2", "axis", "joint",
                                                       "orientation", "method", "newton", "gauss",
                                                       "max_iter"})
TABLES = ["plate", "material", "mesh", "boundary", "gravity", "load", "body", "damping", "solver", "modes",
          "output", "sweep", "title"]
# What a message must mention: a table, a key, or the environment variable of the budget.
NAMES = TABLES + KEYS + ["ANCF_MAX_MEMORY", "ANCF_MAX_STEPS"]

numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-10, 10), st.integers(-2**70, 2**70),
    st.sampled_from([0, 1, -1, 10**400, -10**400, 2**63 - 1, 10_000_000, 1e-300, 5e-324, 1e300, 1.8e308,
                     1e-15, 1e-2, 0.5, 1e100, 1e-100, math.nan, math.inf])
)


def nested(depth):
    value = []
    for _ in range(depth):
        value = [value]
    return value


scalars = st.one_of(numbers, st.booleans(), st.text(max_size=12),
                    st.sampled_from(["clamped", "p1=0", "revolute", "fixed", "cardan", "full", "modified",
                                     "generalized-alpha", "hht-alpha", "static", "quadratic", "none"]))
values = st.one_of(
    scalars,
    st.lists(numbers, max_size=4),
    st.lists(st.lists(numbers, max_size=3), max_size=3),
    st.dictionaries(st.sampled_from(KEYS), scalars, max_size=3),
    st.integers(1, 3000).map(nested),
)


@st.composite
def mutated_cases(draw):
    data = copy.deepcopy(BASES[draw(st.sampled_from(sorted(BASES)))])
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["scale", "scale", "scale", "set", "set", "delete", "misspell", "table",
                                     "mesh"]))
        table = draw(st.sampled_from(TABLES))
        target = data.get(table)
        if isinstance(target, list) and target:
            target = target[draw(st.integers(0, len(target) - 1))]
        if kind == "mesh":
            data["mesh"] = {"n1": draw(st.integers(1, 40) | numbers),
                            "n2": draw(st.integers(1, 40) | numbers)}
        elif kind == "table":
            data[table] = draw(values)
        elif not isinstance(target, dict):
            data[table] = {draw(st.sampled_from(KEYS)): draw(values)}
        elif kind == "scale" and target:   # the same number, orders of magnitude off
            key = draw(st.sampled_from(sorted(target)))
            v = target[key]
            factor = 10.0 ** draw(st.integers(-6, 6)) * draw(st.sampled_from([1, -1, 0.5]))
            if isinstance(v, bool) or not isinstance(v, (int, float, list)):
                target[key] = draw(values)
            elif isinstance(v, list):   # (an earlier mutation may have left a huge int here)
                target[key] = [x * factor if isinstance(x, (int, float)) and abs(x) < 1e300 else x for x in v]
            else:
                target[key] = (v * factor if isinstance(v, float) else
                               max(1, int(v % 10**6 * abs(factor)) % 50))
        elif kind == "delete" and target:
            del target[draw(st.sampled_from(sorted(target)))]
        elif kind == "misspell" and target:
            key = draw(st.sampled_from(sorted(target)))
            target[key[:-1] + draw(st.sampled_from("sxe_"))] = target.pop(key)
        else:
            target[draw(st.sampled_from(KEYS))] = draw(values)
    return data


@contextmanager
def small_budget():
    """A budget of 300 MB: large meshes are refused rather than built, which keeps this fast."""
    old = os.environ.get("ANCF_MAX_MEMORY")
    os.environ["ANCF_MAX_MEMORY"] = "300M"
    try:
        yield
    finally:
        if old is None:
            del os.environ["ANCF_MAX_MEMORY"]
        else:
            os.environ["ANCF_MAX_MEMORY"] = old


@settings(max_examples=1500, derandomize=True, deadline=None, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(mutated_cases())
def test_parse_accepts_a_buildable_case_or_names_the_key(data):
    t0 = time.perf_counter()
    with small_budget(), warnings.catch_warnings():
        warnings.simplefilter("ignore")     # overflow in a built model is not the question here
        try:
            case = parse_case(data)
        except CaseError as err:
            message = str(err)
            assert "\n" not in message and any(name in message for name in NAMES), message
            event("rejected")
        else:
            system_of(case)
            event("accepted and built")
    assert time.perf_counter() - t0 < 5.0


def test_the_magnitude_bound_is_what_the_messages_say():
    # the documented bounds, so that a change of them is a deliberate one
    assert case_module.MAX_MAGNITUDE == 1e100 and case_module.TOL_RANGE == (1e-15, 1e-2)
