"""A user's environments for gdir (see ``envs``); importing the package registers nothing."""
