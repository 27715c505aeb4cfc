"""The PyBullet tabletop: a Franka Panda where physics decides which grasps work (paper B.4-B.5).

`TabletopEnv` is registered as nesyc/Tabletop-v0. Importing this package imports pybullet.
"""

from nesyc_cli.envs.tabletop.env import TabletopEnv

__all__ = ["TabletopEnv"]
