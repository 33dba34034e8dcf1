"""Spin through the lab's API: a spinning launch in a scenario document flies, solves,
sweeps and exports exactly as the library does with the same Spin; its spin factor and
lift coefficient along the flight against their closed forms; bad spin input is a 422
with the scenario loader's key path."""

from __future__ import annotations

import math

import pytest

import ballistica as bl
from ballistica import scenario

from . import scenes

NM = 1e-9
RPM = 2.0 * math.pi / 60.0  # rad/s per rpm


def spun(axis: str = "topspin", rpm: float = 2500.0, **kw) -> dict:
    """The serve as the page sends it with a spin: a parameter and a rate about an axis."""
    doc = scenes.serve(**kw)
    doc["parameters"]["spin_rate"] = f"{rpm} rpm"
    doc["launch"]["spin"] = {"rate": "spin_rate", "axis": axis}
    return doc


spun_flight = scenes.spun_flight


@pytest.mark.parametrize("axis", ["topspin", "backspin", "sidespin-right", "sidespin-left"])
def test_simulate_a_spinning_serve_equals_the_library(client, axis):
    r = client.post("/api/simulate", json={"scenario": spun(axis, theta=4.0), "points": 161,
                                           "vacuum_twin": True})
    assert r.status_code == 200, r.text
    data = r.json()
    direct = spun_flight(axis, theta=4.0)
    got = data["run"]["summary"]
    assert got["range_m"] == pytest.approx(direct.summary.range.m_as("m"), abs=NM)
    assert got["end_position_m"][2] == pytest.approx(direct.summary.end_position.m_as("m")[2], abs=NM)
    assert data["spin"]["lateral_m"] == got["end_position_m"][2]
    assert data["setup"]["spin"]["axis"] == axis
    assert data["setup"]["spin"]["rate_rpm"] == pytest.approx(2500.0, rel=1e-15)
    assert data["setup"]["body"]["lift"].startswith("Stepanek")
    # no spin decay on the tennis ball: the rate at the end is the rate at launch
    assert data["spin"]["rate_end_rpm"] == pytest.approx(2500.0, rel=1e-12)
    # at launch: S = r omega / v and Stepanek's C_L = 1/(2.022 + 0.981/S) (no wind)
    s0 = 0.0335 * 2500.0 * RPM / 30.0
    assert data["spin"]["spin_factor"][0] == pytest.approx(s0, rel=1e-12)
    assert data["spin"]["cl"][0] == pytest.approx(1.0 / (2.022 + 0.981 / s0), rel=1e-12)
    assert data["spin"]["spin_factor_max"] == max(data["spin"]["spin_factor"])
    assert data["spin"]["cl_min"] == min(data["spin"]["cl"])
    # the vacuum twin launches with the same spin, but without air there is no lift
    assert data["vacuum"]["spin"]["cl_max"] == 0.0


def test_spin_moves_the_ball_the_way_its_axis_says(client):
    def summary(doc):
        return client.post("/api/simulate", json={"scenario": doc}).json()["run"]["summary"]

    plain = summary(scenes.serve(theta=4.0))
    assert summary(spun("topspin", theta=4.0))["range_m"] < plain["range_m"]   # it dips
    assert summary(spun("backspin", theta=4.0))["range_m"] > plain["range_m"]  # it lifts
    assert summary(spun("sidespin-right", theta=4.0))["end_position_m"][2] > 0.0  # to +z
    assert summary(spun("sidespin-left", theta=4.0))["end_position_m"][2] < 0.0
    assert plain["end_position_m"][2] == 0.0


def test_no_spin_and_spin_none_are_the_same_flight(client):
    doc = scenes.serve(theta=4.0)
    doc["launch"]["spin"] = "none"
    data = client.post("/api/simulate", json={"scenario": doc}).json()
    assert data["setup"]["spin"] is None and data["spin"] is None
    plain = client.post("/api/simulate", json={"scenario": scenes.serve(theta=4.0)}).json()
    assert data["run"]["summary"] == plain["run"]["summary"]


def test_a_preset_launches_with_its_own_spin_as_in_the_library(client):
    doc = scenes.free(v=74.65, theta=10.9, h=0.0)
    doc["body"] = {"preset": "golf-ball"}
    data = client.post("/api/simulate", json={"scenario": doc}).json()
    spin = bl.presets.spin_for("golf-ball")
    assert data["setup"]["spin"] == {"rate_rpm": spin.rpm, "rate_rad_s": spin.rate,
                                     "axis": "backspin", "describe": spin.describe()}
    direct = bl.fly(bl.Launch(speed="74.65 m/s", angle="10.9 deg", spin=spin),
                    body=bl.presets.get("golf-ball"), environment=bl.Environment(gravity=scenes.G),
                    until=[bl.Ground()])
    assert data["run"]["summary"]["range_m"] == pytest.approx(direct.summary.range.m_as("m"), abs=NM)
    assert data["spin"]["rate_end_rpm"] < spin.rpm  # the golf ball's spin decays


def test_solve_with_spin_flies_every_search_with_it(client):
    r = client.post("/api/solve", json={"scenario": spun("topspin"), "problem": "lowest-angle-over-net"})
    assert r.status_code == 200, r.text
    got = r.json()["angle_deg"]
    direct = bl.solve.lowest_angle_clearing(
        obstacle_x="12.25 m", obstacle_height="0.91 m", speed="30 m/s",
        body=bl.presets.get("tennis-ball"), environment=bl.Environment(gravity=scenes.G),
        height="2.5 m", ball_radius="0.0335 m", spin=bl.Spin("2500 rpm", "topspin"))
    assert got == pytest.approx(direct.angle.m_as("deg"), abs=1e-9)
    plain = client.post("/api/solve", json={"scenario": scenes.serve(),
                                            "problem": "lowest-angle-over-net"}).json()["angle_deg"]
    assert got > plain + 0.1  # topspin pulls the ball down: it must start higher
    # flown at the answer, the spinning ball passes one radius above the net
    flown = client.post("/api/simulate", json={"scenario": spun("topspin", theta=got)}).json()
    assert flown["run"]["checks"]["net"]["margin_m"] == pytest.approx(0.0335, abs=1e-5)
    best = client.post("/api/solve", json={"scenario": spun("backspin", rpm=1500.0),
                                           "problem": "max-range"}).json()
    far = bl.solve.angle_of_max_range(speed="30 m/s", body=bl.presets.get("tennis-ball"),
                                      environment=bl.Environment(gravity=scenes.G), height="2.5 m",
                                      spin=bl.Spin("1500 rpm", "backspin"))
    assert best["angle_deg"] == pytest.approx(far.angle.m_as("deg"), abs=1e-6)


def test_solve_refuses_a_gyro_spin_with_its_key_path(client):
    r = client.post("/api/solve", json={"scenario": spun("gyro"), "problem": "max-range"})
    assert r.status_code == 422, r.text
    detail = r.json()["detail"][0]
    assert detail["key_path"] == "launch.spin.axis"
    assert detail["loc"] == ["body", "scenario", "launch", "spin", "axis"]
    assert "gyro" in detail["msg"]


def test_range_curve_with_spin_is_the_librarys(client):
    r = client.post("/api/range-curve", json={"scenario": spun("backspin"), "count": 7,
                                              "start_deg": 0, "stop_deg": 30})
    assert r.status_code == 200, r.text
    c = r.json()
    for angle, got in zip(c["angle_deg"], c["range_m"]):
        direct = bl.fly(bl.Launch(speed="30 m/s", angle=f"{angle} deg", height="2.5 m",
                                  spin=bl.Spin("2500 rpm", "backspin")),
                        body=bl.presets.get("tennis-ball"), environment=bl.Environment(gravity=scenes.G),
                        until=[bl.Ground()])
        assert got == pytest.approx(direct.summary.range.m_as("m"), abs=NM), angle


def test_export_with_spin_runs_to_the_same_numbers(client):
    doc = spun("sidespin-left", rpm=1800.0, theta=3.0)
    text = client.post("/api/scenarios/toml", json={"scenario": doc}).json()["toml"]
    assert 'spin_rate = "1800.0 rpm"' in text and 'axis = "sidespin-left"' in text
    simulated = client.post("/api/simulate", json={"scenario": doc}).json()["run"]
    assert scenario.loads(text).run().to_json()["summary"] == simulated["summary"]


def test_presets_carry_their_spin_lift_and_decay(client):
    data = {p["name"]: p for p in client.get("/api/presets").json()}
    golf = data["golf-ball"]
    assert golf["spin"]["rate_rpm"] == bl.presets.spin_for("golf-ball").rpm
    assert golf["spin"]["axis"] == "backspin" and golf["spin_source"]
    assert data["tennis-ball"]["spin"] is None and data["tennis-ball"]["lift_document"] == "stepanek"
    assert data["baseball"]["lift_document"] == "nathan"
    assert data["pumpkin"]["lift_document"] == "none"
    # the documents build the preset's own lift model and spin decay
    for name, p in data.items():
        own = bl.presets.get(name)
        doc = scenes.free()
        doc["body"] = {"mass": f"{p['mass_kg']!r} kg", "diameter": f"{p['diameter_m']!r} m",
                       "drag": 0.5, "lift": p["lift_document"]}
        if p["spin_decay_document"]:
            doc["body"]["spin_decay"] = p["spin_decay_document"]
        body = scenario.loads(__import__("tomli_w").dumps(doc)).body
        assert body.lift == own.lift and body.spin_decay == own.spin_decay, name


def test_spin_presets(client):
    data = client.get("/api/spin-presets").json()
    assert [p["name"] for p in data] == list(bl.presets.spin_preset_names())
    for p in data:
        spin = bl.presets.spin_preset(p["name"])
        assert (p["rate_rpm"], p["axis"]) == (spin.rpm, spin.axis)


@pytest.mark.parametrize("spin, loc, words", [
    ({"rate": "2500 m/s", "axis": "topspin"}, ["launch", "spin", "rate"], "angular speed"),
    ({"rate": "2500 rpm", "axis": "sideways"}, ["launch", "spin", "axis"], "backspin, topspin"),
    ({"rate": "-5 rpm"}, ["launch", "spin", "rate"], ">= 0"),
    ({"rate": "2500 rpm", "axis": [0, 0, 0]}, ["launch", "spin", "axis"], "non-zero"),
    ({"rate": "2500 rpm", "axis": [1, 2]}, ["launch", "spin", "axis"], "3 numbers"),
    ({"rat": "2500 rpm"}, ["launch", "spin", "rat"], "did you mean 'rate'"),
    ({"axis": "topspin"}, ["launch", "spin", "rate"], "missing"),
    (2500, ["launch", "spin"], "expected a spin rate"),
    ("fast", ["launch", "spin"], "not a parameter nor a unit"),
    ("2500", ["launch", "spin"], ""),
])
@pytest.mark.parametrize("path", ["/api/simulate", "/api/solve", "/api/range-curve",
                                  "/api/scenarios/toml"])
def test_bad_spin_is_422_with_the_loaders_key_path(client, spin, loc, words, path):
    doc = scenes.serve()
    doc["launch"]["spin"] = spin
    body = {"scenario": doc, **({"problem": "max-range"} if path == "/api/solve" else {})}
    r = client.post(path, json=body)
    assert r.status_code == 422, r.text
    detail = r.json()["detail"][0]
    assert detail["loc"][:2] == ["body", "scenario"] and detail["loc"][2:2 + len(loc)] == loc
    with pytest.raises(bl.ScenarioError) as loader:  # the loader itself says the same
        scenario.loads(__import__("tomli_w").dumps(doc))
    assert loader.value.key_path == detail["key_path"]
    assert loader.value.problem == detail["msg"]
    assert words in detail["msg"]
