"""MiniGrid (Farama's ``minigrid`` 3.2.0) through the gymnasium adapter: environments the paper never tried.

Tasks (env id -> gymnasium id): ``minigrid-doorkey-NxN`` (``MiniGrid-DoorKey-NxN-v0``, N in 5, 6,
8, 16), ``minigrid-fourrooms`` (``MiniGrid-FourRooms-v0``) and ``minigrid-multiroom-n2-s4`` /
``minigrid-multiroom-n4-s5`` (``MiniGrid-MultiRoom-N2-S4-v0`` / ``MiniGrid-MultiRoom-N4-S5-v1``).
Instance S (suffix ``-lS``, S >= 2) is the layout ``reset(seed=S)`` generates; instance 1, the
plain id, is ``reset(seed=1)``.  MiniGrid draws the walls, doors, key, start and goal of a layout
at reset; stepping draws nothing, so a layout is a deterministic graph.

- State (a node): the agent's position and direction, the carried object (or none), whether each
  door is open and locked, and where each key and ball is (its cell, or carried).  Walls, goal
  and lava never change.
- Actions: MiniGrid's own numbers, restricted to left (0), right (1), forward (2), pickup (3)
  and toggle (5); drop (4) and done (6) are left out (done does nothing; no task here needs to
  put the key down).  As in the adapter, an action that changes nothing (forward into a wall)
  is not valid in that state.
- Reward and step limit as the package defines them: the episode ends on the goal tile with
  reward ``1 - 0.9 * steps / max_steps`` > 0, which counts as success (extrinsic reward 1);
  ``max_steps`` (DoorKey 10 N^2, FourRooms 100, MultiRoom 20 per room) is the step limit.
- GDIR: ``-(|x - x_goal| + |y - y_goal|) / (W + H - 6)``, the Manhattan distance of the agent to
  the goal tile over the largest one inside the outer wall (W x H with the wall), as the paper's
  mazes scale theirs.  It ignores walls, doors and the key: in DoorKey the key lies away from
  the goal and the door must be opened first, so the guide points into a wall.
"""

from __future__ import annotations

import re

from gdir.envs.base import EnvInfo
from gdir.envs.gym_graph import GymGraph, seeded

#: MiniGrid's action numbers kept: left, right, forward, pickup, toggle (not drop 4, done 6).
ACTIONS = (0, 1, 2, 3, 5)
ACTION_NAMES = {0: "left", 1: "right", 2: "forward", 3: "pickup", 5: "toggle"}
DOORKEY_SIZES = (5, 6, 8, 16)
MULTIROOM = {(2, 4): "MiniGrid-MultiRoom-N2-S4-v0", (4, 5): "MiniGrid-MultiRoom-N4-S5-v1"}
_MOVABLE = ("key", "ball")
_STATIC = ("wall", "goal", "lava", "floor")


class MiniGridGraph(GymGraph):
    """One MiniGrid layout (``reset(seed=seed)``) as a graph over its states."""

    def __init__(self, gym_id: str, seed: int, env_id: str, label: str) -> None:
        try:
            import minigrid  # noqa: F401  (registers the MiniGrid-* ids with gymnasium)
        except ImportError as exc:
            raise ImportError(f"{env_id}: the minigrid package is missing; pip install 'gdir[minigrid]'") from exc

        env = seeded(gym_id, seed)
        u = env.unwrapped
        self.gym_id, self.seed, self.env_id, self.label = gym_id, seed, env_id, label
        self.width, self.height = u.width, u.height
        self.doors, self.movable, goals = [], [], []
        for i, obj in enumerate(u.grid.grid):
            if obj is None:
                continue
            pos = (i % u.width, i // u.width)
            if obj.type == "door":
                self.doors.append(obj)
            elif obj.type in _MOVABLE:
                self.movable.append(obj)
            elif obj.type == "goal":
                goals.append(pos)
            elif obj.type not in _STATIC:
                raise ValueError(f"{env_id}: MiniGrid object {obj.type!r} is not supported (its state is not read)")
        if len(goals) != 1:
            raise ValueError(f"{env_id}: {len(goals)} goal tiles; the GDIR needs exactly one")
        self.goal = goals[0]
        self._where = [tuple(int(v) for v in o.cur_pos) for o in self.movable]
        self._scale = self.width + self.height - 6
        super().__init__(env, ACTIONS, u.max_steps)

    def read(self):
        u = self.unwrapped
        carried = -1
        for i, obj in enumerate(self.movable):
            if u.carrying is obj:
                carried = i
                self._where[i] = None  # picked up: the package took it off the grid
        x, y = u.agent_pos
        doors = tuple((d.is_open, d.is_locked) for d in self.doors)
        return (int(x), int(y), int(u.agent_dir), carried, doors, tuple(self._where))

    def write(self, node) -> None:
        u = self.unwrapped
        x, y, direction, carried, doors, where = node
        u.agent_pos = (x, y)
        u.agent_dir = direction
        u.step_count = 0
        for d, (is_open, is_locked) in zip(self.doors, doors):
            d.is_open, d.is_locked = is_open, is_locked
        grid = u.grid
        for i, obj in enumerate(self.movable):
            old, new = self._where[i], where[i]
            if old != new:
                if old is not None and grid.get(*old) is obj:
                    grid.set(*old, None)
                if new is not None:
                    grid.set(*new, obj)
                    obj.cur_pos = new
                self._where[i] = new
        u.carrying = self.movable[carried] if carried >= 0 else None

    def gdir_of(self, node) -> float:
        return -(abs(node[0] - self.goal[0]) + abs(node[1] - self.goal[1])) / self._scale

    def position(self, node) -> tuple[int, int]:
        return node[0], node[1]

    def info(self) -> EnvInfo:
        return EnvInfo(
            name=f"MiniGrid {self.label}",
            state_space="Agent position and direction, carried object, each door open/locked, each key's cell",
            action_space="Turn left, turn right, forward, pick up, toggle (MiniGrid's 0, 1, 2, 3, 5)",
            start_state=f"The layout and start of {self.gym_id} reset(seed=S) (instance 1: S = 1)",
            goal_state="Agent steps onto the goal tile",
            max_timestep=str(self.step_limit),
            extrinsic_reward="1 if the goal is reached before the step limit (MiniGrid's reward > 0), 0 otherwise",
            intrinsic_reward="-(Manhattan distance of agent to goal)/(Width+Height-6), walls and doors ignored",
        )


# --- the registry records (entry point ``minigrid`` of gdir's pyproject.toml) ----------------------


def parse_doorkey(env_id: str) -> tuple | None:
    """``minigrid-doorkey-NxN`` (N in 5, 6, 8, 16) -> ``(N,)``."""
    from gdir.registry import EnvIdError

    m = re.fullmatch(r"minigrid-doorkey-(0|[1-9][0-9]*)x(0|[1-9][0-9]*)", env_id)
    if m is None:
        return None
    w, h = int(m.group(1)), int(m.group(2))
    if w != h or w not in DOORKEY_SIZES:
        raise EnvIdError(f"env {env_id!r}: MiniGrid DoorKey comes in {', '.join(f'{n}x{n}' for n in DOORKEY_SIZES)}")
    return (w,)


def parse_fourrooms(env_id: str) -> tuple | None:
    """``minigrid-fourrooms`` -> ``()``."""
    return () if env_id == "minigrid-fourrooms" else None


def parse_multiroom(env_id: str) -> tuple | None:
    """``minigrid-multiroom-nN-sS`` ((N, S) in (2, 4), (4, 5)) -> ``(N, S)``."""
    from gdir.registry import EnvIdError

    m = re.fullmatch(r"minigrid-multiroom-n(0|[1-9][0-9]*)-s(0|[1-9][0-9]*)", env_id)
    if m is None:
        return None
    key = (int(m.group(1)), int(m.group(2)))
    if key not in MULTIROOM:
        raise EnvIdError(f"env {env_id!r}: MiniGrid MultiRoom comes as {', '.join(f'n{n}-s{s}' for n, s in MULTIROOM)}")
    return key


def _suffix(instance: int) -> str:
    return f"-l{instance}" if instance != 1 else ""


def build_doorkey(params: tuple, instance: int) -> MiniGridGraph:
    n = params[0]
    return MiniGridGraph(
        f"MiniGrid-DoorKey-{n}x{n}-v0", instance, f"minigrid-doorkey-{n}x{n}{_suffix(instance)}", f"DoorKey {n}x{n}"
    )


def build_fourrooms(params: tuple, instance: int) -> MiniGridGraph:
    return MiniGridGraph("MiniGrid-FourRooms-v0", instance, f"minigrid-fourrooms{_suffix(instance)}", "FourRooms")


def build_multiroom(params: tuple, instance: int) -> MiniGridGraph:
    n, s = params
    return MiniGridGraph(
        MULTIROOM[params], instance, f"minigrid-multiroom-n{n}-s{s}{_suffix(instance)}", f"MultiRoom N{n}-S{s}"
    )


def label_doorkey(params: tuple) -> str:
    return f"MiniGrid DoorKey {params[0]}x{params[0]}"


def label_multiroom(params: tuple) -> str:
    return f"MiniGrid MultiRoom N{params[0]}-S{params[1]}"


def fields_doorkey(params: tuple) -> dict:
    return {"size": params[0]}


def fields_multiroom(params: tuple) -> dict:
    return {"size": params[0]}


_MODULES = ("gdir/envs/gym_graph.py", "gdir/envs/minigrid_envs.py")
_GDIR = "-(Manhattan distance of agent to goal)/(Width+Height-6)"


def register() -> None:
    """Register the MiniGrid families (the entry point ``minigrid``)."""
    from gdir.registry import EnvFamily, InstanceSuffix, register_env

    layout = InstanceSuffix("l", "the layout and start: MiniGrid's reset(seed=S) (the plain id: seed 1)")
    common = dict(kind="discrete", gdir=_GDIR, modules=_MODULES, instance=layout)
    register_env(
        EnvFamily(
            name="minigrid-doorkey",
            pattern="minigrid-doorkey-NxN",
            parse=parse_doorkey,
            build=build_doorkey,
            label="MiniGrid DoorKey",
            env_label=label_doorkey,
            fields=fields_doorkey,
            examples=("minigrid-doorkey-8x8",),
            **common,
        )
    )
    register_env(
        EnvFamily(
            name="minigrid-fourrooms",
            pattern="minigrid-fourrooms",
            parse=parse_fourrooms,
            build=build_fourrooms,
            label="MiniGrid FourRooms",
            examples=("minigrid-fourrooms",),
            **common,
        )
    )
    register_env(
        EnvFamily(
            name="minigrid-multiroom",
            pattern="minigrid-multiroom-nN-sS",
            parse=parse_multiroom,
            build=build_multiroom,
            label="MiniGrid MultiRoom",
            env_label=label_multiroom,
            fields=fields_multiroom,
            examples=("minigrid-multiroom-n2-s4", "minigrid-multiroom-n4-s5"),
            **common,
        )
    )
