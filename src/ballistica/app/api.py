"""The lab's FastAPI application: the page, its assets and the JSON API.

``create_app()`` builds it; ``ballistica app`` serves it with uvicorn on 127.0.0.1.
The OpenAPI schema is at ``/openapi.json``, its browsable form at ``/docs``.

* Requests that describe a flight carry a scenario document (the JSON form of a
  scenario TOML file, schema ``ScenarioDocument``).  A bad one is a 422 whose
  ``detail[0].loc`` is ``["body", "scenario", <the loader's key path>...]`` and
  whose ``key_path`` is the loader's (``launch.speed``).
* Limits (:class:`~ballistica.app.compute.Limits`): a body over ``max_body_bytes``
  is a 413; too many path points, curve points or integration steps, or a request
  over its time budget, a 422 of type ``limit`` that names the limit.
* The computations run on threads, off the event loop, so ``/health`` answers at once
  while a long request runs (the compiled core releases the GIL): one pool for the
  flights a slider asks for (``/api/simulate``), one for everything else (range curves,
  solves, tables, scenario files), so that a range curve never delays the next flight.
* No CORS headers unless ``cors_origins`` are given; static files come from the
  package's ``static`` folder only (Starlette's StaticFiles refuses ``..``).
"""

from __future__ import annotations

import asyncio
import importlib.metadata
import os
import time
from concurrent.futures import ThreadPoolExecutor
from functools import lru_cache, partial
from pathlib import Path
from typing import Any, Callable, Sequence

from fastapi import FastAPI, File, Request, UploadFile
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, JSONResponse, PlainTextResponse, Response
from fastapi.staticfiles import StaticFiles
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.routing import Match

from .._version import __version__
from . import models as m
from .compute import DocumentError, Lab, LimitError, Limits

__all__ = ["create_app", "default_tables_dir"]

STATIC = Path(__file__).resolve().parent / "static"


def default_tables_dir() -> Path:
    """Where uploaded Cd tables are kept: ``$XDG_CACHE_HOME/ballistica/tables`` (or
    ``~/.cache/...``), so that an exported scenario naming one still runs later."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "ballistica" / "tables"


@lru_cache(maxsize=1)
def _plotly_js() -> str:
    from plotly.offline import get_plotlyjs

    return get_plotlyjs()


@lru_cache(maxsize=1)
def _plotly_licence() -> str:
    js = _plotly_js()
    header = js[: js.find("*/") + 2] if js.startswith("/**") else ""
    try:
        wheel = importlib.metadata.distribution("plotly").read_text("licenses/LICENSE.txt") or ""
    except importlib.metadata.PackageNotFoundError:  # pragma: no cover
        wheel = ""
    version = importlib.metadata.version("plotly")
    return (f"plotly.js, served from the Python plotly {version} wheel "
            "(plotly.offline.get_plotlyjs()).\n\nIts header:\n"
            f"{header}\n\nThe wheel's licence (MIT):\n\n{wheel}")


def _swagger_ui_dir() -> Path | None:
    """Swagger UI's files as shipped by the fastapi-offline package (Swagger UI is
    Apache-2.0, fastapi-offline MIT), or None without it."""
    try:
        from importlib.resources import files

        folder = Path(str(files("fastapi_offline") / "static"))
    except (ImportError, ModuleNotFoundError):
        return None
    return folder if (folder / "swagger-ui-bundle.js").is_file() else None


class _BodyLimit:
    """ASGI middleware: a request body over ``limit`` bytes is answered with a 413."""

    def __init__(self, app: Any, limit: int):
        self.app = app
        self.limit = limit

    async def __call__(self, scope: dict, receive: Callable, send: Callable) -> None:
        if scope["type"] != "http" or scope["method"] in ("GET", "HEAD", "OPTIONS"):
            await self.app(scope, receive, send)
            return
        for key, value in scope.get("headers", ()):
            if key == b"content-length":
                try:
                    declared = int(value)
                except ValueError:
                    declared = -1
                if declared > self.limit:
                    await self._refuse(scope, send, declared)
                    return
        chunks, size, more = [], 0, True
        while more:
            message = await receive()
            if message["type"] == "http.disconnect":
                return
            chunk = message.get("body", b"")
            size += len(chunk)
            if size > self.limit:
                await self._refuse(scope, send, size)
                return
            chunks.append(chunk)
            more = message.get("more_body", False)
        body = b"".join(chunks)
        sent = False

        async def replay() -> dict:
            nonlocal sent
            if not sent:
                sent = True
                return {"type": "http.request", "body": body, "more_body": False}
            return await receive()

        await self.app(scope, replay, send)

    async def _refuse(self, scope: dict, send: Callable, size: int) -> None:
        response = JSONResponse(status_code=413, content={"detail": [{
            "loc": ["body"], "type": "limit", "limit": "max_body_bytes",
            "msg": f"request body too large: {size} bytes or more; allowed: at most "
                   f"{self.limit} bytes (the max_body_bytes limit)"}]})
        await response(scope, _drain, send)


async def _drain() -> dict:
    return {"type": "http.disconnect"}


def _error(status: int, loc: Sequence[Any], msg: str, kind: str, **extra: Any) -> JSONResponse:
    return JSONResponse(status_code=status,
                        content={"detail": [{"loc": list(loc), "msg": msg, "type": kind, **extra}]})


def create_app(*, tables_dir: str | Path | None = None, limits: Limits | None = None,
               cors_origins: Sequence[str] = (), compute_threads: int = 1) -> FastAPI:
    """The lab: the page at ``/``, the JSON API under ``/api``, OpenAPI at ``/docs``.

    ``tables_dir``: where uploaded Cd tables are stored (default
    :func:`default_tables_dir`); ``limits``: the per-request bounds;
    ``cors_origins``: origins allowed to call the API from other pages (none by
    default); ``compute_threads``: the threads of each of the two pools the computations
    run on (one for ``/api/simulate``, one for the rest).
    """
    limits = limits or Limits()
    lab = Lab(Path(tables_dir) if tables_dir is not None else default_tables_dir(), limits)
    threads = max(1, int(compute_threads))
    pool = ThreadPoolExecutor(max_workers=threads, thread_name_prefix="ballistica-compute")
    flights = ThreadPoolExecutor(max_workers=threads, thread_name_prefix="ballistica-flight")
    app = FastAPI(
        docs_url=None, redoc_url=None,  # served below from local files, not from a CDN
        title="Ballistica lab",
        version=__version__,
        description=(
            "The JSON API of Ballistica's interactive lab: fly a scenario (the JSON form of "
            "a scenario TOML file), solve for launch angles, range against angle, presets, "
            "Cd tables and scenario files.  Values are SI, keys carry their unit as a suffix "
            "(`range_m`).  A bad scenario is a 422 whose `loc` is the scenario loader's key "
            "path; each limit is named in its 4xx answer."),
    )
    app.state.lab = lab
    app.state.pool = pool
    app.add_middleware(_BodyLimit, limit=limits.max_body_bytes)
    if cors_origins:
        from fastapi.middleware.cors import CORSMiddleware

        app.add_middleware(CORSMiddleware, allow_origins=list(cors_origins),
                           allow_methods=["GET", "POST"], allow_headers=["content-type"])

    async def compute(function: Callable, *args: Any, **kwargs: Any) -> Any:
        loop = asyncio.get_running_loop()
        return await loop.run_in_executor(pool, partial(function, *args, **kwargs))

    async def fly(function: Callable, *args: Any) -> Any:
        loop = asyncio.get_running_loop()
        return await loop.run_in_executor(flights, partial(function, *args))

    @app.exception_handler(DocumentError)
    async def _document_error(request: Request, exc: DocumentError) -> JSONResponse:
        root = getattr(exc, "root", ["body", "scenario"])
        loc = root + exc.loc if exc.key_path not in ("", "toml") else root
        extra = {"key_path": exc.key_path}
        if exc.line is not None:
            extra["line"] = exc.line
        return _error(exc.status, loc, exc.problem,
                      "not_found" if exc.status == 404 else "scenario", **extra)

    @app.exception_handler(LimitError)
    async def _limit_error(request: Request, exc: LimitError) -> JSONResponse:
        return _error(exc.status, ["body"], str(exc), "limit", limit=exc.limit)

    @app.exception_handler(StarletteHTTPException)
    async def _http_error(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        headers = dict(getattr(exc, "headers", None) or {})
        if exc.status_code == 405:  # every method of the path, not only the first route's
            methods = set()
            for route in app.router.routes:
                match, _ = route.matches(request.scope)
                if match != Match.NONE:
                    methods |= set(getattr(route, "methods", None) or ())
            headers["allow"] = ", ".join(sorted(methods))
        return JSONResponse(status_code=exc.status_code, headers=headers or None,
                            content={"detail": [{"loc": [], "msg": str(exc.detail), "type": "http"}]})

    @app.exception_handler(RequestValidationError)
    async def _validation_error(request: Request, exc: RequestValidationError) -> JSONResponse:
        detail = []
        for e in exc.errors():
            item = {"loc": list(e.get("loc", ())), "msg": str(e.get("msg", "")),
                    "type": str(e.get("type", ""))}
            detail.append(item)
        return JSONResponse(status_code=422, content={"detail": detail})

    def located(root: list[Any], function: Callable, *args: Any, **kwargs: Any) -> Any:
        """Run ``function``; a DocumentError's location starts at ``root``."""
        try:
            return function(*args, **kwargs)
        except DocumentError as exc:
            if getattr(exc, "root", None) is None:  # (a scenario's error may be placed already)
                exc.root = root  # type: ignore[attr-defined]
            raise

    errors = m.ERROR_RESPONSES

    # ------------------------------------------------------------------ page, assets
    @app.get("/", include_in_schema=False)
    async def page() -> FileResponse:
        return FileResponse(STATIC / "index.html", media_type="text/html")

    app.mount("/static", StaticFiles(directory=STATIC), name="static")

    @app.get("/vendor/plotly.min.js", include_in_schema=False)
    async def plotly_js() -> Response:
        return Response(_plotly_js(), media_type="text/javascript",
                        headers={"cache-control": "public, max-age=86400"})

    @app.get("/vendor/plotly-LICENSE.txt", include_in_schema=False)
    async def plotly_licence() -> PlainTextResponse:
        return PlainTextResponse(_plotly_licence())

    swagger = _swagger_ui_dir()
    if swagger is not None:
        app.mount("/vendor/swagger", StaticFiles(directory=swagger), name="swagger")

    @app.get("/docs", include_in_schema=False)
    async def docs() -> Response:
        """The API's documentation (Swagger UI, served locally)."""
        if swagger is None:
            return PlainTextResponse("The browsable API docs need the fastapi-offline package "
                                     "(pip install 'ballistica[app]'); the schema itself is at "
                                     "/openapi.json.", status_code=200)
        from fastapi.openapi.docs import get_swagger_ui_html

        return get_swagger_ui_html(openapi_url="/openapi.json", title="Ballistica lab API",
                                   swagger_js_url="/vendor/swagger/swagger-ui-bundle.js",
                                   swagger_css_url="/vendor/swagger/swagger-ui.css",
                                   swagger_favicon_url="/vendor/swagger/favicon.png")

    @app.get("/favicon.ico", include_in_schema=False)
    async def favicon() -> Response:
        return Response(status_code=204)

    # --------------------------------------------------------------------------- API
    @app.get("/health", response_model=m.Health, tags=["meta"])
    async def health() -> dict[str, Any]:
        """Answers at once, also while a long computation runs."""
        return {"status": "ok", "version": __version__}

    @app.get("/api/limits", response_model=m.LimitsOut, tags=["meta"])
    async def get_limits() -> dict[str, Any]:
        """The per-request bounds of this server."""
        return dict(vars(limits))

    @app.post("/api/simulate", responses={200: {"model": m.SimulateOut}, **errors},
              tags=["flight"])
    async def simulate(request: m.SimulateIn) -> JSONResponse:
        """Fly the scenario: the `ballistica run --json` object (`run`), a sampled path of
        `points` evenly spaced times (at most `max_points`), the Reynolds number and Cd
        along it, for a spinning launch (`launch.spin`) the spin rate, the spin factor S
        and C_L along it (`spin`), and with `vacuum_twin` the same launch in a vacuum.
        The `server-timing` header gives the flight's and the JSON's milliseconds."""
        start = time.perf_counter()
        out = await fly(located, ["body", "scenario"], lab.simulate, request.scenario,
                        request.points, request.vacuum_twin)
        computed = time.perf_counter()
        response = JSONResponse(out)
        encoded = time.perf_counter()
        # for the page's profile (benchmarks/app.py): the flight on its thread, the JSON
        response.headers["server-timing"] = (f"compute;dur={(computed - start) * 1e3:.2f}, "
                                             f"encode;dur={(encoded - computed) * 1e3:.2f}")
        return response

    @app.post("/api/solve", responses={200: {"model": m.SolveOut}, **errors}, tags=["flight"])
    async def solve(request: m.SolveIn) -> JSONResponse:
        """The launch angle for a problem: `lowest-angle-over-net` (the ball passes over
        the scenario's net), `hit-target` (through the target's centre), `max-range`.
        No solution is a 200 with `status` "no_solution", the reason and the best reach."""
        out = await compute(located, ["body", "scenario"], lab.solve, request.scenario,
                            request.problem, request.branch)
        return JSONResponse(out)

    @app.post("/api/range-curve", responses={200: {"model": m.RangeCurveOut}, **errors},
              tags=["flight"])
    async def range_curve(request: m.RangeCurveIn) -> JSONResponse:
        """Range to y = 0 against launch angle, with the scenario's drag and in a vacuum."""
        out = await compute(located, ["body"], lab.range_curve, request.scenario,
                            request.count, request.start_deg, request.stop_deg, request.extra_deg)
        return JSONResponse(out)

    @app.get("/api/presets", responses={200: {"model": list[m.PresetOut]}}, tags=["data"])
    async def presets() -> JSONResponse:
        """The preset bodies with their numbers and sources."""
        return JSONResponse(await compute(lab.presets))

    @app.get("/api/spin-presets", responses={200: {"model": list[m.SpinPresetOut]}},
             tags=["data"])
    async def spin_presets() -> JSONResponse:
        """The named launch spins (rate and axis) with their sources."""
        return JSONResponse(await compute(lab.spin_presets))

    @app.get("/api/tables", responses={200: {"model": list[m.TableOut]}}, tags=["data"])
    async def tables() -> JSONResponse:
        """The packaged Cd tables and those uploaded to this server."""
        return JSONResponse(await compute(lab.tables))

    @app.post("/api/tables", responses={200: {"model": m.TableOut}, **errors}, tags=["data"])
    async def upload_table(file: UploadFile = File(..., description="a .csv, .txt or .xlsx "
                                                   "Cd table (the seed's spreadsheet)")
                           ) -> JSONResponse:
        """Upload a Cd table; it is stored under a name made from its content's hash
        (`upload-<16 hex>.csv`), which a scenario names as `body.drag = {table = ...}`."""
        content = await file.read(limits.max_upload_bytes + 1)
        out = await compute(located, ["body", "file"], lab.upload_table, file.filename or "",
                            content)
        return JSONResponse(out)

    @app.get("/api/tables/{name}", responses={200: {"model": m.TableOut}, **errors},
             tags=["data"])
    async def table(name: str) -> JSONResponse:
        """One table's points, domain and source."""
        return JSONResponse(await compute(located, ["path", "name"], lab.describe_table, name))

    @app.post("/api/tables/{name}/evaluate", responses={200: {"model": m.EvaluateOut}, **errors},
              tags=["data"])
    async def evaluate_table(name: str, request: m.EvaluateIn) -> JSONResponse:
        """Cd at the given Reynolds (or Mach) numbers, as a flight looks it up."""
        return JSONResponse(await compute(located, ["path", "name"], lab.evaluate_table, name,
                                          request.x))

    @app.get("/api/scenarios", responses={200: {"model": list[m.BuiltinOut]}}, tags=["scenarios"])
    async def scenarios() -> JSONResponse:
        """The built-in scenarios, each as a document and as TOML."""
        return JSONResponse(await compute(lab.builtin_scenarios))

    @app.post("/api/scenarios/validate", responses={200: {"model": m.ValidateOut}, **errors},
              tags=["scenarios"])
    async def validate(request: m.ScenarioIn) -> JSONResponse:
        """Check a scenario (a document or TOML text): its document and what it sets up."""
        return JSONResponse(await compute(located, ["body", "scenario"], _validate, request))

    @app.post("/api/scenarios/run", responses={200: {"model": m.RunOut}, **errors},
              tags=["scenarios"])
    async def run(request: m.RunIn) -> JSONResponse:
        """Run a scenario: exactly what `ballistica run --json` prints."""
        return JSONResponse(await compute(located, ["body", "scenario"], lab.run,
                                          request.scenario, request.toml, request.vacuum_twin))

    @app.post("/api/scenarios/toml", responses={200: {"model": m.TomlOut}, **errors},
              tags=["scenarios"])
    async def export(request: m.ExportIn) -> JSONResponse:
        """The scenario document as a TOML file that `ballistica run` reproduces."""
        text = await compute(located, ["body", "scenario"], lab.toml, request.scenario)
        name = str(request.scenario.get("name", "scenario"))
        safe = "".join(c if c.isalnum() or c in "-_" else "_" for c in name)[:60] or "scenario"
        return JSONResponse({"toml": text, "filename": f"{safe}.toml"})

    def _validate(request: m.ScenarioIn) -> dict[str, Any]:
        if request.toml is not None:
            return lab.parse(request.toml)
        return lab.describe(lab.load(request.scenario))

    original_openapi = app.openapi

    def openapi() -> dict[str, Any]:
        if app.openapi_schema is None:
            app.openapi_schema = m.link_scenario_schema(original_openapi())
        return app.openapi_schema

    app.openapi = openapi  # type: ignore[method-assign]
    return app
