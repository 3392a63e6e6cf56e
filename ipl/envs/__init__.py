"""Environment helpers. Submodules are imported explicitly (e.g. `ipl.envs.metaworld`) so that
importing `ipl.envs` does not pull in a simulator."""
