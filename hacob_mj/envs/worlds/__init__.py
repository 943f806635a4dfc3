"""One module per shipped world: what the world is made of and its ``WorldEntry``.

Each module holds its world's MJCF name, the command each actuator follows, the MJCF names
and thresholds of the tool rules (``RuleConfig``), and the entry that ties them to the
rest: the world's class, its spec (and constants: ``planar_spec``, ``arm3d_spec``), its
dm_control task and its Gymnasium ids. These modules load no simulator (the entry names
what does by import path); ``hacob_mj.envs`` adds every entry once.
"""
