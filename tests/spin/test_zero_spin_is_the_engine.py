"""Zero spin and no Earth rotation reproduce the engine as it was before spin, bit for bit:
every sample time and state, the events and the step count (fingerprints in
tests/oracles/engine_before_spin.json, recorded by tests/spin/engine_cases.py)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from .engine_cases import ORACLE, cases, fingerprint

RECORDED = json.loads(ORACLE.read_text())


#: flights with a drag table: since steps end on the table's knots (core.knots) they are
#: no longer the recorded engine's steps, which crossed knots with an error of up to
#: about 1e3 rtol; they must agree with it to that error
TABLE_CASES = {"rough_sphere_isa_wind": 1e-9, "bullet_g1": 1e-8}


@pytest.mark.parametrize("name", sorted(set(RECORDED) - set(TABLE_CASES)))
def test_flight_without_spin_is_bit_for_bit_the_recorded_engine(name):
    assert fingerprint(cases()[name]()) == RECORDED[name]


@pytest.mark.parametrize("name", sorted(TABLE_CASES))
def test_table_flight_without_spin_agrees_with_the_recorded_engine(name):
    """The end state agrees with the recorded engine's to its error (relative), and the
    step count differs: the steps end on the knots now."""
    now = fingerprint(cases()[name]())
    recorded = RECORDED[name]
    end_now = np.array([float.fromhex(v) for v in now["y_last"]])
    end_then = np.array([float.fromhex(v) for v in recorded["y_last"]])
    scale = np.max(np.abs(end_then))
    assert np.max(np.abs(end_now - end_then)) <= TABLE_CASES[name] * scale
    assert now["sha256"] != recorded["sha256"]


def test_lift_models_with_zero_spin_and_zero_rotation_change_nothing():
    """A body with a lift model, spin drag and spin decay, launched with zero spin, in an
    environment whose Earth rotation has rate 0, flies the recorded drag-only path."""
    import ballistica as bl

    serve = bl.Launch(speed="30 m/s", angle="0 deg", height="2.5 m", spin=bl.Spin("0 rpm"))
    still = bl.EarthRotation("45 deg", "90 deg", rate="0 rad/s")
    for lift, spin_drag, decay in (("stepanek", None, None), ("nathan", bl.SpinDrag("per-krpm", 0.03),
                                   bl.SpinDecay.exponential("5 s")),
                                   ("golf-ball", bl.SpinDrag("per-s", 0.18),
                                    bl.SpinDecay.torque("8.948e-4 1/m"))):
        ball = bl.Body("57 g", "6.7 cm", 0.507, lift=lift, spin_drag=spin_drag, spin_decay=decay)
        traj = bl.fly(serve, ball, bl.Environment(earth_rotation=still),
                      until=[bl.CrossesPlane(x="12.25 m"), bl.Ground()])
        assert fingerprint(traj) == RECORDED["tennis_dop853"]
