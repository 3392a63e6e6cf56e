"""The algorithms, one readable module each, over the shared network/data layer."""

import torch

from ipl.algos.bc import BC
from ipl.algos.ipl_awac import IPLAWAC
from ipl.algos.ipl_iql import IPLIQL
from ipl.algos.iql import OracleIQL, ZeroRewardIQL
from ipl.algos.mr_iql import MRIQL

ALGORITHMS = {cls.name: cls for cls in (IPLIQL, IPLAWAC, MRIQL, OracleIQL, ZeroRewardIQL, BC)}


def make_agent(config: dict, obs_dim: int, act_dim: int, seeds: list[int]):
    return ALGORITHMS[config["method"]](config, obs_dim, act_dim, seeds)


def make_group_agent(configs: list[dict], obs_dim: int, act_dim: int):
    """One agent training the runs of ``configs`` as one ensemble, each run with its own seed and
    (where the method has one) its own λ: runs with different λ share a process."""
    agent = make_agent(configs[0], obs_dim, act_dim, [c["seed"] for c in configs])
    if hasattr(agent, "lam"):
        agent.lam.copy_(torch.tensor([float(c["algo"]["lam"]) for c in configs]))
    return agent
