"""The environment specifications, from the environments' own metadata (Tables 6 and 7)."""

from __future__ import annotations

from gdir.tables.data import TableData

SPEC_FIELDS = (
    ("State Space", "state_space"),
    ("Action Space", "action_space"),
    ("Start State", "start_state"),
    ("Goal State", "goal_state"),
    ("Max Timestep", "max_timestep"),
    ("Extrinsic Reward", "extrinsic_reward"),
    ("Intrinsic Reward", "intrinsic_reward"),
)


def spec_table(number: int) -> TableData:
    """Tables 6 and 7 from the environments' own metadata, with each maze drawn from its grid."""
    from gdir.envs import make_env

    env_ids = (
        ("unwalled-maze-10", "walled-maze-10", "hanoi-3", "nim-11") if number == 6 else ("cartpole-50", "mountaincar")
    )
    envs = [make_env(e) for e in env_ids]
    infos = [e.info() for e in envs]
    rows = [(label, [getattr(i, attr) for i in infos]) for label, attr in SPEC_FIELDS]
    notes = []
    for env_id, env in zip(env_ids, envs, strict=True):
        if hasattr(env, "drawing"):
            notes.append(f"{env_id} (X agent, D door, # brick, . free):")
            notes.extend(env.drawing())
    caption = (
        "List of discrete state environments and their specifications"
        if number == 6
        else "List of continuous state environments and their specifications"
    )
    return TableData(number, caption, "", [i.name for i in infos], rows, notes=notes, kind="spec")
