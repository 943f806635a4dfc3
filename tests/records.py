"""The outcome a world should return, rebuilt from ``run_episode``'s per-step records by
the world's layout: tests compare it with what the world reads itself."""
import numpy as np


def layout_values(layout, rec, box_outcome) -> dict[str, np.ndarray]:
    """Each channel of ``layout`` (rec["magnets"][:, i] is stick i + 1's magnet), box and
    distance from the final ball: the argument of ``layout.assemble``."""
    k = list(layout.sample_steps)
    points = {"hand": rec["hand"], "ball": rec["ball"]}
    points.update({f"stick{i + 1}": rec["magnets"][:, i] for i in range(rec["magnets"].shape[1])})
    box, dist = box_outcome(rec["ball"][-1][None])
    values = {"gripper": rec["gripper"][k][None], "box": box, "dist": dist}
    for name in layout.sampled + layout.final:
        point, axis = layout.split(name)
        if axis is not None:
            values[name] = points[point][k, axis][None] if name in layout.sampled else points[point][-1:, axis]
    return values
