"""The algorithms, one readable module each, over the shared network/data layer."""

from ipl.algos.bc import BC
from ipl.algos.ipl_awac import IPLAWAC
from ipl.algos.ipl_iql import IPLIQL
from ipl.algos.iql import OracleIQL, ZeroRewardIQL
from ipl.algos.mr_iql import MRIQL

ALGORITHMS = {cls.name: cls for cls in (IPLIQL, IPLAWAC, MRIQL, OracleIQL, ZeroRewardIQL, BC)}


def make_agent(config: dict, obs_dim: int, act_dim: int, seeds: list[int]):
    return ALGORITHMS[config["method"]](config, obs_dim, act_dim, seeds)
