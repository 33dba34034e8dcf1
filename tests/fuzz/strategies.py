"""Hypothesis strategies of hostile and careless input, and the fuzz-case counter.

Every fuzz test records each example's outcome with :func:`record`; the conftest of this
folder prints the counts per entry point at the end of the run (CI's log shows them).
``BALLISTICA_FUZZ_EXAMPLES`` sets the examples per entry point (default 2000).
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections import Counter, defaultdict

import numpy as np
import pint
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from ballistica.errors import (DataError, InputError, IntegrationLimitError, NoSolutionError,
                               ScenarioError)
from ballistica.units import Q_

EXAMPLES = int(os.environ.get("BALLISTICA_FUZZ_EXAMPLES", "2000"))
FUZZ = settings(max_examples=EXAMPLES, deadline=None, derandomize=True, database=None,
                suppress_health_check=list(HealthCheck))
#: The exceptions the public API documents (docs/errors.md); anything else is a bug.
DOCUMENTED = (InputError, NoSolutionError, IntegrationLimitError, DataError, ScenarioError)

COUNTS: dict[str, Counter] = defaultdict(Counter)


def record(entry: str, outcome: str) -> None:
    COUNTS[entry][outcome] += 1


def call(entry: str, func, *args, check_finite: bool = True, **kwargs):
    """Call ``func``; a result must be finite, an exception documented.  Returns the result
    or None, and records the outcome ('ok' or the exception's class name)."""
    try:
        result = func(*args, **kwargs)
    except DOCUMENTED as exc:
        record(entry, type(exc).__name__)
        text = str(exc)
        assert text and "\n" not in text.strip() or isinstance(exc, IntegrationLimitError), text
        return None
    except Exception as exc:  # an undocumented exception: show the call that raised it
        raise AssertionError(f"{entry}(*{args!r}, **{kwargs!r}) raised "
                             f"{type(exc).__name__}: {exc}") from exc
    if check_finite:
        assert finite(result), (entry, args, kwargs, result)
    record(entry, "ok")
    return result


def finite(value) -> bool:
    """Every number in a result (quantities, floats, tuples, dataclasses) is finite."""
    if isinstance(value, pint.Quantity):
        return bool(np.all(np.isfinite(np.asarray(value.magnitude, dtype=float))))
    if isinstance(value, (float, np.floating)):
        return math.isfinite(value)
    if isinstance(value, tuple):
        return all(finite(v) for v in value)
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        if type(value).__name__ == "Clearance" and not value.reaches_obstacle:
            return True  # documented: NaN height and infinite time when it never gets there
        if type(value).__name__ == "AimSolution" and not value.meets_tolerance \
                and value.miss_error.m == math.inf:
            # documented (docs/errors.md): an answer no re-flight could verify within the
            # solve's limits has an infinite error estimate and is flagged
            return all(finite(getattr(value, name)) for name in
                       ("angle", "flight_time", "impact_speed", "impact_angle", "miss"))
        return all(finite(getattr(value, f.name)) for f in dataclasses.fields(value))
    return True


# --- numbers ----------------------------------------------------------------------------

EXTREMES = [0.0, -0.0, 5e-324, 1e-300, 1e-100, 1e-12, 1.0, 1e12, 1e100, 1.5e100, 1e300,
            1.7976931348623157e308, -1e-300, -1.0, -1e100, -1e300]
floats_any = st.floats(allow_nan=True, allow_infinity=True) | st.sampled_from(EXTREMES)
ints_any = st.integers() | st.sampled_from([0, -1, 2 ** 63, 2 ** 64, 10 ** 30, 10 ** 400, -10 ** 400])

UNITS = {
    "length": ["m", "km", "cm", "mm", "yd", "ft", "inch", "mile", "lightyear", "nm"],
    "speed": ["m/s", "km/h", "mph", "knot", "ft/s"],
    "angle": ["deg", "rad", "arcmin", "turn"],
    "mass": ["kg", "g", "lb", "oz", "mg"],
    "time": ["s", "ms", "min", "hour", "day"],
    "acceleration": ["m/s^2", "ft/s^2", "gravity", "cm/s**2"],
    "density": ["kg/m^3", "g/cm^3", "lb/ft^3"],
    "viscosity": ["Pa*s", "poise", "mPa*s"],
    "area": ["m^2", "cm^2", "inch^2"],
    "temperature": ["K", "degC", "degF"],
}
INJECTIONS = [
    "__import__('os').system('touch /tmp/ballistica_fuzz_pwned')", "$(touch /tmp/ballistica_fuzz_pwned)",
    "`touch /tmp/ballistica_fuzz_pwned`", "30 m/s; rm -rf /", "${HOME}", "{{7*7}}", "%s%s%s%n",
    "' OR 1=1 --", "\x00", "30 m/s\n[launch]", "lambda: 0", "open('/etc/passwd').read()",
    "eval('1')", "exec", "m.__class__", "m.__globals__", "().__class__.__bases__",
]
BAD_EXPRESSIONS = [
    "", " ", "30 (m/s", "3 m/s/0", "30 m**(1/0)", "5 m**-0", "5 ()", "5 \u2603", "5 $",
    "10**10**10 m", "1 m**9**9**9", "(" * 60 + "1 m" + ")" * 60, "1" * 1200, "1e999 m",
    "-" * 300 + "1 m", "m^1000", "2 3 m", "nan m", "inf m", "0x1f m", "1_0 m", "1j m",
    "m + s", "15 degC * 2", "degC m", "5 // 2 m", "m..", "^", "**", "()", ")(", "1,5 m",
]


def text_junk() -> st.SearchStrategy[str]:
    alphabet = "0123456789.eE+-*/^() _msdgkhzxyCdegmindelta\t\n%$#@!,;'\"[]{}"
    return (st.text(max_size=40) | st.text(alphabet=alphabet, max_size=60)
            | st.sampled_from(BAD_EXPRESSIONS + INJECTIONS))


def magnitude_text(x: float) -> str:
    return repr(x) if math.isfinite(x) else str(x)


def good_quantity(dimension: str, low: float, high: float) -> st.SearchStrategy:
    """A valid quantity-like of ``dimension`` with an SI-ish magnitude in [low, high]."""
    unit = "m/s^2" if dimension == "acceleration" else {
        "length": "m", "speed": "m/s", "angle": "deg", "mass": "kg", "time": "s",
        "density": "kg/m^3", "viscosity": "Pa*s", "area": "m^2", "temperature": "K"}[dimension]
    numbers = st.floats(min_value=low, max_value=high, allow_nan=False) | st.sampled_from(
        [v for v in (low, high, 0.0, 1.0) if low <= v <= high])
    forms = [lambda x: f"{magnitude_text(x)} {unit}", lambda x: Q_(x, unit),
             lambda x: f"({magnitude_text(x)}) * 1 {unit}"]
    return st.tuples(numbers, st.sampled_from(forms)).map(lambda t: t[1](t[0]))


def any_quantity(dimension: str) -> st.SearchStrategy:
    """Anything a user might pass where a quantity of ``dimension`` is wanted."""
    units = UNITS[dimension]
    other = [u for d, us in UNITS.items() if d != dimension for u in us]
    return st.one_of(
        st.tuples(floats_any, st.sampled_from(units)).map(lambda t: f"{magnitude_text(t[0])} {t[1]}"),
        st.tuples(floats_any, st.sampled_from(other)).map(lambda t: f"{magnitude_text(t[0])} {t[1]}"),
        st.tuples(floats_any | ints_any, st.sampled_from(units)).map(lambda t: Q_(t[0], t[1])),
        st.tuples(st.complex_numbers(), st.sampled_from(units)).map(lambda t: Q_(t[0], t[1])),
        st.sampled_from(units).map(lambda u: Q_(np.array([1.0, 2.0]), u)),
        text_junk(), floats_any, ints_any, st.booleans(), st.none(),
        st.lists(st.sampled_from(["1 m", 2, None]), max_size=3),
    )


def mixed(good: st.SearchStrategy, bad: st.SearchStrategy, percent_good: int) -> st.SearchStrategy:
    """``good`` about ``percent_good`` % of the time (in tenths), else ``bad``."""
    tenths = max(1, min(9, round(percent_good / 10)))
    return st.integers(0, 9).flatmap(lambda k: good if k < tenths else bad)


#: moderate valid ranges, so that a valid solve or flight stays cheap
RANGES = {"length": (-1e3, 1e3), "speed": (0.0, 400.0), "angle": (-90.0, 90.0),
          "mass": (1e-4, 1e3), "time": (0.0, 100.0), "acceleration": (1e-3, 100.0),
          "density": (0.0, 10.0), "viscosity": (1e-6, 1e-3), "area": (1e-6, 1.0),
          "temperature": (150.0, 400.0)}
#: parameter name -> dimension, for calling any public function by keyword
PARAMETER_DIMENSIONS = {
    "v0": "speed", "speed": "speed", "a": "acceleration", "gravity": "acceleration",
    "t": "time", "x": "length", "dx": "length", "height": "length", "landing_height": "length",
    "obstacle_x": "length", "obstacle_height": "length", "ball_radius": "length",
    "ground_height": "length", "distance": "length", "margin": "length", "angle": "angle",
    "sight_height": "length", "azimuth": "angle", "tolerance": "length",
}


POSITIVE = {"x", "dx", "obstacle_x", "distance", "ball_radius", "margin", "sight_height",
            "tolerance"}


def argument(name: str, percent_good: int) -> st.SearchStrategy:
    if name == "target":
        x = mixed(good_quantity("length", 1e-3, 1e3), any_quantity("length"), percent_good)
        y = mixed(good_quantity("length", *RANGES["length"]), any_quantity("length"),
                  percent_good)
        return mixed(st.tuples(x, y), st.one_of(
            st.tuples(x), st.tuples(x, y, y), text_junk(), st.none(),
            st.lists(y, max_size=3)), 90)
    dimension = PARAMETER_DIMENSIONS[name]
    low, high = RANGES[dimension]
    good = good_quantity(dimension, 0.0 if name in POSITIVE else low, high)
    if name == "gravity":
        good = good_quantity("acceleration", 0.1, 100.0) | st.none()
    return mixed(good, any_quantity(dimension), percent_good)
