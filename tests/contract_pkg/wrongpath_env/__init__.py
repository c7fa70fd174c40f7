"""A plugin whose family names a module file that does not exist: one line at registration."""

from gdir.registry import EnvFamily, register_env


def register() -> None:
    register_env(
        EnvFamily(
            name="wrongpath",
            pattern="wrongpath-N",
            parse=lambda env_id: (5,) if env_id == "wrongpath-5" else None,
            build=lambda params, instance: None,
            kind="discrete",
            label="Wrong path",
            gdir="none",
            modules=("wrongpath_env/envs.py",),
        )
    )
