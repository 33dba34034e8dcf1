"""Bad input to the inverse solvers is refused with an InputError naming the field;
every search is bounded (NoSolutionError, never a hang); a tolerance the integrator
can't meet says so and names rtol (DESIGN section 7)."""

from __future__ import annotations

import math
import time

import pytest

import ballistica as bl
from ballistica import solve

ENV = bl.Environment(gravity="9.81 m/s^2")
BALL = bl.presets.get("tennis-ball")
TARGET = ("20 m", "1 m")
SERVE = bl.Launch(speed="30 m/s", angle="0 deg", height="2.5 m")


def _angles(**overrides):
    args = dict(target=TARGET, speed="30 m/s", body=BALL, environment=ENV, height="2.5 m")
    args.update(overrides)
    return solve.angles_through(**args)


@pytest.mark.parametrize("overrides, field, shown", [
    ({"target": ("0 m", "1 m")}, "target.x", "'0 m'"),
    ({"target": ("-5 m", "1 m")}, "target.x", "'-5 m'"),
    ({"speed": "0 m/s"}, "speed", "'0 m/s'"),
    ({"speed": "-3 m/s"}, "speed", "'-3 m/s'"),
    ({"speed": "nan m/s"}, "speed", "'nan m/s'"),
    ({"speed": "inf m/s"}, "speed", "'inf m/s'"),
    ({"speed": 30}, "speed", "30"),
    ({"speed": "30 m"}, "speed", "'30 m'"),
    ({"target": ("20 m", "1 kg")}, "target.y", "'1 kg'"),
    ({"target": ("20 s", "1 m")}, "target.x", "'20 s'"),
    ({"target": "20 m"}, "target", "'20 m'"),
    ({"target": ("20 m", "1 m", "0 m")}, "target", "('20 m', '1 m', '0 m')"),
    ({"height": "2.5"}, "height", "'2.5'"),
    ({"branch": "up"}, "branch", "'up'"),
    ({"tolerance": "0 m"}, "tolerance", "'0 m'"),
    ({"tolerance": "-1e-6 m"}, "tolerance", "'-1e-6 m'"),
    ({"tolerance": "1e-6 s"}, "tolerance", "'1e-6 s'"),
    ({"max_evaluations": 5}, "max_evaluations", "5"),
    ({"max_evaluations": 0}, "max_evaluations", "0"),
    ({"max_evaluations": 100.0}, "max_evaluations", "100.0"),
    ({"max_evaluations": True}, "max_evaluations", "True"),
    ({"method": "euler"}, "method", "'euler'"),
])
def test_bad_input_names_the_field(overrides, field, shown):
    with pytest.raises(bl.InputError) as info:
        _angles(**overrides)
    assert info.value.field == field
    message = str(info.value)
    assert message.startswith(f"{field}: got {shown}")
    assert "allowed:" in message


def test_a_bare_number_shows_both_spellings():
    with pytest.raises(bl.InputError) as info:
        _angles(speed=30)
    assert "'30 m/s'" in str(info.value) and "Q_(30, 'm/s')" in str(info.value)


@pytest.mark.parametrize("call, field", [
    (lambda: solve.lowest_angle_clearing(obstacle_x="12.25 m", obstacle_height="0.91 m", speed="30 m/s", body=BALL, environment=ENV,
                                         margin="-1 cm"), "margin"),
    (lambda: solve.highest_angle_clearing(obstacle_x="12.25 m", obstacle_height="0.91 m", speed="30 m/s", body=BALL, environment=ENV,
                                          ball_radius="-1 cm"), "ball_radius"),
    (lambda: solve.lowest_angle_clearing(obstacle_x="0 m", obstacle_height="0.91 m", speed="30 m/s", body=BALL, environment=ENV), "target.x"),
    (lambda: solve.lowest_angle_clearing(obstacle_x="12.25 m", obstacle_height="0.91 kg", speed="30 m/s", body=BALL, environment=ENV),
     "obstacle_height"),
    (lambda: solve.clearance(SERVE, "-1 m", "0.91 m", BALL, ENV), "obstacle_x"),
    (lambda: solve.clearance(SERVE, "12.25 m", "0.91 m", BALL, ENV, ball_radius="-3 cm"),
     "ball_radius"),
    (lambda: solve.angle_of_max_range(speed="30 m/s", body=BALL, environment=ENV, landing_height="1 m"),
     "landing_height"),
    (lambda: solve.angle_of_max_range(speed="0 m/s", body=BALL, environment=ENV), "speed"),
    (lambda: solve.speed_to_reach(target=TARGET, angle="90 deg", body=BALL, environment=ENV), "angle"),
    (lambda: solve.speed_to_reach(target=TARGET, angle="10", body=BALL, environment=ENV), "angle"),
    (lambda: solve.speed_to_reach(target=("-1 m", "0 m"), angle="10 deg", body=BALL, environment=ENV), "target.x"),
    (lambda: solve.min_speed_to_reach(target=("0 m", "1 m"), body=BALL, environment=ENV), "target.x"),
    (lambda: solve.min_speed_to_reach(target=("10 m", "1 m"), body=BALL, environment=ENV, height="nan m"), "height"),
    (lambda: solve.aim_point(target=TARGET, speed="30 m/s", body=BALL, environment=ENV, height="2.5 kg"), "height"),
    (lambda: solve.zero(distance="100 m", speed="100 m/s", body=BALL, environment=ENV, sight_height="5 s"), "sight_height"),
    (lambda: solve.angles_through(target=TARGET, speed="30 m/s", body="tennis-ball", environment=ENV), "body"),
    (lambda: solve.angles_through(target=TARGET, speed="30 m/s", body=BALL, environment="isa"), "environment"),
])
def test_every_solver_names_the_bad_field(call, field):
    with pytest.raises(bl.InputError) as info:
        call()
    assert info.value.field == field
    assert str(info.value).startswith(f"{field}: got ")


# --- bounded searches ------------------------------------------------------------------

HARD = dict(target=("20 m", "1 m"), speed="15.81 m/s")  # just above the min speed ~15.80


@pytest.mark.parametrize("call", [
    pytest.param(lambda n: _angles(**HARD, max_evaluations=n), id="angles-near-edge-of-reach"),
    pytest.param(lambda n: _angles(**HARD, branch="lofted", max_evaluations=n), id="lofted"),
    pytest.param(lambda n: solve.min_speed_to_reach(target=TARGET, body=BALL, environment=ENV, height="2.5 m",
                                                    max_evaluations=n), id="min-speed"),
    pytest.param(lambda n: solve.angle_of_max_range(speed="30 m/s", body=BALL, environment=ENV, max_evaluations=n),
                 id="max-range"),
])
def test_a_tiny_evaluation_budget_raises_no_solution_and_never_hangs(call):
    call(400)  # the default budget is enough for the same problem (and compiles its path)
    start = time.perf_counter()
    with pytest.raises(bl.NoSolutionError) as info:
        call(10)
    assert time.perf_counter() - start < 5.0
    assert "max_evaluations=10" in str(info.value)
    assert "raise max_evaluations" in str(info.value)


def test_a_tolerance_tighter_than_the_integrator_returns_flagged_answers():
    # 1e-17 m is below the round-off of a height of ~1 m (2e-16 m): no flight meets it.
    # Both branches come back (not discarded), flagged, with their true miss
    # (tests/solve/test_solve_honesty.py checks that miss against rtol 1e-13 flights).
    found = _angles(tolerance="1e-17 m")
    assert len(found) == 2
    for s, ref in zip(found, _angles()):
        assert not s.meets_tolerance
        assert s.miss.m_as("m") > 1e-17
        assert math.isfinite(s.miss_error.m_as("m"))
        assert abs(s.angle.m_as("rad") - ref.angle.m_as("rad")) < 1e-6


def test_table_drag_lofted_shot_meets_a_nanometre():
    """The rough-sphere table once made a lofted 86 deg shot's miss noisy at the 1e-7 m
    level whatever the rtol (steps crossed the table's knots): asking for 1 nm raised even
    at rtol 1e-12 ("reached 4.67e-07 m").  With steps that end on knots the solve meets 1 nm
    at rtol 1e-12, and the answer flown again at rtol 1e-13 passes the target within it."""
    body = bl.presets.get("seed-rigid-body")
    (answer,) = solve.angles_through(target=("12.25 m", "0.91 m"), speed="30 m/s", body=body,
                                     environment=ENV, height="2.5 m", tolerance="1e-9 m",
                                     branch="lofted", rtol=1e-12)
    assert answer.angle.m_as("deg") > 80.0 and answer.meets_tolerance
    traj = bl.fly(bl.Launch(speed="30 m/s", angle=answer.angle, height="2.5 m"), body, ENV,
                  until=[bl.CrossesPlane(x="12.25 m")], rtol=1e-13, atol=1e-13)
    assert abs(traj.si.y[-1][1] - 0.91) <= 1e-9


def test_a_nanometre_beyond_the_default_rtol_is_flagged_not_claimed():
    """The same lofted shot at the default rtol 1e-10: its 6 s flight is accurate to
    about 2e-8 m there, so asking for 1 nm returns the angle flagged (meets_tolerance
    False) with its verified miss above 1 nm, rather than an angle that claims to meet it."""
    (s,) = solve.angles_through(target=("12.25 m", "0.91 m"), speed="30 m/s",
                                body=bl.presets.get("seed-rigid-body"), environment=ENV,
                                height="2.5 m", tolerance="1e-9 m", branch="lofted")
    assert not s.meets_tolerance
    assert s.miss.m_as("m") + s.miss_error.m_as("m") > 1e-9


def test_unreachable_is_no_solution_not_input_error():
    with pytest.raises(bl.NoSolutionError) as info:
        _angles(target=("20 m", "40 m"))
    assert not isinstance(info.value, bl.InputError)
    assert "out of reach" in str(info.value)
    assert set(info.value.best) >= {"x_m", "height_m", "angle_rad", "angle_deg"}
