"""The outcome a world should return, rebuilt from ``run_episode``'s per-step records by
the world's layout: tests compare it with what the world reads itself."""
import numpy as np


def layout_values(layout, rec, box_outcome, t: int = -1) -> dict[str, np.ndarray]:
    """Each channel of ``layout`` (rec["magnets"][:, i] is stick i + 1's magnet), box and
    distance from the final ball: the argument of ``layout.assemble``. With step ``t``:
    the outcome had the episode ended after step t, each sample at its step if reached,
    else at t, the final values at t."""
    t = range(len(rec["hand"]))[t]
    k = [min(step, t) for step in layout.sample_steps]
    points = {"hand": rec["hand"], "ball": rec["ball"]}
    points.update({f"stick{i + 1}": rec["magnets"][:, i] for i in range(rec["magnets"].shape[1])})
    box, dist = box_outcome(rec["ball"][t][None])
    values = {"gripper": rec["gripper"][k][None], "box": box, "dist": dist}
    for name in layout.sampled + layout.final:
        point, axis = layout.split(name)
        if axis is not None:
            values[name] = points[point][k, axis][None] if name in layout.sampled else points[point][t:t + 1, axis]
    return values
