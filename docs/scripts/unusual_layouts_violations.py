"""Plans on layouts unlike the paper's, three seeds each: does any carry summary.violations?

python docs/scripts/unusual_layouts_violations.py
"""

from uavwpt.schema.params import UavParams
from uavwpt.schema.request import LayoutRequest
from uavwpt.solvers.generate import generate_layout, generate_uniform
from uavwpt.solvers.pipeline import plan_layout


def pack(wh: float) -> dict:
    return {"uav": UavParams(battery_wh=wh)}


def cases(seed: int) -> list[tuple[str, object, dict]]:
    k = lambda n: {"hover_points": {"count": n}}  # noqa: E731
    return [
        ("uniform auto-K", generate_uniform(300, seed=seed), {}),
        ("uniform K=60", generate_uniform(300, seed=seed), k(60)),
        ("remote sensor", generate_uniform(200, seed=seed, remote=[(5500.0, 500.0)]), k(41)),
        (
            "corner depot 9.4 Wh",
            generate_layout(500, 100, seed=seed, depot=(0.0, 0.0)).model_copy(update=pack(9.435)),
            k(100),
        ),
        ("9 Wh battery", generate_uniform(200, seed=seed).model_copy(update=pack(9.0)), k(40)),
        ("cap 3 UAVs K=150", generate_layout(750, 150, seed=seed), k(150) | {"max_uavs": 3}),
        ("wide 3 km", generate_layout(500, 100, seed=seed, side_m=3000.0), k(100)),
    ]


def main() -> None:
    bad = total = 0
    for seed in range(1, 4):
        for name, layout, extra in cases(seed):
            body = layout.model_dump(mode="json", exclude={"hover_points"}) | extra
            plan = plan_layout(
                LayoutRequest.model_validate(body), method="heuristic", time_limit_s=5
            )
            s = plan.summary
            total += 1
            bad += bool(s.violations)
            print(
                f"{name:22s} seed {seed} K={s.hover_point_count:4d} UAVs={s.uav_count:3d} "
                f"feasible={s.feasible} violations={len(s.violations)} "
                f"unassigned={len(plan.unassigned)} stopped={s.solver.stopped_by}",
                flush=True,
            )
    print(f"layouts with violations: {bad} of {total}")


if __name__ == "__main__":
    main()
