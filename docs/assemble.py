"""Write docs/benchmarks.md from the bench-*.md files the `uavwpt bench` commands wrote."""

from pathlib import Path

DOCS = Path(__file__).parent
SECTIONS = [
    ("Measured: the figures and their commands", "measured.md"),
    ("Core stages (`uavwpt bench core`)", "bench-core.md"),
    ("Routing, P2 (`uavwpt bench routing`)", "bench-routing.md"),
    (
        "Routing where the battery binds (`uavwpt bench routing --layouts battery`)",
        "bench-routing-battery.md",
    ),
    (
        "Routing a fleet: two depots, two UAV types (`uavwpt bench routing --layouts fleet`)",
        "bench-routing-fleet.md",
    ),
    ("Layouts in lat/lon (`uavwpt bench routing --layouts geo`)", "bench-routing-geo.md"),
    ("The default fast plan against VROOM (`uavwpt bench fast`)", "bench-fast.md"),
    (
        "The convergence stop at its iteration (`docs/scripts/batch_end_stop.py`)",
        "bench-batch-stop.md",
    ),
    ("City-size layouts (`uavwpt bench scale`)", "bench-scale.md"),
    ("K=500 then and now (`docs/scripts/k500_then_and_now.py`)", "bench-scale-then-now.md"),
    ("Fast mode, the SLM (`uavwpt bench slm`)", "bench-slm.md"),
    ("Quality mode, the agents (`uavwpt bench agentic`)", "bench-agentic.md"),
    ("The service under load (`uavwpt bench service`)", "bench-service.md"),
    ("Overload and hostile requests (`uavwpt bench load`, locust)", "bench-load.md"),
    ("Killed workers and a killed API (`uavwpt bench chaos`)", "bench-chaos.md"),
    (
        "No-fly zones: legs, fast plans and routing round them (`uavwpt bench airspace`)",
        "bench-airspace.md",
    ),
    ("Sorties: fewer airframes than routes (`uavwpt bench sorties`)", "bench-sorties.md"),
    ("Re-planning in flight (`uavwpt bench replan`)", "bench-replan.md"),
    ("Plans in wind against PyVRP on directed legs (`uavwpt bench wind`)", "bench-wind.md"),
]

parts = [
    "# Benchmarks",
    "",
    "Every table below was written by the command named in it, on the machine named in "
    "it; `python docs/assemble.py` gathers them here. The targets stand beside the "
    "figures in measured.md (the first section); they are checked against these numbers, "
    "not in tests.",
    "",
]
for title, name in SECTIONS:
    path = DOCS / name
    if path.exists():
        body = path.read_text().replace("\n### ", "\n#### ").replace("\n## ", "\n### ")
        if body.startswith("# "):  # a page of its own: its title is the section's
            body = body.split("\n", 1)[1]
        parts += [f"## {title}", "", body.strip(), ""]
(DOCS / "benchmarks.md").write_text("\n".join(parts))
