"""One flight from Python, with the validity-range extremes of its samples.

:func:`ballistica.fly` checks every flight's samples against the stated validity
ranges of the body's drag and lift models (Reynolds number, Mach number, spin
factor).  :func:`integrate_with_extremes` integrates the packed problem
(:func:`.flight.integrate`, unchanged) and, in the same compiled call, takes those
extremes over the samples it wrote (:func:`.rhs.extremes_along`): one crossing of
the Python/numba seam per flight instead of two, and no Python views of the output
buffer.  :func:`run_with_extremes` is its Python driver; a flight whose buffers
fill up is flown again by :func:`.flight.run_packed` (which grows them).
"""

from __future__ import annotations

import numpy as np

from . import layout as lay
from . import status as st
from ._jit import kernel
from .flight import RawFlight, Sizes, extremes_along, integrate, run_packed
from .layout import I_CAPACITY, I_EVENT_CAPACITY, I_KEEP_DENSE, S_SAMPLES
from .rhs import extremes_along as _rhs_extremes_along

__all__ = ["N_EXTREMES", "integrate_with_extremes", "run_with_extremes"]

#: (Re min, Re max, Mach max, S min, S max): see :func:`.rhs.extremes_along`
N_EXTREMES = 5


@kernel
def integrate_with_extremes(static, index, start, out, iout, extremes):
    """:func:`.flight.integrate` of (static, index, start) into (out, iout), then the
    extremes of :func:`.rhs.extremes_along` over the samples written, into
    ``extremes`` (N_EXTREMES,); return the status code.  The extremes are meaningful
    unless the status is BUFFER_FULL."""
    code = integrate(static, index, start, out, iout)
    output = lay.output_view(out, iout, index[I_CAPACITY], index[I_EVENT_CAPACITY],
                             index[I_KEEP_DENSE] != 0)
    n = output.stats[S_SAMPLES]
    _rhs_extremes_along(output.y[:n], lay.problem_view(static, index, start), extremes)
    return code


def run_with_extremes(static: np.ndarray, index: np.ndarray, start: np.ndarray,
                      sizes: Sizes) -> tuple[RawFlight, np.ndarray]:
    """(the raw record of the flight, its extremes (N_EXTREMES,)); ``sizes`` is
    :func:`.flight.sizes_of` of ``index``."""
    out = np.empty(sizes.out_size)
    iout = np.empty(sizes.iout_size, dtype=np.int64)
    extremes = np.empty(N_EXTREMES)
    code = integrate_with_extremes(static, index, start, out, iout, extremes)
    if code != st.BUFFER_FULL:
        return RawFlight(code, out, iout, sizes), extremes
    raw = run_packed(static, index, start, sizes)  # grows the buffers and flies again
    extremes_along(static, index, raw.y, extremes)
    return raw, extremes
