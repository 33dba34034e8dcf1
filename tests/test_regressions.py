"""Regression tests: each pins a defect found in review, so it stays fixed."""

from __future__ import annotations

import math
import time

import pytest

import ballistica as bl
from ballistica import solve
from ballistica.cli import main
from ballistica.errors import DataError, InputError, NoSolutionError

TENNIS = bl.presets.get("tennis-ball")


def test_min_speed_for_a_target_beyond_the_drag_limited_range_is_quick():
    start = time.perf_counter()
    best = solve.min_speed_to_reach(target=("300 m", "0 m"), body=TENNIS)
    assert time.perf_counter() - start < 5.0
    # at that speed the target is just reached: two solutions merge (within tolerance)
    v = best.speed.m_as("m/s")
    found = solve.angles_through(target=("300 m", "0 m"), speed=f"{1.01 * v} m/s", body=TENNIS)
    assert len(found) == 2
    with pytest.raises(NoSolutionError):
        solve.angles_through(target=("300 m", "0 m"), speed=f"{0.99 * v} m/s", body=TENNIS)


def test_a_target_the_ball_never_gets_to_says_so_with_the_farthest_reach():
    with pytest.raises(NoSolutionError, match="never gets as far as x = 200 m") as info:
        solve.angles_through(target=("200 m", "1 m"), speed="30 m/s", body=TENNIS)
    best = info.value.best
    assert best["farthest_m"] < 200.0
    # no launch angle goes farther at that floor (a scan of real flights)
    floor = best["at_height_m"]
    for deg in range(-10, 80, 5):
        traj = bl.fly(bl.Launch("30 m/s", f"{deg} deg"), TENNIS, until=[bl.Ground(f"{floor} m")])
        assert traj.summary.range.m_as("m") <= best["farthest_m"] + 1e-6


def test_apex_of_a_flight_stopped_while_rising_is_its_end():
    traj = bl.fly(bl.Launch("20 m/s", "45 deg"), None, until=[bl.CrossesPlane(x="5 m")])
    assert traj.summary.apex_height.m_as("m") == pytest.approx(traj.si.y[-1, 1], abs=1e-12)
    assert traj.summary.apex_height.m_as("m") > 4.0


def test_a_temperature_offset_in_degC_is_refused():
    with pytest.raises(InputError, match="delta_degC"):
        bl.Air.isa(temperature_offset="10 degC")
    hot = bl.Air.isa(temperature_offset="10 delta_degC")
    assert hot.density.m_as("kg/m^3") == pytest.approx(
        bl.Air.isa(temperature_offset="10 K").density.m_as("kg/m^3"), rel=1e-15)


def test_events_given_lists_fly():
    sphere = bl.HitsSphere(center=["10 m", "2 m", "0 m"], radius="0.5 m")
    plane = bl.CrossesPlane(normal=[1.0, 0.0, 0.0], point=["8 m", "0 m", "0 m"], terminal=False,
                            name="x8")
    traj = bl.fly(bl.Launch("15 m/s", "20 deg"), None, until=[plane, sphere, bl.Ground()])
    assert "x8" in traj.events.names


def test_missing_table_files_are_data_errors_and_one_line_on_the_cli(capsys, tmp_path):
    with pytest.raises(DataError, match="cannot read the file"):
        bl.Body("57 g", "6.7 cm", drag=str(tmp_path / "none.csv"))
    for name in ("none.csv", "none.xlsx"):
        assert main(["cd-table", str(tmp_path / name)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "cannot read the file" in err
    assert main(["cd-table", str(tmp_path) + ".csv"]) == 2  # a directory, or missing
    assert capsys.readouterr().err.count("\n") == 1


@pytest.mark.parametrize("options, field", [
    (dict(rtol="x"), "rtol"), (dict(rtol=-1.0), "rtol"), (dict(atol=0.0), "atol"),
    (dict(max_steps="10"), "max_steps"), (dict(max_steps=0), "max_steps"),
    (dict(method="euler"), "method"),
])
def test_solver_options_are_checked_by_the_solvers_too(options, field):
    with pytest.raises(InputError, match=field):
        solve.AimProblem(("20 m", "1 m"), "30 m/s", TENNIS, **options)


@pytest.mark.parametrize("target", [5, "20 m", ("20 m",), ("20 m", "1 m", "0 m")])
def test_a_target_that_is_not_a_pair_is_an_input_error(target):
    with pytest.raises(InputError, match="target"):
        solve.angles_through(target=target, speed="30 m/s", body=TENNIS)
    with pytest.raises(InputError, match="target"):
        bl.analytic.angles_through(speed="30 m/s", target=target)


def test_an_exactly_vertical_launch_does_not_drift():
    traj = bl.fly(bl.Launch("20 m/s", "90 deg"), None,
                  until=[bl.CrossesPlane(x="1 m"), bl.Ground()])
    assert traj.ended_by == "ground"
    assert abs(traj.si.y[:, 0]).max() == 0.0


def test_cd_lookups_outside_the_physical_domain_are_refused():
    table = bl.drag.table("rough-sphere")
    for bad in (0.0, -5.0, math.nan):
        with pytest.raises(InputError, match="reynolds"):
            table.cd(reynolds=bad)
    with pytest.raises(InputError, match="mach"):
        bl.drag.table("g1").cd(mach=-1.0)
    assert main(["cd-table", "rough-sphere", "--at", "0"]) == 2


def test_max_height_needs_a_downrange_distance():
    with pytest.raises(InputError, match="x"):
        bl.analytic.max_height_at(speed="30 m/s", x="-5 m")


def test_internal_event_names_are_reserved():
    with pytest.raises(InputError, match="reserved"):
        bl.fly(bl.Launch("10 m/s", "10 deg"), None, until=[bl.Apex(name="_apex"), bl.Ground()])


def test_launch_from_si_checks_the_azimuth():
    with pytest.raises(InputError, match="azimuth"):
        bl.Launch.from_si(10.0, 0.1, azimuth=100.0)


def test_solve_max_range_in_a_vacuum_to_a_higher_landing_is_the_closed_form():
    got = solve.angle_of_max_range(speed="30 m/s", body=None, height="0 m", landing_height="5 m")
    ref = bl.analytic.angle_of_max_range(speed="30 m/s", height="0 m", landing_height="5 m")
    assert got.angle.m_as("rad") == pytest.approx(ref.angle.m_as("rad"), abs=1e-12)
    with pytest.raises(InputError, match="landing_height"):
        solve.angle_of_max_range(speed="30 m/s", body=TENNIS, landing_height="5 m")


def test_a_scenario_whose_stops_never_fire_is_a_scenario_error_at_stop(tmp_path):
    from ballistica import scenario
    from ballistica.errors import ScenarioError

    text = """
name = "too-far"
[launch]
speed = "30 m/s"
angle = "20 deg"
[body]
preset = "tennis-ball"
[solver]
max_steps = 2000
[[stop]]
crosses_plane = { x = "1000 m" }
"""
    sc = scenario.loads(text, source="too-far.toml")
    with pytest.raises(ScenarioError, match=r"too-far.toml: stop: no stop condition fired"):
        sc.run()
    assert main(["run", str((tmp_path / "s.toml"))]) == 2  # (missing file: one line, exit 2)


def test_a_scenario_with_only_t_max_runs_to_it():
    from ballistica import scenario

    sc = scenario.loads('name = "fall"\n[launch]\nspeed = "10 m/s"\nangle = "30 deg"\n'
                        '[solver]\nt_max = "0.5 s"\n')
    result = sc.run()
    assert result.trajectory.ended_by == "t_max"
    assert result.trajectory.si.t[-1] == pytest.approx(0.5, abs=1e-12)
