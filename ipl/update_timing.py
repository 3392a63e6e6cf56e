"""Time a training job's update on this machine, without its dataset.

An update's cost depends on the shapes it multiplies (network, batch of preference windows, the
unlabelled batch D_o where the suite has one, how many runs train together), not on the numbers in
them. So a job is timed on random batches of exactly its shapes, with its own agent, precision and
torch threads: a few seconds per kind of job, and no dataset needs to exist yet. ``python -m ipl
cost --time-here`` uses it to project a target for this machine's CPU rather than for the CPUs the
published jobs ran on.
"""

from __future__ import annotations

import multiprocessing
import threading
import time
from pathlib import Path

import numpy as np
import torch

from ipl.config import build_run_configs
from ipl.plan import Job, suite_of

METAWORLD_DIMS = (39, 4)  # MetaWorld v3's observation and action sizes, every task


def observation_action_dims(config: dict) -> tuple[int, int] | None:
    """(obs_dim, act_dim) of a run's environment; None when they are only in a file that is not here."""
    if config["suite"] == "metaworld":
        return METAWORLD_DIMS
    if config["suite"] == "d4rl" and config.get("env"):
        from ipl.data.d4rl import ENV_DIMS
        from ipl.envs.locomotion import ENV_IDS

        return ENV_DIMS.get(ENV_IDS.get(config["env"], ""))
    labels = Path(config.get("preferences", ""))
    if labels.is_file():  # RoboMimic: the observation keys' sizes are read from the label file
        with np.load(labels) as npz:
            return int(npz["obs_1"].shape[-1]), int(npz["action_1"].shape[-1])
    return None


def job_configs(job: Job) -> list[dict]:
    """The run configs ``python -m ipl train`` builds for this job (``Job.command``)."""
    first = job.runs[0]
    return build_run_configs(first.hparams, first.method, task=first.task, dataset=job.dataset,
                             seeds=[r.seed for r in job.runs], query_sizes=[r.query_size for r in job.runs],
                             variant=first.variant, overrides=job.overrides)


def _random_segments(config: dict, obs_dim: int, act_dim: int, rng: np.random.Generator):
    from ipl.data.windows import PreferenceSegments

    pairs, length = config["data"]["batch_pairs"], config["data"]["segment_length"]

    def obs():
        return rng.standard_normal((pairs, length, obs_dim), dtype=np.float32)

    def actions():  # inside (−1, 1), where the tanh-Gaussian policy has a log-probability
        return rng.uniform(-0.99, 0.99, (pairs, length, act_dim)).astype(np.float32)

    rewards = np.zeros((pairs, length), np.float32)
    labels = rng.integers(0, 2, pairs).astype(np.float32)
    return PreferenceSegments(obs(), actions(), rewards, obs(), actions(), rewards.copy(), labels)


def _random_transitions(obs_dim: int, act_dim: int, rng: np.random.Generator, n: int = 4096):
    from ipl.data.offline import Transitions

    return Transitions(
        observations=rng.standard_normal((n, obs_dim), dtype=np.float32),
        actions=rng.uniform(-0.99, 0.99, (n, act_dim)).astype(np.float32),
        rewards=rng.standard_normal(n, dtype=np.float32),
        next_observations=rng.standard_normal((n, obs_dim), dtype=np.float32),
        terminals=np.zeros(n, bool), episode_starts=np.array([0]))


class _JobStepper:
    """One training step of the whole job (drawing its batch and updating), on random data of its shapes."""

    def __init__(self, job: Job):
        from ipl.algos import make_group_agent
        from ipl.data.offline import TransitionSampler
        from ipl.data.windows import PreferenceWindowSampler

        configs = job_configs(job)
        reference = configs[0]
        self.dims = observation_action_dims(reference)
        self.phases = training_phases(reference)
        self.precision = reference["network"].get("precision", "fp32")
        if self.dims is None:
            return
        rng = np.random.default_rng(0)
        seeds = [c["seed"] for c in configs]
        self.agent = make_group_agent(configs, *self.dims)
        segments = [_random_segments(reference, *self.dims, rng) for _ in configs]
        self.sampler = PreferenceWindowSampler(segments, reference["data"]["window"], reference["data"]["batch_pairs"], seeds)
        self.offline = None
        if suite_of(job.runs[0].hparams) != "metaworld" and reference["data"].get("offline_batch", 0) > 0:
            self.offline = TransitionSampler(_random_transitions(*self.dims, rng), reference["data"]["offline_batch"], seeds)

    def step(self, step_index: int) -> None:
        from ipl.networks import compute_precision

        batch = self.sampler.sample()
        if self.offline is not None:
            batch.offline = self.offline.sample()
        with compute_precision(self.precision):
            self.agent.update(batch, step_index)


def _keep_stepping(job: Job, threads: int, warmup: int, started, stop) -> None:
    """A job running beside the timed one (in its own process), so that the timing sees the
    machine's cores shared as they will be when ``--cores`` packs several jobs side by side."""
    torch.set_num_threads(threads)
    stepper = _JobStepper(job)
    for i in range(warmup):
        stepper.step(i)
    started.wait(timeout=_START_TIMEOUT)
    i = warmup
    while not stop.is_set():
        stepper.step(i)
        i += 1


_START_TIMEOUT = 300  # seconds for the jobs beside the timed one to start (import torch, build the agent)


# A cold first timing on a new machine came out 1.2-1.5x slow on 2 threads with 10 warm-up steps (38 ms
# against 24-28 ms once warm), so warm up longer and take the median of more steps: ~5 s per kind.
def time_job_update(job: Job, threads: int, updates: int = 100, warmup: int = 30, side_by_side: int = 1) -> float | None:
    """Wall-clock seconds of one training step of the whole job (all its runs together: drawing the
    batch and updating) on ``threads`` torch threads, the median of ``updates`` timed steps (per phase
    of training, weighted by its length, where the method has phases); None when the environment's
    sizes are not known here. With ``side_by_side`` > 1, as many copies of the job step at once in
    other processes while it is timed: two one-thread jobs on two cores can run at the solo rate each
    or at half of it, depending on the machine (shared physical cores, memory bandwidth)."""
    stepper = _JobStepper(job)
    if stepper.dims is None:
        return None
    before = torch.get_num_threads()
    torch.set_num_threads(threads)
    context = multiprocessing.get_context("spawn")  # a fresh interpreter: no torch thread pool inherited
    started, stop = context.Barrier(side_by_side), context.Event()
    beside = [context.Process(target=_keep_stepping, args=(job, threads, warmup, started, stop), daemon=True)
              for _ in range(side_by_side - 1)]
    for process in beside:
        process.start()
    try:
        per_phase = []
        for phase_index, (first_step, _) in enumerate(stepper.phases):
            for i in range(warmup):
                stepper.step(first_step + i)
            if phase_index == 0 and beside:
                try:
                    started.wait(timeout=_START_TIMEOUT)
                except threading.BrokenBarrierError:
                    raise RuntimeError(f"the {len(beside)} job(s) meant to run beside the timed one did not start "
                                       f"within {_START_TIMEOUT} s") from None
            seconds = []
            for i in range(warmup, warmup + updates):
                start = time.perf_counter()  # from the batch draw on, as the training loop times a step
                stepper.step(first_step + i)
                seconds.append(time.perf_counter() - start)
            per_phase.append(float(np.median(seconds)))
    finally:
        stop.set()
        for process in beside:
            process.join(timeout=60)
            if process.is_alive():
                process.terminate()
        torch.set_num_threads(before)
    return phase_weighted(per_phase, stepper.phases)


def training_phases(config: dict) -> list[tuple[int, int]]:
    """(first step, number of steps) of each stretch of training whose update costs alike: MR trains
    its reward model only in its first ``reward_steps`` steps; every other method has one stretch."""
    total = config["schedule"]["steps"]
    reward_steps = config["algo"].get("reward_steps")
    if reward_steps is not None and 0 < reward_steps < total:
        return [(0, reward_steps), (reward_steps, total - reward_steps)]
    return [(0, total)]


def phase_weighted(step_seconds: list[float], phases: list[tuple[int, int]]) -> float:
    """Mean seconds per step over training, from each phase's seconds per step."""
    return sum(t * length for t, (_, length) in zip(step_seconds, phases)) / sum(length for _, length in phases)
