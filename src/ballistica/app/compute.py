"""What the lab's API computes, on Ballistica's public API only.

Every request that describes a flight carries a scenario document: the JSON form of
a scenario TOML file (:mod:`ballistica.scenario`).  It is written out as TOML and
loaded by :func:`ballistica.scenario.loads`, the same path ``ballistica run`` takes,
so a scenario exported from the page runs to the same numbers on the command line,
and a bad document fails with the loader's key path (``launch.speed``,
``stop[0].ground.height``).

Bounds (see :class:`Limits`): every flight is capped at ``max_steps`` integration
steps (a scenario may ask for fewer, not more), a solve at ``max_evaluations``
flights, a range curve at ``max_curve_points`` angles, a sampled path at
``max_points`` points; and every request that flies more than once checks a wall-
clock budget between flights.  Hitting a bound raises :class:`LimitError`, which
names the limit; the API answers it with a 4xx.

Drag tables in a document can only be packaged ones (by model name) or tables
uploaded to this server (``{ table = "upload-<hash>.csv" }``): a document never
makes the server read any other file.
"""

from __future__ import annotations

import hashlib
import math
import re
import tempfile
import threading
import time
import tomllib
import warnings
import zipfile
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import tomli_w

import ballistica as bl
from ballistica import scenario as scen
from ballistica.io import tables as table_io
from ballistica.io.results import jsonable

__all__ = ["Limits", "LimitError", "DocumentError", "Lab"]

UPLOAD_NAME = re.compile(r"upload-[0-9a-f]{16}\.csv\Z")
_FIELD_PART = re.compile(r"\.?([^.\[\]]+)|\[(\d+)\]")
_CSV_SUFFIXES = (".csv", ".txt")
_XLSX_SUFFIXES = (".xlsx",)
SOLVE_PROBLEMS = ("lowest-angle-over-net", "hit-target", "max-range")


@dataclass(frozen=True)
class Limits:
    """The bounds of one request (see the module docstring)."""

    max_body_bytes: int = 320 * 1024     #: request body (an upload's file and its envelope)
    max_upload_bytes: int = 256 * 1024   #: an uploaded Cd table file
    max_unzipped_bytes: int = 8 * 1024 * 1024  #: an uploaded .xlsx, unpacked
    max_stored_tables: int = 200         #: uploaded tables kept on disk
    max_table_points: int = 5000         #: points in one table / one evaluate call
    max_points: int = 2000               #: points of a sampled path
    max_curve_points: int = 181          #: angles of a range curve
    max_steps: int = 20_000              #: integration steps of one flight
    max_evaluations: int = 200           #: flights of one solve
    max_seconds: float = 10.0            #: wall-clock budget of a multi-flight request


class LimitError(Exception):
    """A request exceeded one of the :class:`Limits`; ``limit`` names it."""

    def __init__(self, limit: str, message: str, status: int = 422):
        self.limit = limit
        self.status = status
        super().__init__(message)


class DocumentError(Exception):
    """A scenario document (or TOML text) is invalid: the loader's key path and problem."""

    status = 422

    def __init__(self, key_path: str, problem: str, line: int | None = None):
        self.key_path = key_path
        self.problem = problem
        self.line = line
        super().__init__(f"{key_path}: {problem}")

    @property
    def loc(self) -> list[str | int]:
        """The key path as a list: ``"stop[0].ground"`` -> ``["stop", 0, "ground"]``."""
        return [int(index) if index else name
                for name, index in _FIELD_PART.findall(self.key_path)]


class NotFoundError(DocumentError):
    """A named resource (a Cd table) does not exist: a 404."""

    status = 404


def _si(q: Any, unit: str) -> float:
    return float(q.m_as(unit))


class _Budget:
    """A wall-clock deadline, checked between flights."""

    def __init__(self, seconds: float):
        self.seconds = seconds
        self.end = time.monotonic() + seconds

    def check(self) -> None:
        if time.monotonic() > self.end:
            raise LimitError("max_seconds", f"compute limit: the request took more than "
                                            f"max_seconds={self.seconds:g} s; ask for fewer "
                                            "points or looser solver settings")


class Lab:
    """The computations of one app instance: its limits and its uploaded-table folder."""

    def __init__(self, tables_dir: Path, limits: Limits = Limits()):
        self.tables_dir = Path(tables_dir).resolve()
        self.tables_dir.mkdir(parents=True, exist_ok=True)
        self.limits = limits
        self._loaded: dict[str, scen.Scenario] = {}
        self._answers: dict[tuple, tuple[scen.Scenario, dict[str, Any]]] = {}
        self._lock = threading.Lock()

    # ------------------------------------------------------------------ documents
    def _checked_document(self, document: Mapping[str, Any]) -> dict[str, Any]:
        """A copy of ``document`` whose drag table (if any) names an uploaded table, made
        absolute in this server's table folder; any other file is refused."""
        if not isinstance(document, Mapping):
            raise DocumentError("scenario", "expected a scenario document (a JSON object "
                                            "with the keys of a scenario TOML file)")
        doc = _plain(document)
        body = doc.get("body")
        drag = body.get("drag") if isinstance(body, dict) else None
        if isinstance(drag, dict) and isinstance(drag.get("table"), str):
            drag["table"] = str(self.upload_path(drag["table"], "body.drag.table"))
        return doc

    def upload_path(self, name: str, key_path: str = "name", missing: type = DocumentError) -> Path:
        """The file of the uploaded table ``name`` (``upload-<hash>.csv``, or that file's
        absolute path in this server's folder); anything else is a DocumentError."""
        given = Path(name)
        inside = given.is_absolute() and given.parent == self.tables_dir
        base = given.name if inside else name
        if not UPLOAD_NAME.match(base):
            raise missing(key_path, f"got {name!r}; allowed: the name of a table "
                                          "uploaded to this server (upload-<16 hex>.csv, see "
                                          "GET /api/tables) or a packaged model name")
        path = self.tables_dir / base
        if not path.is_file():
            raise missing(key_path, f"no uploaded table named {base!r}; upload it "
                                          "first (POST /api/tables)")
        return path

    def toml(self, document: Mapping[str, Any]) -> str:
        """The TOML text of a document, drag-table paths absolute (``ballistica run``
        runs it from any folder on this machine)."""
        doc = self._checked_document(document)
        try:
            text = tomli_w.dumps(doc)
        except (TypeError, ValueError) as exc:
            raise DocumentError("scenario", f"not representable as TOML ({exc})") from None
        self.load_text(text)  # validate: what is exported loads
        return text

    def load(self, document: Mapping[str, Any]) -> scen.Scenario:
        """The scenario of a document (via its TOML text, as ``ballistica run`` loads it)."""
        doc = self._checked_document(document)
        try:
            text = tomli_w.dumps(doc)
        except (TypeError, ValueError) as exc:
            raise DocumentError("scenario", f"not representable as TOML ({exc})") from None
        return self.load_text(text)

    def load_text(self, text: str, source: str = "<request>") -> scen.Scenario:
        """The scenario of TOML text; its drag table must be an uploaded one.  The page
        sends the same document for its flight and its range curve: the last few
        loaded scenarios are kept (a Scenario is immutable)."""
        sc = self._loaded.get(text)
        if sc is None:
            self._check_table_before_loading(text)
            try:
                sc = scen.loads(text, source, base_dir=self.tables_dir)
            except bl.ScenarioError as exc:
                raise DocumentError(exc.key_path, exc.problem, exc.line) from None
            with self._lock:
                self._loaded[text] = sc
                while len(self._loaded) > 32:
                    self._loaded.pop(next(iter(self._loaded)))
        drag = (sc.document.get("body") or {}).get("drag")
        if isinstance(drag, dict):  # a table file: only ours
            self.upload_path(str(drag["table"]), "body.drag.table")
        solver = sc.document.get("solver") or {}
        steps = solver.get("max_steps")
        if isinstance(steps, int) and steps > self.limits.max_steps:
            raise LimitError("max_steps", f"solver.max_steps: got {steps}; allowed: at most "
                                          f"{self.limits.max_steps} on this server (the "
                                          "max_steps limit)")
        return sc

    def _check_table_before_loading(self, text: str) -> None:
        """Refuse a drag table that is not one of ours before the loader opens any file."""
        try:
            raw = tomllib.loads(text)
        except tomllib.TOMLDecodeError:
            return  # the loader reports it, with its line, and reads no file
        body = raw.get("body")
        drag = body.get("drag") if isinstance(body, dict) else None
        if isinstance(drag, dict) and "table" in drag:
            table = drag["table"]
            if not isinstance(table, str):
                return  # the schema refuses it
            given = Path(table)
            self.upload_path(table if given.is_absolute() else str(self.tables_dir / given),
                             "body.drag.table")

    def parse(self, text: str) -> dict[str, Any]:
        """Validate TOML text; the document, with a summary of what it sets up."""
        return self.describe(self.load_text(text))

    def describe(self, sc: scen.Scenario) -> dict[str, Any]:
        """A loaded scenario's document and what it sets up (see :meth:`setup`)."""
        return {"document": jsonable(sc.document), "setup": self.setup(sc)}

    # ---------------------------------------------------------------------- flights
    def _steps(self, sc: scen.Scenario) -> int:
        return min(int(sc.solver.get("max_steps", self.limits.max_steps)), self.limits.max_steps)

    def _fly(self, sc: scen.Scenario, what: str = "the flight"
             ) -> tuple[scen.ScenarioResult, list[str]]:
        """``sc.run()`` with the step cap: the same result (and the warnings it raised,
        such as a Cd table used outside its domain), or a LimitError."""
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", bl.TableDomainWarning)
            try:
                trajectory = sc.fly(max_steps=self._steps(sc))
            except bl.IntegrationLimitError as exc:
                if exc.status == bl.Status.MAX_STEPS:
                    raise LimitError("max_steps", f"compute limit: {what} needed more than "
                                     f"max_steps={self._steps(sc)} integration steps; loosen "
                                     "solver.rtol or add a stop sooner") from None
                stops = ", ".join(e.describe() for e in sc.stops) or "none"
                raise DocumentError("stop", f"no stop condition fired ({stops}): {exc}") from None
        checks = {obj.name: obj.check(trajectory) for obj in sc.scene}
        return scen.ScenarioResult(sc, trajectory, checks), [str(w.message) for w in caught]

    def _points(self, points: int) -> int:
        if isinstance(points, bool) or not isinstance(points, int) or points < 2:
            raise LimitError("max_points", f"points: got {points!r}; allowed: an integer "
                                           f"from 2 to {self.limits.max_points}")
        if points > self.limits.max_points:
            raise LimitError("max_points", f"points: got {points}; allowed: at most "
                                           f"{self.limits.max_points} (the max_points limit "
                                           "of a sampled path)")
        return points

    def _flight(self, flown: tuple[scen.ScenarioResult, list[str]], points: int) -> dict[str, Any]:
        """A flown scenario as JSON: the ``ballistica run --json`` object, the sampled
        path, the Reynolds number and Cd along it, the warnings."""
        result, caught = flown
        traj = result.trajectory
        cols = traj.columns(points)
        sc = result.scenario
        has_drag = sc.body is not None and sc.environment.air is not None \
            and not isinstance(sc.body.drag, bl.NoDrag)
        aero = None
        if has_drag:
            re_, cd = cols["reynolds"], cols["cd"]
            aero = jsonable({"reynolds_min": np.min(re_), "reynolds_max": np.max(re_),
                             "cd_min": np.min(cd), "cd_max": np.max(cd),
                             "mach_max": np.max(cols["mach"])})
            aero.update(reynolds=_floats(re_), cd=_floats(cd))
        spin = None
        if traj.spins:  # launched spinning: the spin rate, S and C_L along the path
            rate = cols["spin_rate_rad_s"] * (60.0 / (2.0 * math.pi))
            s_, cl = cols["spin_factor"], cols["lift_coefficient"]
            spin = jsonable({"rate_launch_rpm": rate[0], "rate_end_rpm": rate[-1],
                             "spin_factor_min": np.min(s_), "spin_factor_max": np.max(s_),
                             "cl_min": np.min(cl), "cl_max": np.max(cl),
                             "lateral_m": float(cols["z_m"][-1])})
            spin.update(rate_rpm=_floats(rate), spin_factor=_floats(s_), cl=_floats(cl))
        return {
            "run": result.to_json(),
            "path": {key: _floats(cols[col]) for key, col in (
                ("t_s", "t_s"), ("x_m", "x_m"), ("y_m", "y_m"), ("z_m", "z_m"),
                ("speed_mps", "speed_mps"))},
            "aero": aero,
            "spin": spin,
            "warnings": caught,
        }

    def simulate(self, document: Mapping[str, Any], points: int = 200,
                 vacuum_twin: bool = False) -> dict[str, Any]:
        """One flight (and optionally the same launch in a vacuum), with a sampled path.
        The answers to the last few distinct requests are kept (a slider moved back and
        forth asks the same again)."""
        n = self._points(points)
        sc = self.load(document)
        key = (id(sc), n, bool(vacuum_twin))
        cached = self._answers.get(key)
        if cached is not None and cached[0] is sc:
            return cached[1]
        out = {"scenario": sc.name, "setup": self.setup(sc), **self._flight(self._fly(sc), n)}
        out["vacuum"] = None
        if vacuum_twin:
            out["vacuum"] = self._flight(self._fly(sc.without_drag(), "the vacuum twin"), n)
        with self._lock:
            self._answers[key] = (sc, out)
            while len(self._answers) > 32:
                self._answers.pop(next(iter(self._answers)))
        return out

    def run(self, document: Mapping[str, Any] | None = None, text: str | None = None,
            vacuum_twin: bool = False) -> dict[str, Any]:
        """What ``ballistica run --json`` prints for the scenario."""
        sc = self.load(document) if text is None else self.load_text(text)
        data = self._fly(sc)[0].to_json()
        if vacuum_twin:
            data["without_drag"] = self._fly(sc.without_drag(), "the vacuum twin")[0].to_json()
        return data

    # ------------------------------------------------------------------------ setup
    def setup(self, sc: scen.Scenario) -> dict[str, Any]:
        """The evaluated launch, body, air and scene of a scenario, SI units."""
        launch = sc.launch.to_si()
        position = [launch.x0, launch.y0, launch.z0]
        body = None
        if sc.body is not None:
            body = {"name": sc.body.name, "mass_kg": _si(sc.body.mass, "kg"),
                    "diameter_m": _si(sc.body.diameter, "m"), "drag": sc.body.drag.describe(),
                    "lift": sc.body.lift.describe(), "spin_drag": sc.body.spin_drag.describe(),
                    "spin_decay": sc.body.spin_decay.describe()}
        spin = launch_spin(sc.launch.spin)
        air = sc.environment.air
        air_si = None if air is None else air.to_si()
        air_out = None if air is None else {
            "density_kg_m3": air_si.density,
            "viscosity_pa_s": air_si.viscosity,
            "speed_of_sound_mps": air_si.speed_of_sound,
            "describe": air.describe()}
        scene = []
        for obj in sc.scene:
            if isinstance(obj, scen.Net):
                scene.append({"kind": "net", "name": obj.name, "x_m": obj.x_m,
                              "height_m": obj.height_m, "width_m": obj.width_m})
            else:
                scene.append({"kind": "target", "name": obj.name,
                              "center_m": list(obj.center_m), "radius_m": obj.radius_m})
        return {"speed_mps": launch.speed, "angle_deg": math.degrees(launch.angle),
                "azimuth_deg": math.degrees(launch.azimuth), "position_m": position,
                "gravity_mps2": sc.environment.to_si().gravity, "body": body,
                "spin": spin, "air": air_out, "scene": scene,
                "stops": [e.describe() for e in sc.stops]}

    # -------------------------------------------------------------------- range curve
    def range_curve(self, document: Mapping[str, Any], count: int = 46,
                    start_deg: float = 0.0, stop_deg: float = 89.0,
                    extra_deg: float | None = None) -> dict[str, Any]:
        """Range to the ground (y = 0) against the launch angle, with the scenario's
        body and air and in a vacuum, at ``count`` evenly spaced angles from
        ``start_deg`` to ``stop_deg`` (plus ``extra_deg``, e.g. the current angle).
        The launch keeps the scenario's speed, position and azimuth."""
        lim = self.limits
        if isinstance(count, bool) or not isinstance(count, int) or not 2 <= count <= lim.max_curve_points:
            raise LimitError("max_curve_points", f"count: got {count!r}; allowed: an integer "
                             f"from 2 to {lim.max_curve_points} (the max_curve_points limit)")
        for name, value in (("start_deg", start_deg), ("stop_deg", stop_deg), ("extra_deg", extra_deg)):
            if value is not None and not (math.isfinite(value) and -90.0 < value < 90.0):
                raise DocumentError(name, f"got {value!r}; allowed: an angle strictly between "
                                          "-90 and 90 deg")
        if not start_deg < stop_deg:
            raise DocumentError("stop_deg", f"got {stop_deg!r}; allowed: an angle above "
                                            f"start_deg = {start_deg!r}")
        try:
            sc = self.load(document)
        except DocumentError as exc:  # the document's own key path, under "scenario"
            exc.root = ["body", "scenario"]  # type: ignore[attr-defined]
            raise
        angles = np.linspace(start_deg, stop_deg, count)
        if extra_deg is not None:
            angles = np.unique(np.append(angles, float(extra_deg)))
        budget = _Budget(lim.max_seconds)
        vacuum = sc.without_drag()
        steps = self._steps(sc)
        curves: dict[str, list[float]] = {"with_drag": [], "vacuum": []}
        launch = sc.launch
        ground = (bl.Ground(),)
        for key, case in (("with_drag", sc), ("vacuum", vacuum)):
            options = {k: v for k, v in case.solver.items() if k != "max_steps"}
            for a in angles:
                budget.check()
                shot = replace(launch, angle=bl.Q_(float(a), "deg"))
                try:
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore", bl.TableDomainWarning)
                        warnings.simplefilter("ignore", bl.drag.ModelRangeWarning)  # (the flight's own says it)
                        traj = bl.fly(shot, body=case.body, environment=case.environment, until=ground,
                                      max_steps=steps, **options)
                except bl.IntegrationLimitError as exc:
                    if exc.status == bl.Status.MAX_STEPS:
                        raise LimitError("max_steps", f"compute limit: the flight at {a:g} deg "
                                         f"needed more than max_steps={steps} steps") from None
                    raise DocumentError("solver", str(exc)) from None
                curves[key].append(float(traj.summary.range.m_as("m")))
        return {"angle_deg": angles.tolist(), "range_m": curves["with_drag"],
                "vacuum_range_m": curves["vacuum"], "landing_height_m": 0.0,
                "speed_mps": launch.to_si().speed}

    # -------------------------------------------------------------------------- solve
    def solve(self, document: Mapping[str, Any], problem: str,
              branch: str = "flat") -> dict[str, Any]:
        """The launch angle the library finds for ``problem``:

        * ``lowest-angle-over-net``: the least angle at which the ball (its centre one
          ball radius above the net's top, so the ball itself passes over) clears the
          scenario's net (:func:`ballistica.solve.lowest_angle_clearing`);
        * ``hit-target``: the angle whose flight passes through the target's centre,
          ``branch`` flat or lofted (:func:`ballistica.solve.angles_through`);
        * ``max-range``: the angle of greatest range to y = 0
          (:func:`ballistica.solve.angle_of_max_range`).

        No solution is an answer too: ``status`` "no_solution" with the library's
        reason and its best reach.
        """
        if problem not in SOLVE_PROBLEMS:
            raise DocumentError("problem", f"got {problem!r}; allowed: one of "
                                           + ", ".join(SOLVE_PROBLEMS))
        if branch not in ("flat", "lofted"):
            raise DocumentError("branch", f"got {branch!r}; allowed: 'flat' or 'lofted'")
        sc = self.load(document)
        launch = sc.launch.to_si()
        if abs(launch.azimuth) > 0.0:
            raise DocumentError("launch.azimuth", f"got {math.degrees(launch.azimuth):g} deg; "
                                "allowed: 0 deg (the solvers aim downrange, along +x)")
        body = sc.body if sc.environment.air is not None else None
        options = {"max_steps": self._steps(sc), "max_evaluations": self.limits.max_evaluations}
        for key in ("method", "rtol", "atol"):
            if key in sc.solver:
                options[key] = sc.solver[key]
        common = {"speed": bl.Q_(launch.speed, "m/s"), "body": body,
                  "environment": sc.environment, "height": bl.Q_(launch.y0, "m")}
        if sc.launch.spin is not None:  # every flight of the search launches with it
            common["spin"] = sc.launch.spin
        out: dict[str, Any] = {"problem": problem, "status": "solved"}
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", bl.TableDomainWarning)
                if problem == "lowest-angle-over-net":
                    net = _first(sc, scen.Net, "a net ([[scene]] net = {...})")
                    radius = 0.0 if sc.body is None else 0.5 * _si(sc.body.diameter, "m")
                    answer = bl.solve.lowest_angle_clearing(
                        obstacle_x=net.x, obstacle_height=net.height,
                        ball_radius=bl.Q_(radius, "m"), **common, **options)
                    got = answer.as_si_dict()
                    out.update(angle_deg=got["angle_deg"],
                               flight_time_s=got["flight_time_s"], ball_radius_m=radius,
                               net_x_m=net.x_m, net_height_m=net.height_m)
                elif problem == "hit-target":
                    target = _first(sc, scen.Target, "a target ([[scene]] target = {...})")
                    cx, cy, _ = target.center_m
                    answer = bl.solve.angles_through(
                        target=(bl.Q_(cx - launch.x0, "m"), bl.Q_(cy, "m")),
                        branch=branch, **common, **options)[0]
                    got = answer.as_si_dict()
                    out.update(angle_deg=got["angle_deg"],
                               flight_time_s=got["flight_time_s"], miss_m=got["miss_m"],
                               miss_error_m=got["miss_error_m"],
                               meets_tolerance=got["meets_tolerance"], branch=branch)
                else:
                    answer = bl.solve.angle_of_max_range(landing_height="0 m", **common,
                                                         **options)
                    out.update(angle_deg=_si(answer.angle, "deg"), range_m=_si(answer.range, "m"),
                               flight_time_s=_si(answer.flight_time, "s"))
        except bl.NoSolutionError as exc:
            return {"problem": problem, "status": "no_solution", "message": str(exc),
                    "best": jsonable(exc.best)}
        except bl.InputError as exc:
            field = f"launch.{exc.field}" if exc.field.startswith("spin") else exc.field
            raise DocumentError(field, f"got {exc.value!r}; allowed: {exc.allowed}") from None
        except bl.IntegrationLimitError as exc:
            raise LimitError("max_steps", f"compute limit: {exc}") from None
        out["angle_rad"] = math.radians(out["angle_deg"])
        return jsonable(out)

    # ------------------------------------------------------------------------ tables
    def tables(self) -> list[dict[str, Any]]:
        """The packaged tables and those uploaded here."""
        out = [self._describe(name, bl.drag.table(name), "packaged")
               for name in bl.drag.table_names()]
        for path in sorted(self.tables_dir.glob("upload-*.csv")):
            if UPLOAD_NAME.match(path.name):
                try:
                    out.append(self._describe(path.name, bl.CdTable.from_file(path), "uploaded"))
                except (bl.DataError, bl.InputError):
                    continue
        return out

    def _describe(self, name: str, model: bl.CdTable, kind: str) -> dict[str, Any]:
        lo, hi = model.domain
        return {"name": name, "kind": kind, "variable": model.variable,
                "points": int(model.x.size), "domain": [float(lo), float(hi)],
                "source": model.source, "x": model.x.tolist(), "cd": model.values.tolist()}

    def table(self, name: str) -> bl.CdTable:
        """A packaged table by name, or an uploaded one; anything else is a DocumentError."""
        if name in bl.drag.table_names():
            return bl.drag.table(name)
        return bl.CdTable.from_file(self.upload_path(name, missing=NotFoundError))

    def describe_table(self, name: str) -> dict[str, Any]:
        kind = "packaged" if name in bl.drag.table_names() else "uploaded"
        return self._describe(name, self.table(name), kind)

    def evaluate_table(self, name: str, x: list[float]) -> dict[str, Any]:
        """Cd at each x (Reynolds or Mach number, as the table is tabulated)."""
        if len(x) > self.limits.max_table_points:
            raise LimitError("max_table_points", f"x: got {len(x)} values; allowed: at most "
                             f"{self.limits.max_table_points} (the max_table_points limit)")
        model = self.table(name)
        values = np.asarray(x, dtype=float)
        if values.size and (not np.all(np.isfinite(values)) or np.any(values <= 0.0)):
            raise DocumentError("x", "allowed: finite numbers > 0 (Reynolds or Mach numbers)")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", bl.TableDomainWarning)
            if model.variable == "mach":
                cd = model.cd(mach=values) if values.size else np.zeros(0)
            else:
                cd = model.cd(reynolds=values) if values.size else np.zeros(0)
        lo, hi = model.domain
        return {"name": name, "variable": model.variable, "x": values.tolist(),
                "cd": np.asarray(cd, dtype=float).tolist(),
                "outside_domain": [bool(v < lo or v > hi) for v in values],
                "extrapolation": model.extrapolation}

    def upload_table(self, filename: str, content: bytes) -> dict[str, Any]:
        """Store an uploaded CSV or XLSX Cd table (the seed's spreadsheet).

        The file is size-limited, an .xlsx is checked as a zip (entry count and unpacked
        size) before openpyxl opens it, and it is read as data only (openpyxl's
        ``data_only``: formulas give their cached values, nothing is evaluated).  The
        table is stored as CSV under a name made from its content's hash."""
        lim = self.limits
        if len(content) > lim.max_upload_bytes:
            raise LimitError("max_upload_bytes", f"file: {len(content)} bytes; allowed: at most "
                             f"{lim.max_upload_bytes} bytes (the max_upload_bytes limit)", 413)
        original = Path(filename or "table.csv").name
        suffix = Path(original).suffix.lower()
        if suffix not in _CSV_SUFFIXES + _XLSX_SUFFIXES:
            raise DocumentError("file", f"got {original!r}; allowed: a .csv, .txt or .xlsx file")
        if suffix in _XLSX_SUFFIXES:
            self._check_zip(content)
        stem = re.sub(r"[^A-Za-z0-9_.-]+", "_", Path(original).stem)[:60] or "table"
        with tempfile.TemporaryDirectory(prefix="ballistica-upload-") as tmp:
            path = Path(tmp) / f"{stem}{suffix}"
            path.write_bytes(content)
            try:
                data = table_io.read_table(path, name=stem)
            except (bl.DataError, bl.InputError) as exc:
                problem = str(exc).replace(str(path), original)
                raise DocumentError("file", problem) from None
            except ImportError as exc:
                raise DocumentError("file", str(exc)) from None
        if data.x.size > lim.max_table_points:
            raise LimitError("max_table_points", f"file: {data.x.size} points; allowed: at most "
                             f"{lim.max_table_points} (the max_table_points limit)", 413)
        source = f"uploaded as {original!r}" + (f"; {data.source}" if data.source else "")
        stored = table_io.TableData(data.variable, data.x, data.cd, stem, source)
        with tempfile.TemporaryDirectory(prefix="ballistica-upload-") as tmp:
            staging = Path(tmp) / "table.csv"
            table_io.write_csv_table(stored, staging)
            text = staging.read_bytes()
        digest = hashlib.sha256(text).hexdigest()[:16]
        target = self.tables_dir / f"upload-{digest}.csv"
        if not target.exists():
            if sum(1 for _ in self.tables_dir.glob("upload-*.csv")) >= lim.max_stored_tables:
                raise LimitError("max_stored_tables", f"{lim.max_stored_tables} uploaded tables "
                                 "are stored already (the max_stored_tables limit); remove "
                                 f"some from {self.tables_dir}", 409)
            target.write_bytes(text)
        return self.describe_table(target.name)

    def _check_zip(self, content: bytes) -> None:
        import io as _io

        try:
            with zipfile.ZipFile(_io.BytesIO(content)) as archive:
                entries = archive.infolist()
        except zipfile.BadZipFile:
            raise DocumentError("file", "not a readable .xlsx workbook (not a zip archive)") from None
        unpacked = sum(e.file_size for e in entries)
        if len(entries) > 200 or unpacked > self.limits.max_unzipped_bytes:
            raise LimitError("max_unzipped_bytes", f"file: the workbook unpacks to {unpacked} "
                             f"bytes in {len(entries)} parts; allowed: at most "
                             f"{self.limits.max_unzipped_bytes} bytes, 200 parts (the "
                             "max_unzipped_bytes limit)", 413)

    # ----------------------------------------------------------------------- presets
    @staticmethod
    def presets() -> list[dict[str, Any]]:
        """The preset bodies: size, drag, lift and the spin each launches with, and the
        scenario-document values of their lift and spin decay (``lift_document``,
        ``spin_decay_document``), so that a page can keep them with another drag model."""
        out = []
        for name in bl.presets.names():
            body = bl.presets.get(name)
            info = bl.presets.PRESETS[name]
            out.append({"name": name, "description": info.description, "source": info.source,
                        "mass_kg": _si(body.mass, "kg"), "diameter_m": _si(body.diameter, "m"),
                        "drag": body.drag.describe(), "lift": body.lift.describe(),
                        "lift_document": lift_document(body.lift),
                        "spin_decay": body.spin_decay.describe(),
                        "spin_decay_document": spin_decay_document(body.spin_decay),
                        "spin_drag": body.spin_drag.describe(),
                        "spin": launch_spin(bl.presets.spin_for(name)),
                        "spin_source": info.spin_source or None})
        return out

    @staticmethod
    def spin_presets() -> list[dict[str, Any]]:
        """The named launch spins (:data:`ballistica.presets.SPIN_PRESETS`)."""
        return [{"name": p.name, "description": p.description, "source": p.source,
                 **launch_spin(p.build())} for p in bl.presets.SPIN_PRESETS.values()]

    @staticmethod
    def builtin_scenarios() -> list[dict[str, Any]]:
        out = []
        for name in scen.builtin_names():
            sc = scen.load(name)
            out.append({"name": name, "description": sc.description,
                        "document": jsonable(sc.document), "toml": scen.dumps(sc)})
        return out


def launch_spin(spin: Any) -> dict[str, Any] | None:
    """A launch spin as JSON: rate (rpm and rad/s) and axis (a name in
    :data:`ballistica.SPIN_AXES` or a unit vector [x, y, z] in the launch frame)."""
    if spin is None:
        return None
    axis = spin.axis
    return {"rate_rpm": spin.rpm, "rate_rad_s": spin.rate,
            "axis": axis if isinstance(axis, str) else [float(c) for c in axis],
            "describe": spin.describe()}


def lift_document(model: Any) -> str | None:
    """The ``body.lift`` value of a scenario document that builds ``model`` (a name:
    "none", "nathan", "stepanek" or a packaged C_L(S) table), or None when no name does."""
    from ballistica import spin as spin_models
    from ballistica.io import tables as io_tables

    if isinstance(model, spin_models.NoLift):
        return "none"
    if isinstance(model, spin_models.NathanLift):
        return "nathan"
    if isinstance(model, spin_models.StepanekLift):
        return "stepanek"
    if isinstance(model, spin_models.LiftTable) and model.name in io_tables.packaged_lift_table_names() \
            and model == spin_models.lift_table(model.name):
        return model.name
    return None


def spin_decay_document(decay: Any) -> dict[str, str] | None:
    """The ``body.spin_decay`` table that builds ``decay`` (None for no decay)."""
    if decay.kind == "exponential":
        return {"time_constant": f"{decay.parameter!r} s"}
    if decay.kind == "torque":
        return {"torque": f"{decay.parameter!r} / m"}  # (the scenario expressions: "/ m")
    return None


def _first(sc: scen.Scenario, kind: type, what: str) -> Any:
    for obj in sc.scene:
        if isinstance(obj, kind):
            return obj
    raise DocumentError("scene", f"this scenario has no {what} to solve for")


def _floats(values: np.ndarray) -> list[float | None]:
    """A float array as a JSON list (non-finite values as null)."""
    if np.all(np.isfinite(values)):
        return values.tolist()
    return [float(v) if math.isfinite(v) else None for v in values.tolist()]


def _plain(value: Any) -> Any:
    """A deep copy of JSON data (dicts, lists, str, numbers, bools); a key whose value
    is null is left out (TOML has no null: an optional key set to null is not set)."""
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items() if v is not None}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value
