"""Closed-form projectile motion in a vacuum, on SI floats (numpy broadcasting).

Every function takes plain floats or numpy arrays in SI units (m, s, m/s, rad,
m/s^2) and broadcasts.  Angles are elevations from the +x axis toward +y.  Where a
question has no answer (a height never reached, a point out of reach) the result is
NaN; the unit-aware layer (:mod:`ballistica.analytic`) turns that into an error.

Equation numbers refer to the seed document (the projectile-motion teaching module);
where the seed slips, the docstring says so and this code is the physically correct
form (see ERRATA).
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import kernel

#: Relative slack (in units of machine epsilon times the size of the terms) below
#: which a negative discriminant in :func:`angles_through` is taken as round-off.
_ENVELOPE_SLACK = 8.0 * np.finfo(float).eps

def _sqrt_or_nan(d):
    """sqrt(d) where d >= 0, NaN where not."""
    if type(d) is float:
        return math.sqrt(d) if d >= 0.0 else math.nan
    return np.sqrt(np.where(d >= 0.0, d, np.nan))


# Plain Python floats take the math module's functions (about 20 times faster than a
# numpy ufunc on a scalar; the inverse solvers call these in their inner set-up),
# anything else numpy's, which broadcast.
def _sin(a):
    return math.sin(a) if type(a) is float else np.sin(a)


def _cos(a):
    return math.cos(a) if type(a) is float else np.cos(a)


def _tan(a):
    return math.tan(a) if type(a) is float else np.tan(a)


def _atan2(y, x):
    return math.atan2(y, x) if type(y) is float and type(x) is float else np.arctan2(y, x)


__all__ = [
    "velocity_after", "displacement_after", "speed_squared_after",
    "velocity_components", "x_at", "vx_at", "y_at", "vy_at", "vy_squared_at_height",
    "apex_time", "apex_height", "apex_x", "height_at_x", "times_at_height",
    "time_of_flight", "horizontal_range", "angle_of_max_range", "max_range",
    "angles_through", "max_height_at", "angle_of_max_height_at", "min_speed_to_reach",
    "aim_height", "energy_per_mass",
]


# --- constant acceleration, Eqs. (1)-(3) ----------------------------------------------

def velocity_after(v0, a, t):
    """Eq. (1): v = v0 + a t  [m/s]."""
    return v0 + a * t


def displacement_after(v0, a, t):
    """Eq. (2): x - x0 = v0 t + a t^2 / 2  [m]."""
    return v0 * t + 0.5 * a * t * t


def speed_squared_after(v0, a, dx):
    """Eq. (3): v^2 = v0^2 + 2 a (x - x0)  [m^2/s^2]."""
    return v0 * v0 + 2.0 * a * dx


# --- components and the motion in time, Eqs. (4)-(15) ----------------------------------

def velocity_components(speed, angle):
    """Eqs. (4)-(5): v0x = v0 cos(theta0), v0y = v0 sin(theta0)  [m/s]."""
    return speed * _cos(angle), speed * _sin(angle)


def x_at(t, speed, angle, x0=0.0):
    """Eq. (7): x = x0 + v0 cos(theta0) t  [m] (no horizontal acceleration)."""
    return x0 + speed * _cos(angle) * t


def vx_at(t, speed, angle):
    """Eq. (9): v_x = v0 cos(theta0), constant in time  [m/s]."""
    return speed * _cos(angle) + 0.0 * t


def y_at(t, speed, angle, g, y0=0.0):
    """Eq. (11): y = y0 + v0 sin(theta0) t - g t^2 / 2  [m]."""
    return y0 + speed * _sin(angle) * t - 0.5 * g * t * t


def vy_at(t, speed, angle, g):
    """Eq. (13): v_y = v0 sin(theta0) - g t  [m/s]."""
    return speed * _sin(angle) - g * t


def vy_squared_at_height(y, speed, angle, g, y0=0.0):
    """Eqs. (14)-(15): v_y^2 = (v0 sin(theta0))^2 - 2 g (y - y0)  [m^2/s^2].

    Negative where the height is never reached.  (The seed prints the labels of
    Eqs. (14) and (15) out of order; this is Eq. (15), with a_y = -g.)
    """
    vy0 = speed * _sin(angle)
    return vy0 * vy0 - 2.0 * g * (y - y0)


# --- apex, Eq. (16) ------------------------------------------------------------------

def apex_time(speed, angle, g):
    """Time of the highest point, v_y = 0 in Eq. (13): t = v0 sin(theta0) / g  [s].

    Negative for a downward launch: the apex of that parabola lies before launch.
    """
    return speed * _sin(angle) / g


def apex_height(speed, angle, g, y0=0.0):
    """Eq. (16) plus the launch height: y = y0 + (v0 sin(theta0))^2 / (2 g)  [m]."""
    vy0 = speed * _sin(angle)
    return y0 + vy0 * vy0 / (2.0 * g)


def apex_x(speed, angle, g, x0=0.0):
    """Downrange position of the apex: x0 + v0^2 sin(theta0) cos(theta0) / g  [m]."""
    return x0 + speed * speed * _sin(angle) * _cos(angle) / g


# --- the path, Eq. (17) --------------------------------------------------------------

def height_at_x(x, speed, angle, g, x0=0.0, y0=0.0):
    """Eq. (17): y = y0 + (x - x0) tan(theta0) - g (x - x0)^2 / (2 (v0 cos(theta0))^2)  [m].

    Defined for |theta0| < 90 deg and v0 > 0; at +-90 deg the path is the vertical
    line x = x0 and y(x) is not a function (the caller must refuse that case).
    """
    dx = x - x0
    vx = speed * _cos(angle)
    return y0 + dx * _tan(angle) - g * dx * dx / (2.0 * vx * vx)


def times_at_height(y, speed, angle, g, y0=0.0):
    """Both roots of Eq. (11) for a height y: t = (v0y -+ sqrt(v0y^2 - 2 g (y - y0))) / g.

    Returns ``(t_early, t_late)`` [s]; NaN where the height is never reached.  Roots
    may be negative (before launch); the unit-aware layer keeps those with t >= 0.
    """
    vy0 = speed * _sin(angle)
    disc = vy0 * vy0 - 2.0 * g * (y - y0)
    root = _sqrt_or_nan(disc)
    return (vy0 - root) / g, (vy0 + root) / g


def time_of_flight(speed, angle, g, y0=0.0, landing_height=0.0):
    """Time to come down to ``landing_height``: the later root of Eq. (11)  [s].

    t = (v0y + sqrt(v0y^2 + 2 g (y0 - y_land))) / g.  For y0 = y_land this is Eq. (19),
    t = 2 v0 sin(theta0) / g.  NaN where the landing height is above the apex.
    """
    return times_at_height(landing_height, speed, angle, g, y0)[1]


def horizontal_range(speed, angle, g, y0=0.0, landing_height=0.0):
    """Horizontal distance travelled by the time the projectile comes down to
    ``landing_height``: x - x0 = v0 cos(theta0) t_flight  [m].

    For y0 = y_land: x - x0 = (v0^2 / g) sin(2 theta0).  The seed's Eq. (21) prints
    2 v0^2 / g, a factor 2 too large; Eq. (20) already holds the 2 that the identity
    sin(2 theta) = 2 sin(theta) cos(theta) absorbs (ERRATA).  The seed also says
    "substituting Eq. (18)" where Eq. (19), the flight time, is meant.
    """
    return speed * _cos(angle) * time_of_flight(speed, angle, g, y0, landing_height)


def angle_of_max_range(speed, g, y0=0.0, landing_height=0.0):
    """Launch angle of greatest range to a landing height Delta = y0 - y_land below launch:

        tan(theta*) = v0 / sqrt(v0^2 + 2 g Delta)      [rad]

    (45 deg only for Delta = 0; below 45 deg from a height).  Lichtenberg & Wills,
    Am. J. Phys. 46, 546 (1978).  NaN where the landing height can't be reached.
    """
    s = speed * speed + 2.0 * g * (y0 - landing_height)
    return _atan2(speed, _sqrt_or_nan(s))


def max_range(speed, g, y0=0.0, landing_height=0.0):
    """Greatest range to a landing height: R* = (v0 / g) sqrt(v0^2 + 2 g (y0 - y_land))  [m]."""
    s = speed * speed + 2.0 * g * (y0 - landing_height)
    return speed / g * _sqrt_or_nan(s)


# --- inverse problems ---------------------------------------------------------------

def angles_through(x, y, speed, g):
    """The two launch angles whose vacuum path passes through (x, y), relative to the
    launch point, x > 0:

        tan(theta) = (v0^2 -+ sqrt(v0^4 - g (g x^2 + 2 y v0^2))) / (g x)

    Returns ``(flat, lofted)`` in rad, flat <= lofted; NaN where the point is out of
    reach.  (Eq. (17) is a quadratic in tan(theta); its other roots differ by pi and
    describe the same lines pointed backwards.)
    """
    v2 = speed * speed
    disc = v2 * v2 - g * (g * x * x + 2.0 * y * v2)
    # A point on the envelope (e.g. at exactly min_speed_to_reach) gives disc = 0 in
    # exact arithmetic but +-1 or 2 ulp of the terms here: count that as 0 (one angle).
    scale = v2 * v2 + g * g * x * x + 2.0 * g * np.abs(y) * v2
    if type(disc) is float:
        disc = 0.0 if abs(disc) <= _ENVELOPE_SLACK * scale else disc
    else:
        disc = np.where(np.abs(disc) <= _ENVELOPE_SLACK * scale, 0.0, disc)
    root = _sqrt_or_nan(disc)
    return _atan2(v2 - root, g * x), _atan2(v2 + root, g * x)


@kernel
def flat_angle_through(x, y, speed, g):
    """The flat angle of :func:`angles_through` for floats, compiled (the inverse
    solvers start their compiled searches from it): the same operations in the same
    order, so the same bits as ``angles_through(x, y, speed, g)[0]`` (a test checks)."""
    v2 = speed * speed
    disc = v2 * v2 - g * (g * x * x + 2.0 * y * v2)
    scale = v2 * v2 + g * g * x * x + 2.0 * g * abs(y) * v2
    if abs(disc) <= _ENVELOPE_SLACK * scale:
        disc = 0.0
    root = math.sqrt(disc) if disc >= 0.0 else math.nan
    return math.atan2(v2 - root, g * x)


def max_height_at(x, speed, g):
    """Highest point reachable at horizontal distance x (the envelope of all paths,
    the 'safety parabola'): y_max = v0^2 / (2 g) - g x^2 / (2 v0^2)  [m]."""
    v2 = speed * speed
    return v2 / (2.0 * g) - g * x * x / (2.0 * v2)


def angle_of_max_height_at(x, speed, g):
    """The angle whose path touches the envelope at x: tan(theta) = v0^2 / (g x)  [rad]."""
    return _atan2(speed * speed, g * x)


def min_speed_to_reach(x, y, g):
    """Least launch speed whose path passes through (x, y), and its angle:

        v_min^2 = g (y + sqrt(x^2 + y^2)),   tan(theta) = (y + sqrt(x^2 + y^2)) / x

    i.e. the angle bisects the vertical and the line of sight.  Returns (speed [m/s],
    angle [rad]).
    """
    r = np.hypot(x, y)
    # y + r cancels for a target far below (y < 0, |y| >> x): use x^2 / (r - y) there.
    q = np.where(y >= 0.0, y + r, x * x / np.where(y >= 0.0, 1.0, r - y))
    return _sqrt_or_nan(g * q), _atan2(q, x)


def aim_height(distance, angle):
    """Seed Example 2 b): height above the target of the point the barrel points at,
    along the line of sight at horizontal ``distance``: h = d tan(theta0)  [m]."""
    return distance * _tan(angle)


def energy_per_mass(vx, vy, y, g):
    """Mechanical energy per unit mass, (vx^2 + vy^2) / 2 + g y  [J/kg] (conserved in vacuum)."""
    return 0.5 * (vx * vx + vy * vy) + g * y
