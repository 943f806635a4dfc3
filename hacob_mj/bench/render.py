"""``hacob-mj bench render``: off-screen rendering speed (see ``hacob_mj.render.bench``)."""
from ..render.bench import add_arguments, run

__all__ = ["add_arguments", "run"]
