"""The `uavwpt` command line."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

from .outputs.unfit import UnfitPlan
from .schema.errors import InvalidInput
from .schema.request import parse_layout
from .solvers.planners import PLANNERS, NoPlanner, needs
from .units import j_to_wh

if TYPE_CHECKING:  # onnxruntime loads when a runtime is made
    from .solvers.slm.runtime import SlmRuntime

    # what add_subparsers() returns: each _add_* below adds its commands to it
    Subparsers = argparse._SubParsersAction[argparse.ArgumentParser]


class _Progress:
    """Progress lines on stderr, at most a few per second."""

    def __init__(self) -> None:
        self.last = 0.0

    def __call__(self, stage: str, info: dict) -> None:
        now = time.monotonic()
        if stage == "route" and now - self.last < 0.25:
            return
        self.last = now
        print(
            f"[{stage}] " + " ".join(f"{k}={v}" for k, v in info.items()),
            file=sys.stderr,
            flush=True,
        )


def _summary_table(plan) -> str:
    s = plan.summary
    rows = [("uav", "type", "depot", "hovers", "length m", "data MB", "energy Wh", "battery")]
    for r in plan.routes:
        rows.append(
            (
                str(r.uav),
                r.uav_type,
                str(r.depot),
                str(len(r.hover_point_ids)),
                f"{r.length_m:.1f}",
                f"{r.data_mb:.2f}",
                f"{j_to_wh(r.energy_j.total):.3f}",
                f"{r.battery_used:.1%}",
            )
        )
    rows.append(
        (
            "all",
            "",
            "",
            str(s.hover_point_count),
            f"{s.total_length_m:.1f}",
            f"{sum(r.data_mb for r in plan.routes):.2f}",
            f"{s.total_energy_wh:.3f}",
            "",
        )
    )
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(c.rjust(w) for c, w in zip(row, widths, strict=True)) for row in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    lines.append(
        f"solver {s.solver.method}  feasible {s.feasible}  unassigned "
        f"{len(plan.unassigned)}  violations {len(s.violations)}  "
        f"time {s.timings_ms.get('total', 0):.0f} ms"
    )
    return "\n".join(lines + _schedule_lines(plan))


def _schedule_lines(plan) -> list[str]:
    """Each airframe's sorties, when some airframe flies more than one."""
    if not any(len(a.sorties) > 1 for a in plan.schedule or []):
        return []
    s = plan.summary
    out = [
        f"makespan {s.makespan_s:.0f} s (lower bound {s.makespan_bound_s:.0f} s), "
        f"packs used {s.packs_used}"
    ]
    for a in plan.schedule:
        out.append(
            f"  {a.airframe}: "
            + ", ".join(f"uav {x.uav} {x.start_s:.0f}-{x.end_s:.0f} s" for x in a.sorties)
        )
    return out


def cmd_generate(args: argparse.Namespace) -> int:
    from .solvers.generate import generate_layout

    req = generate_layout(
        args.iotds, args.centers, args.seed, side_m=args.side, spread_m=args.spread
    )
    body = req.model_dump(include={"depot", "iotds"}, exclude_none=True)  # x, y: no lat/lon
    if args.hover_points:
        body["hover_points"] = {"count": args.hover_points}
    text = json.dumps(body, indent=1)
    if args.output in (None, "-"):
        print(text)
    else:
        Path(args.output).write_text(text)
        print(f"wrote {args.output}: {args.iotds} IoTDs", file=sys.stderr)
    return 0


def _say(line: str) -> None:
    print(line, file=sys.stderr, flush=True)


def cmd_warm_up(args: argparse.Namespace) -> int:
    from .solvers.warmup import warm_up

    done = warm_up(say=None if args.quiet else _say)
    what = (
        f"compiled {len(done.compiled)} kernels"
        if done.cold
        else "every kernel loaded from the cache"
    )
    print(f"planning kernels ready in {done.seconds:.1f} s: {what}")
    return 0


def cmd_plan(args: argparse.Namespace) -> int:
    from .solvers.pipeline import plan as plan_prepared
    from .solvers.prepare import prepare
    from .solvers.warmup import warm_up

    raw = sys.stdin.read() if args.layout == "-" else Path(args.layout).read_text()
    if args.previous or args.state:  # a re-plan: the plan being flown, where its UAVs are
        raw = _with_replan(raw, args.previous, args.state)
    try:
        req = parse_layout(raw)
        layout = prepare(req)  # bad input is said before any compile
        warm_up(say=None if args.quiet else _say)  # before the plan's clock starts
        method = args.method or req.method
        plan = plan_prepared(
            layout,
            method=method,
            time_limit_s=args.time_limit,
            progress=_Progress() if not args.quiet else None,
            slm=_slm(args.models_dir) if needs(method) == "slm" else None,
        )
    except (InvalidInput, NoPlanner) as exc:  # NoPlanner: --method, or no SLM model
        print("invalid layout:", file=sys.stderr)
        for e in exc.errors:
            print(f"  {e.loc}: {e.msg}", file=sys.stderr)
        return 2
    if args.format == "geojson":
        from .outputs.geojson import plan_feature_collection

        try:
            text = plan_feature_collection(plan).model_dump_json(indent=1)
        except UnfitPlan as exc:  # NotGeographic: a layout in metres without origin
            print(f"uavwpt plan: no GeoJSON: {exc}", file=sys.stderr)
            return 2
    else:
        text = plan.model_dump_json(indent=1)
    if args.output and args.output != "-":
        Path(args.output).write_text(text)
        print(f"wrote {args.output}", file=sys.stderr)
    elif not sys.stdout.isatty():
        print(text)
    if sys.stdout.isatty() or (args.output and args.output != "-"):
        print(_summary_table(plan), file=sys.stdout if sys.stdout.isatty() else sys.stderr)
    if args.plot:
        from .outputs.plot import plot_plan

        plot_plan(req, plan, args.plot)
        print(f"wrote {args.plot}", file=sys.stderr)
        if any(f.uav.airframes is not None for f in req.fleet_list()):
            from .outputs.schedule_plot import plot_schedule

            gantt = Path(args.plot).with_name(Path(args.plot).stem + "-schedule.png")
            plot_schedule(plan, gantt)
            print(f"wrote {gantt} (the schedule per airframe)", file=sys.stderr)
    if args.view:
        _write_view(plan.model_dump_json(), Path(args.view).stem, args.view)
    return 0


def _with_replan(raw: str, previous: str | None, state: str | None) -> str:
    """The layout with previous_plan and fleet_state from their files (a layout's own
    hover_points left out: a re-plan keeps the previous plan's)."""
    body = json.loads(raw)
    if previous:
        body["previous_plan"] = json.loads(Path(previous).read_text())
        body.pop("hover_points", None)
    if state:
        body["fleet_state"] = json.loads(Path(state).read_text())
    return json.dumps(body)


def cmd_fly(args: argparse.Namespace) -> int:
    from .outputs.fleet_state import fleet_state_at
    from .schema.plan import Plan

    raw = sys.stdin.read() if args.plan == "-" else Path(args.plan).read_text()
    state = fleet_state_at(Plan.model_validate_json(raw), args.at)
    text = json.dumps(state, indent=1)
    if args.output:
        Path(args.output).write_text(text + "\n")
        print(f"wrote {args.output}", file=sys.stderr)
    else:
        print(text)
    return 0


def _write_view(text: str, name: str, output: str) -> None:
    """The plan view as one HTML file (tiles from UAVWPT_TILE_URL when set)."""
    from .service.settings import get_settings
    from .view.plan_file import view_html

    page = view_html(text, name, get_settings().basemap)
    if output == "-":
        sys.stdout.write(page)
    else:
        Path(output).write_text(page, encoding="utf-8")
        print(f"wrote {output} ({len(page.encode()) / 1024:.0f} kB)", file=sys.stderr)


def cmd_view(args: argparse.Namespace) -> int:
    from pydantic import ValidationError

    source = "stdin" if args.plan == "-" else args.plan
    output = args.output or (
        "-" if args.plan == "-" else str(Path(args.plan).with_suffix(".html").name)
    )
    try:
        text = sys.stdin.read() if args.plan == "-" else Path(args.plan).read_text()
        _write_view(text, "plan" if args.plan == "-" else Path(args.plan).name, output)
    except OSError as exc:
        print(f"uavwpt view: {exc.filename or source}: {exc.strerror}", file=sys.stderr)
        return 2
    except (ValueError, ValidationError) as exc:  # not JSON, not a plan nor its GeoJSON
        first = str(exc).splitlines()[0]
        print(
            f"uavwpt view: {source} is not a plan JSON or a plan's GeoJSON: {first}",
            file=sys.stderr,
        )
        return 2
    return 0


def cmd_mission(args: argparse.Namespace) -> int:
    from pydantic import ValidationError

    from .outputs.mission import fence_wpl, mission_qgc, mission_wpl
    from .schema.plan import Plan

    try:
        raw = sys.stdin.read() if args.plan == "-" else Path(args.plan).read_text()
        plan = Plan.model_validate_json(raw)
        if args.airframe is not None:
            from .outputs.sortie_route import uav_of_sortie

            args.uav = uav_of_sortie(plan, args.airframe, args.sortie)
        if args.format == "qgc":
            text = json.dumps(mission_qgc(plan, args.uav), indent=2) + "\n"
        else:
            text = mission_wpl(plan, args.uav)
        fence = fence_wpl(plan) if args.fence else None
    except OSError as exc:
        print(f"uavwpt mission: cannot read {args.plan}: {exc.strerror}", file=sys.stderr)
        return 2
    except ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(map(str, first["loc"])) + ": " if first["loc"] else ""
        more = f" (and {exc.error_count() - 1} more)" if exc.error_count() > 1 else ""
        source = "stdin" if args.plan == "-" else args.plan
        print(
            f"uavwpt mission: {source} is not a plan JSON: {where}{first['msg']}{more}",
            file=sys.stderr,
        )
        return 2
    except UnfitPlan as exc:  # NotGeographic, UnknownRoute/Sortie, a route without hovers
        print(f"uavwpt mission: {exc}", file=sys.stderr)
        return 2
    if args.output and args.output != "-":
        Path(args.output).write_text(text)
        print(f"wrote {args.output}", file=sys.stderr)
    else:
        sys.stdout.write(text)
    if fence is not None:
        _write_fence(args.fence, fence)
    return 0


def _write_fence(path: str, text: str) -> None:
    """The fence file, empty of items when no zone applies (uploaded, it clears the
    vehicle's fence), and a word on stderr of what it holds."""
    Path(path).write_text(text)
    vertices = len(text.splitlines()) - 1  # a line a vertex after the header
    if vertices:
        print(f"wrote {path} ({vertices} fence vertices)", file=sys.stderr)
    else:
        print(
            f"wrote {path}: the plan has no no-fly zones that apply, so the fence is empty",
            file=sys.stderr,
        )


def _slm(models_dir: str | None) -> SlmRuntime:
    from .registry import runtime_for_request
    from .service.settings import get_settings

    return runtime_for_request(Path(models_dir) if models_dir else get_settings().models_dir)


# PyVRP's time limit per instance where `bench --reference-time` is not given, s
REFERENCE_TIME_S = {"wind": 60.0}
DEFAULT_REFERENCE_TIME_S = 30.0


def with_reference_time(args: argparse.Namespace) -> argparse.Namespace:
    """The bench's arguments with --reference-time at its suite's default where not given."""
    if args.reference_time is None:
        args.reference_time = REFERENCE_TIME_S.get(args.suite, DEFAULT_REFERENCE_TIME_S)
    return args


def cmd_bench(args: argparse.Namespace) -> int:
    from .bench import run_bench

    return run_bench(with_reference_time(args))


def cmd_serve(args: argparse.Namespace) -> int:
    import uvicorn

    from .service import logs
    from .service.app import create_app
    from .service.settings import get_settings

    logs.configure(args.log_level)  # JSON lines, with the request id
    uvicorn.run(
        create_app(get_settings()),
        host=args.host,
        port=args.port,
        log_level=args.log_level,
        access_log=False,
        log_config=None,
    )
    return 0


def cmd_worker(args: argparse.Namespace) -> int:
    from .service.settings import get_settings
    from .service.worker import run_worker

    run_worker(get_settings(), burst=args.burst, name=args.name, metrics_port=args.metrics_port)
    return 0


def cmd_hash_key(args: argparse.Namespace) -> int:
    """A line for UAVWPT_API_KEYS_FILE: the key's name and its SHA-256 (the key itself is
    read from stdin, so it stays out of the shell history)."""
    from .service.auth import hash_key

    key = sys.stdin.readline().strip()
    if not key:
        print("give the key on stdin", file=sys.stderr)
        return 2
    print(f"{args.name}:{hash_key(key)}")
    return 0


def cmd_openapi(args: argparse.Namespace) -> int:
    from .service.openapi import openapi_yaml

    text = openapi_yaml(with_keys=not args.open)
    if args.output:
        Path(args.output).write_text(text)
    else:
        print(text, end="")
    return 0


def cmd_train(args: argparse.Namespace) -> int:
    from .solvers.slm.policy import SlmConfig
    from .solvers.slm.train import TrainConfig, train

    model = SlmConfig(
        backbone=args.backbone,
        d_model=args.d_model,
        layers=args.layers,
        angles=not args.no_angles,
        context=not args.no_context,
        geometry=not args.no_geometry,
    )
    cfg = TrainConfig(
        out=args.out,
        minutes=args.minutes,
        sizes=tuple(int(s) for s in args.sizes.split(",")),
        warm_instances=args.warm_start,
        warm_epochs=args.warm_epochs,
        warm_share=args.warm_share,
        seed=args.seed,
        threads=args.threads,
        starts=args.starts,
        model=model,
    )
    train(cfg, resume=args.resume)
    return 0


def cmd_export(args: argparse.Namespace) -> int:
    from .solvers.slm.export import export

    quality = json.loads(Path(args.quality).read_text()) if args.quality else None
    export(
        Path(args.checkpoint),
        Path(args.models_dir),
        args.name,
        args.version,
        make_default=not args.not_default,
        quality=quality,
    )
    return 0


def cmd_mcp(args: argparse.Namespace) -> int:
    from .mcp_server import build_full_server
    from .solvers.warmup import warm_up

    warm_up(say=_say)  # stderr: stdout is the stdio transport
    server = build_full_server()
    if args.http:
        server.run("streamable-http", host=args.host, port=args.port)
    else:
        server.run("stdio")
    return 0


def _add_generate(sub: Subparsers) -> None:
    """`generate` and `warm-up`."""
    g = sub.add_parser("generate", help="write a seeded layout in the paper's setting")
    g.add_argument("--iotds", type=int, default=500)
    g.add_argument("--centers", type=int, default=100)
    g.add_argument("--seed", type=int, default=1)
    g.add_argument("--side", type=float, default=1000.0, help="square side, m")
    g.add_argument("--spread", type=float, default=4.0, help="IoTD sigma around a centre, m")
    g.add_argument("--hover-points", type=int, default=None, help="add hover_points.count")
    g.add_argument("-o", "--output", default=None)
    g.set_defaults(func=cmd_generate)

    w = sub.add_parser(
        "warm-up",
        help="compile (or load) every planning kernel and cache it "
        "for this machine; says what it compiled and how long it took",
    )
    w.add_argument("-q", "--quiet", action="store_true", help="no line per kernel")
    w.set_defaults(func=cmd_warm_up)


def _add_plan(sub: Subparsers) -> None:
    """`plan`: a layout JSON planned, its outputs written."""
    pl = sub.add_parser("plan", help="plan a layout JSON (the body of POST /plan)")
    pl.add_argument("layout", help="layout JSON file, or - for stdin")
    pl.add_argument(
        "--method",
        choices=list(PLANNERS),
        default=None,
        help="; ".join(f"{p.name}: {p.what}" for p in PLANNERS.values()),
    )
    pl.add_argument(
        "--models-dir",
        default=None,
        help="model registry for --method slm (default: UAVWPT_MODELS_DIR)",
    )
    pl.add_argument("--time-limit", type=float, default=None, help="routing time limit, s")
    pl.add_argument(
        "--format",
        choices=["json", "geojson"],
        default="json",
        help="the plan JSON, or GeoJSON (needs lat/lon: a layout in lat/lon or with origin)",
    )
    pl.add_argument("-o", "--output", default=None, help="plan JSON (or GeoJSON) file")
    pl.add_argument(
        "--plot",
        default=None,
        help="draw the plan to this PNG (and, when "
        "uav.airframes is given, its schedule per airframe as a Gantt chart to "
        "<name>-schedule.png beside it)",
    )
    pl.add_argument(
        "--view",
        default=None,
        metavar="HTML",
        help="write the plan view (map, timeline, battery, summary) as one HTML "
        "file that works opened from disk",
    )
    pl.add_argument("-q", "--quiet", action="store_true", help="no progress on stderr")
    pl.add_argument(
        "--previous",
        default=None,
        metavar="PLAN",
        help="re-plan: the plan being flown (its previous_plan)",
    )
    pl.add_argument(
        "--state",
        default=None,
        metavar="STATE",
        help="re-plan: the fleet_state JSON (a list; `uavwpt fly` writes one)",
    )
    pl.set_defaults(func=cmd_plan)


def _add_fly_mission_view(sub: Subparsers) -> None:
    """`fly`, `mission` and `view`: what is made of a plan."""
    fl = sub.add_parser(
        "fly", help="a plan flown to a moment by its timeline: the fleet_state a re-plan takes"
    )
    fl.add_argument("plan", help="plan JSON file, or - for stdin")
    fl.add_argument("--at", type=float, required=True, help="seconds after take-off")
    fl.add_argument("-o", "--output", default=None, help="fleet_state JSON file")
    fl.set_defaults(func=cmd_fly)

    mi = sub.add_parser(
        "mission",
        help="one route of a plan as a MAVLink mission (QGC WPL "
        "110 waypoints, or a QGroundControl .plan)",
    )
    mi.add_argument("plan", help="plan JSON file (with lat/lon), or - for stdin")
    flown = mi.add_mutually_exclusive_group(required=True)
    flown.add_argument("--uav", type=int, help="the route's uav number")
    flown.add_argument(
        "--airframe",
        default=None,
        help="or the airframe flying it (routes[].airframe, e.g. quad-1), with --sortie",
    )
    mi.add_argument("--sortie", type=int, default=1, help="with --airframe: its sortie (default 1)")
    mi.add_argument("--format", choices=["wpl", "qgc"], default="wpl")
    mi.add_argument("-o", "--output", default=None, help="mission file (default: stdout)")
    mi.add_argument(
        "--fence",
        default=None,
        metavar="FENCE",
        help="also write the no-fly zones that apply as a geofence, a QGC WPL "
        "110 file of exclusion polygon vertices (MAVProxy: fence load); "
        "without zones that apply, an empty fence. (The qgc .plan has "
        "them in its geoFence already.)",
    )
    mi.set_defaults(func=cmd_mission)

    vw = sub.add_parser(
        "view",
        help="a plan (or its GeoJSON) as one self-contained HTML "
        "page: map, timeline, battery, summary, exports",
    )
    vw.add_argument("plan", help="plan JSON or GeoJSON file, or - for stdin")
    vw.add_argument(
        "-o",
        "--output",
        default=None,
        help="HTML file (default: the plan's name with .html, here; stdout for -)",
    )
    vw.set_defaults(func=cmd_view)


def _add_service(sub: Subparsers) -> None:
    """`serve`, `worker`, `hash-key` and `openapi`: the service."""
    sv = sub.add_parser(
        "serve", help="run the HTTP service (jobs in-process unless UAVWPT_REDIS_URL is set)"
    )
    sv.add_argument("--host", default="127.0.0.1")
    sv.add_argument("--port", type=int, default=8000)
    sv.add_argument("--log-level", default="info")
    sv.set_defaults(func=cmd_serve)

    w = sub.add_parser("worker", help="run an RQ worker for quality jobs (UAVWPT_REDIS_URL)")
    w.add_argument("--burst", action="store_true", help="exit when the queue is empty")
    w.add_argument("--name", default=None)
    w.add_argument(
        "--metrics-port",
        type=int,
        default=None,
        help="serve this worker's Prometheus metrics on this port",
    )
    w.set_defaults(func=cmd_worker)

    hk = sub.add_parser(
        "hash-key", help="print a UAVWPT_API_KEYS_FILE line for the API key read from stdin"
    )
    hk.add_argument("name", help="the key's name (in logs and job ownership)")
    hk.set_defaults(func=cmd_hash_key)

    o = sub.add_parser(
        "openapi",
        help="print the OpenAPI document as YAML (of a service "
        "with API keys: Bearer auth required)",
    )
    o.add_argument("-o", "--output", default=None)
    o.add_argument(
        "--open", action="store_true", help="the document of a service without API keys (no auth)"
    )
    o.set_defaults(func=cmd_openapi)


def _add_slm(sub: Subparsers) -> None:
    """`train` and `export`: the SLM route planner."""
    t = sub.add_parser("train", help="train the SLM route planner (needs the train extra)")
    t.add_argument("--out", default="runs/slm")
    t.add_argument("--minutes", type=float, default=60.0)
    t.add_argument("--sizes", default="20,50,100")
    t.add_argument(
        "--warm-start",
        type=int,
        default=1500,
        help="instances solved by the heuristic for imitation (0: none)",
    )
    t.add_argument("--starts", type=int, default=20, help="POMO starts per instance")
    t.add_argument("--warm-epochs", type=int, default=6)
    t.add_argument(
        "--warm-share", type=float, default=0.2, help="at most this share of the time for imitation"
    )
    t.add_argument("--backbone", choices=["small", "minilm"], default="small")
    t.add_argument("--d-model", type=int, default=128)
    t.add_argument("--layers", type=int, default=3)
    t.add_argument("--no-angles", action="store_true", help="ablation: no -E")
    t.add_argument("--no-context", action="store_true", help="ablation: no -C")
    t.add_argument("--no-geometry", action="store_true", help="ablation: no -G")
    t.add_argument("--threads", type=int, default=2)
    t.add_argument("--seed", type=int, default=0)
    t.add_argument("--resume", action="store_true")
    t.set_defaults(func=cmd_train)

    ex = sub.add_parser("export", help="export a checkpoint to ONNX into the model registry")
    ex.add_argument("checkpoint")
    ex.add_argument("--models-dir", default="models")
    ex.add_argument("--name", default="slm-small")
    ex.add_argument("--version", default="1")
    ex.add_argument("--not-default", action="store_true")
    ex.add_argument("--quality", default=None, help="JSON file of measured quality figures")
    ex.set_defaults(func=cmd_export)


def _add_mcp(sub: Subparsers) -> None:
    """`mcp`: the planning tools over MCP."""
    m = sub.add_parser("mcp", help="serve the planning tools over MCP (stdio by default)")
    m.add_argument("--http", action="store_true", help="streamable HTTP instead of stdio")
    m.add_argument("--host", default="127.0.0.1")
    m.add_argument("--port", type=int, default=8001)
    m.set_defaults(func=cmd_mcp)


def _add_bench(sub: Subparsers) -> None:
    """`bench`: the benchmarks."""
    b = sub.add_parser("bench", help="benchmarks; results as a markdown table")
    b.add_argument(
        "suite",
        choices=[
            "routing",
            "core",
            "service",
            "load",
            "chaos",
            "slm",
            "agentic",
            "fast",
            "scale",
            "airspace",
            "replan",
            "sorties",
            "wind",
        ],
    )
    b.add_argument("--no-auto-k", action="store_true", help="scale: skip the auto-K search")
    b.add_argument("--no-routing", action="store_true", help="scale: skip the routing rows")
    b.add_argument(
        "--heuristic-time",
        type=float,
        default=10.0,
        help="scale: the heuristic's time limit (a cap) and PyVRP's short run; wind: the "
        "heuristic's time limit, s",
    )
    b.add_argument(
        "--quality-time", type=float, default=60.0, help="scale: quality mode's time limit, s"
    )
    b.add_argument("--jobs", type=int, default=16, help="chaos: quality jobs")
    b.add_argument(
        "--kill-every", type=float, default=4.0, help="chaos: seconds between worker kills"
    )
    b.add_argument("--max-time", type=float, default=300.0, help="chaos: give up after, s")
    b.add_argument("--duration", type=int, default=60, help="load: seconds per client level")
    b.add_argument("--sizes", default="20,50,100,200")
    b.add_argument(
        "--layouts",
        choices=["paper", "battery", "fleet", "geo"],
        default="paper",
        help="routing: the paper's layouts, layouts where the battery binds, two "
        "depots and two UAV types (fleet), or lat/lon layouts (geo)",
    )
    b.add_argument("--instances", type=int, default=2)
    b.add_argument("--time-limit", type=float, default=1.0)
    b.add_argument(
        "--reference-time",
        type=float,
        default=None,
        help="PyVRP time limit per instance, s (default 30; wind: 60)",
    )
    b.add_argument("--requests", type=int, default=48, help="service: requests per level")
    b.add_argument("--job-time", type=float, default=2.0, help="service: quality job limit, s")
    b.add_argument("--threads", type=int, default=2, help="service: fast planning threads")
    b.add_argument(
        "--agent-time", type=float, default=5.0, help="agentic: seconds per configuration run"
    )
    b.add_argument(
        "--fast-time",
        type=float,
        default=0.15,
        help="slm: fast mode's whole routing time (decode + polish), s",
    )
    b.add_argument(
        "--repeats",
        type=int,
        default=5,
        help="replan: timed runs per event; wind: timed plans and leg matrices per case",
    )
    b.add_argument(
        "--quick",
        action="store_true",
        help="wind: a smoke run: the paper's K=20 layout alone, one wind, the rotary-wing "
        "model, a 40-point leg matrix",
    )
    b.add_argument("--events", action="store_true", help="replan: several events at once")
    b.add_argument(
        "--reference-jobs",
        type=int,
        default=1,
        help="wind: PyVRP runs at a time, each in its own process (before ours, which run alone)",
    )
    b.add_argument(
        "--reference-cache",
        type=Path,
        default=None,
        help="wind: keep PyVRP's routes by case in this JSON file and reuse those whose "
        "problem is unchanged",
    )
    b.add_argument("-o", "--output", default=None, help="write the markdown here")
    b.set_defaults(func=cmd_bench)


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="uavwpt", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)
    _add_generate(sub)
    _add_plan(sub)
    _add_fly_mission_view(sub)
    _add_service(sub)
    _add_slm(sub)
    _add_mcp(sub)
    _add_bench(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return int(args.func(args) or 0)


if __name__ == "__main__":
    raise SystemExit(main())
