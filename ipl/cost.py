"""What a target costs before it runs: projected CPU-hours, and wall-clock for ``--cores N``.

    python -m ipl cost results/table6.csv                         # the configured scale (paper)
    python -m ipl cost results/table6.csv --config scale=quick --cores 2

Only the training jobs that still have an unfinished run are counted (a finished run has its
curve.csv and meta.json). Each job is projected from, in order of preference:
  1. finished jobs of the same kind (scale, task, method, network, variant, data source, precision
     and number of runs; ``_kind``): their Snakemake benchmark files
     (results/benchmarks/<scale>/train/<job>.tsv) give CPU seconds per run-step, which include
     those jobs' own evaluation and early stop; the median of those that ran on this machine's CPU
     (family and model, from the runs' meta.json) when there are any, else of all of them;
  2. results/bench/bench.json (bench/run.py): the update's ms per seed-step of that method and
     network (ensemble rate for a job of several runs, the single-run rate for one), plus its
     evaluations at the measured env-steps/s of the task, at full episode length unless finished
     runs of the same task and method recorded how many env steps their evaluations took;
  3. nothing: the job is counted as unknown and said so.
With ``--time-here`` each kind of job's update is first timed on this machine, on random batches of
the job's shapes and its threads (``ipl.update_timing``; a few seconds per kind, no dataset needed),
and its evaluations added from bench.json: the projection for this CPU. Where the largest ``--cores``
packs several jobs side by side, the update is timed with as many copies of it stepping at once in
other processes (one-thread jobs on two cores run at the solo rate each on some machines, at half of
it on others). A job whose environment's sizes are only in files that are not here falls back to the
order above.
Jobs that train on several threads (``--config threads=N``) are projected from a finished job of the
kind that ran on as many threads (its wall-clock and CPU time); before one has, from the one-thread
rate, with no speed-up assumed. The wall-clock then packs ``cores // threads`` jobs side by side.
The Snakefile prints the same projection for the jobs it is about to run (``onstart``).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from dataclasses import dataclass
from pathlib import Path

import yaml

from ipl.config import ConfigError, deep_merge
from ipl.plan import Job, plan_jobs, scale_schedule, suite_of
from ipl.utils import cpu_description

# Which experiments' runs a target is made of (as in workflow/rules/*.smk).
TARGET_EXPERIMENTS = {
    "table6": ["table6"], "table2": ["table2"], "fig5": ["table2"], "controls": ["controls"],
    "fig6_lambda": ["fig6_lambda"], "fig6_reward_steps": ["fig6_reward_steps"],
    "fig6_metaworld": ["fig6_lambda", "fig6_reward_steps"],
    "fig6": ["fig6_lambda", "fig6_reward_steps", "fig6_d4rl_lambda", "fig6_d4rl_reward_steps"],
    "fig6_d4rl_lambda": ["fig6_d4rl_lambda"], "fig6_d4rl_reward_steps": ["fig6_d4rl_reward_steps"],
    "fig3": ["fig3"], "fig4": ["fig4"], "table1": ["fig3", "fig4"], "table1_d4rl": ["fig3"],
    "table1_robomimic": ["fig4"], "all": ["table2", "table6", "controls", "fig6_lambda", "fig6_reward_steps"],
    "benchmark_track": ["fig3", "fig4", "fig6_d4rl_lambda", "fig6_d4rl_reward_steps"],
    "precision_check": ["precision_check"],
}


@dataclass
class JobEstimate:
    name: str
    runs: int
    cpu_seconds: float | None  # None: no rate known for this job
    source: str
    wall_seconds: float | None = None  # on its threads; None: the same as cpu_seconds (one thread)


def target_experiments(config: dict, target: str) -> list[str]:
    """results/table6.csv, results/quick/fig5.png, results/curves/table2.csv or a rule name -> experiments."""
    path = Path(target)
    if path.parent.name == "curves":
        if path.stem not in config["experiments"]:
            raise ConfigError(f"target '{target}': no experiment '{path.stem}' in the config")
        return [path.stem]
    if path.stem in TARGET_EXPERIMENTS:
        return [e for e in TARGET_EXPERIMENTS[path.stem] if e in config["experiments"]]
    raise ConfigError(f"target '{target}' is not a training artifact (known: {', '.join(sorted(TARGET_EXPERIMENTS))})")


def _finished(run_dir: str, root: Path) -> bool:
    return (root / run_dir / "curve.csv").is_file() and (root / run_dir / "meta.json").is_file()


def _read_benchmark(path: Path, column: str = "cpu_time") -> float | None:
    """CPU seconds of a Snakemake benchmark file (its cpu_time column; ``s`` is its wall-clock)."""
    if not path.is_file():
        return None
    lines = path.read_text().splitlines()
    if len(lines) < 2:
        return None
    row = dict(zip(lines[0].split("\t"), lines[1].split("\t")))
    try:
        return float(row[column])
    except (KeyError, ValueError):
        return None


def _first_meta(job: Job, root: Path) -> dict:
    """meta.json of the job's first run ({} when it is missing or unreadable)."""
    try:
        return json.loads((root / job.runs[0].run_dir / "meta.json").read_text())
    except (OSError, ValueError):
        return {}


def _job_threads(meta: dict) -> int:
    """The torch threads a finished job trained on, from its first run's meta (one before the option existed)."""
    return int(meta.get("threads") or 1)


def _steps_benchmarked(meta: dict, steps: int) -> int:
    """Training steps the job's benchmark file covers, from its first run's meta: a job resumed from a
    checkpoint is benchmarked from the resume on (Snakemake times the invocation that finished it), so
    its earlier steps are not in it."""
    return max(0, steps - int(meta.get("resumed_from_step") or 0))


def _kind(job: Job) -> tuple:
    """What makes jobs cost alike per run-step: not the seed, query size or swept value, but the
    variant (the official one has two IPL-AWAC critics), data source, precision (bf16 3x256 updates
    take half the time) and how many runs train together (an ensemble is cheaper per run)."""
    first = job.runs[0]
    return (first.scale, first.task, first.method, first.arch, first.variant, first.data_source,
            first.precision, len(job.runs))


def _cpu_of(meta: dict) -> tuple[str, str] | None:
    """(family, model) of the CPU a run trained on, from its meta.json (None before runs recorded it)."""
    machine = meta.get("machine") or {}
    if machine.get("cpu_family") and machine.get("cpu_model_number"):
        return str(machine["cpu_family"]), str(machine["cpu_model_number"])
    return None


def this_cpu() -> tuple[str, str] | None:
    """(family, model) of the CPU this process runs on (None off Linux)."""
    try:
        described = cpu_description(Path("/proc/cpuinfo").read_text())
    except OSError:
        return None
    return _cpu_of({"machine": described})


@dataclass
class MeasuredRate:
    cpu: tuple[str, str] | None  # the CPU (family, model) the job ran on
    cpu_seconds: float  # per run-step
    wall_seconds: float | None  # per run-step


class CostModel:
    """Rates measured on this machine: finished jobs' benchmark files, bench.json and run metas.
    ``cpu`` (family, model) is the CPU to project for, by default this one: jobs of a kind that ran
    on it are preferred to those that ran elsewhere (a CPU generation can halve a job's time)."""

    def __init__(self, config: dict, scale: str, root: Path, cpu: tuple[str, str] | None = None,
                 time_here: bool = False, side_by_side: int = 1):
        self.config, self.scale, self.root = config, scale, root
        self.time_here = time_here  # time each kind's update on this machine (ipl.update_timing) first
        self.side_by_side = side_by_side  # jobs stepping at once while one is timed here
        self.timed_here: dict[tuple, float | None] = {}  # (kind, threads) -> seconds per job step
        self.cpu = this_cpu() if cpu is None else cpu
        bench = root / "results" / "bench" / "bench.json"
        self.bench = json.loads(bench.read_text()) if bench.is_file() else None
        self.threads = int(config.get("threads", 1))  # of the jobs to project
        self.measured: dict[tuple, list[MeasuredRate]] = {}  # (kind, threads) -> finished jobs' rates
        self.eval_fraction: dict[tuple, float] = {}  # (task, method) -> evaluated env steps / full length
        for job in plan_jobs(config, scale):
            if all(_finished(r.run_dir, root) for r in job.runs):
                benchmark = root / f"results/benchmarks/{scale}/train/{job.name}.tsv"
                cpu, wall = _read_benchmark(benchmark), _read_benchmark(benchmark, "s")
                meta = _first_meta(job, root)  # read once: threads, resume step and CPU all come from it
                steps = _steps_benchmarked(meta, self._schedule(job)["steps"])
                key = (_kind(job), _job_threads(meta))
                if cpu and steps:
                    per_step = len(job.runs) * steps
                    self.measured.setdefault(key, []).append(
                        MeasuredRate(_cpu_of(meta), cpu / per_step, wall / per_step if wall else None))
                self._learn_eval_fraction(job)

    def _rate(self, key: tuple) -> tuple[float, float | None, str]:
        """Median CPU and wall-clock seconds per run-step of the finished jobs of ``key``: of those that
        ran on this CPU when there are any, else of all; and which those were, for the estimate's source."""
        rates = self.measured[key]
        here = [r for r in rates if self.cpu is not None and r.cpu == self.cpu]
        chosen = here or rates
        walls = [r.wall_seconds for r in chosen if r.wall_seconds is not None]
        where = (f", on this CPU (family {self.cpu[0]} model {self.cpu[1]})" if here
                 else ", on other CPUs" if any(r.cpu for r in rates) else "")
        source = f"measured job{'s' if len(chosen) > 1 else ''} of the same kind ({len(chosen)}{where})"
        return (float(statistics.median(r.cpu_seconds for r in chosen)),
                float(statistics.median(walls)) if walls else None, source)

    def _bench_cpu(self) -> str:
        """Which CPU bench.json was timed on, set against this one: a CPU generation can halve a job's time."""
        timed_on = _cpu_of(self.bench or {})
        if timed_on is None:
            return " (its CPU not recorded)"
        if timed_on == self.cpu:
            return " (timed on this CPU)"
        return f" (timed on another CPU: family {timed_on[0]} model {timed_on[1]})"

    def _schedule(self, job: Job) -> dict:
        return scale_schedule(self.config, self.scale, suite_of(job.runs[0].hparams))

    def _full_eval_steps(self, job: Job) -> int:
        """Env steps of every evaluation of one run at full episode length."""
        spec = self._schedule(job)
        evaluations = spec["steps"] // spec["eval_every"] + 1
        return evaluations * spec["eval_episodes"] * spec.get("max_episode_steps", 1000)

    def _learn_eval_fraction(self, job: Job) -> None:
        first = job.runs[0]
        for run in job.runs:
            meta = json.loads((self.root / run.run_dir / "meta.json").read_text())
            if meta.get("eval_env_steps"):
                # One ensemble job records the env steps of all its runs together.
                fraction = meta["eval_env_steps"] / (self._full_eval_steps(job) * meta.get("ensemble_members", 1))
                self.eval_fraction.setdefault((first.task, first.method), min(fraction, 1.0))
                return

    def _update_ms(self, method: str, arch: str, members: int) -> float | None:
        # The ensemble size nearest the job's, of those bench.json timed (a wider ensemble is cheaper per run).
        rows = sorted((self.bench or {}).get("updates", []) + (self.bench or {}).get("updates_wide", []),
                      key=lambda u: abs(u.get("members", members) - members))
        exact = [u for u in rows if u["method"] == method and u["arch"] == arch]
        same_arch = [u for u in rows if u["arch"] == arch]
        # Oracle and zero-reward IQL run MR's IQL step without its reward model: MR's rate bounds them.
        row = (exact or [u for u in same_arch if u["method"] == "mr_iql"] or same_arch or [None])[0]
        if row is None:
            return None
        return row["naive_ms_per_seed_step"] if members == 1 else row["ensemble_ms_per_seed_step"]

    def _eval_seconds(self, job: Job) -> float | None:
        """The job's evaluations from bench.json's env-steps/s of the task, at the fraction of full
        episode length that finished runs of the task and method measured (full length without)."""
        evaluation = ((self.bench or {}).get("evaluation") or {}).get(job.runs[0].task)
        if evaluation is None:
            return None
        fraction = self.eval_fraction.get((job.runs[0].task, job.runs[0].method), 1.0)
        return len(job.runs) * self._full_eval_steps(job) * fraction / evaluation["evaluator_env_steps_per_s"]

    def _estimate_timed_here(self, job: Job) -> JobEstimate | None:
        from ipl.update_timing import time_job_update

        key = (_kind(job), self.threads)
        if key not in self.timed_here:
            self.timed_here[key] = time_job_update(job, self.threads, side_by_side=self.side_by_side)
        step_seconds = self.timed_here[key]
        if step_seconds is None:
            return None
        eval_seconds = self._eval_seconds(job)
        wall = step_seconds * self._schedule(job)["steps"] + (eval_seconds or 0.0)
        source = (f"its update timed here on {self.threads} thread{'s' if self.threads > 1 else ''}"
                  + (f", {self.side_by_side} jobs side by side" if self.side_by_side > 1 else "")
                  + (", evaluation from bench.json" if eval_seconds is not None else ", without its evaluation"))
        # A job holds its threads' cores for its whole wall-clock: that is its CPU time here.
        return JobEstimate(job.name, len(job.runs), wall * self.threads, source, wall if self.threads > 1 else None)

    def estimate(self, job: Job, use_measured: bool = True) -> JobEstimate:
        """The job's CPU seconds; ``use_measured=False`` projects from bench.json alone (what the
        README's cost table said before any job of the kind had run)."""
        runs = len(job.runs)
        steps = self._schedule(job)["steps"]
        if use_measured and self.time_here:
            timed = self._estimate_timed_here(job)
            if timed is not None:
                return timed
        threads = self.threads if use_measured else 1
        key = (_kind(job), threads)
        if use_measured and key in self.measured:
            cpu_rate, wall_rate, source = self._rate(key)
            if threads == 1:
                return JobEstimate(job.name, runs, cpu_rate * runs * steps, source)
            wall = (wall_rate if wall_rate is not None else cpu_rate) * runs * steps
            return JobEstimate(job.name, runs, cpu_rate * runs * steps, f"{source}, on {threads} threads", wall)
        if use_measured and (_kind(job), 1) in self.measured:  # no speed-up from more threads assumed
            cpu_rate, _, source = self._rate((_kind(job), 1))
            return JobEstimate(job.name, runs, cpu_rate * runs * steps, f"{source}, on one thread")
        first = job.runs[0]
        update_ms = self._update_ms(first.method, first.arch, runs)
        eval_seconds = self._eval_seconds(job)
        if update_ms is None or eval_seconds is None:
            return JobEstimate(job.name, runs, None, "no measured rate")
        fraction = self.eval_fraction.get((first.task, first.method), 1.0)
        source = ("bench.json" + self._bench_cpu()
                  + (f", evaluation at {100 * fraction:.0f}% of full length (measured)" if fraction < 1 else ""))
        return JobEstimate(job.name, runs, runs * steps * update_ms / 1000 + eval_seconds, source)


def measured_against_projection(config: dict, scale: str, root: Path, experiment: str) -> list[dict]:
    """Per task, method and network of an experiment: its finished jobs' measured CPU seconds (their
    Snakemake benchmark files) against what bench.json projected for the same jobs."""
    from ipl.plan import experiment_runs

    model = CostModel(config, scale, root)
    wanted = {r.run_dir for r in experiment_runs(config, experiment, scale)}
    rows: dict[tuple, dict] = {}
    for job in plan_jobs(config, scale):
        if not any(r.run_dir in wanted for r in job.runs) or not all(_finished(r.run_dir, root) for r in job.runs):
            continue
        measured = _read_benchmark(root / f"results/benchmarks/{scale}/train/{job.name}.tsv")
        projected = model.estimate(job, use_measured=False).cpu_seconds
        if measured is None:
            continue
        first = job.runs[0]
        meta = _first_meta(job, root)
        threads = _job_threads(meta)  # a job on more threads spends more CPU time: its own row
        row = rows.setdefault((first.task, first.method, first.arch, threads), {
            "task": first.task, "method": first.method, "arch": first.arch, "threads": threads, "jobs": 0, "runs": 0,
            "measured_cpu_seconds": 0.0, "projected_cpu_seconds": 0.0, "unprojected_jobs": 0, "resumed_jobs": 0})
        steps = model._schedule(job)["steps"]
        benchmarked = _steps_benchmarked(meta, steps)
        row["jobs"] += 1
        row["runs"] += len(job.runs)
        row["resumed_jobs"] += benchmarked < steps
        row["measured_cpu_seconds"] += measured
        if projected is None:
            row["unprojected_jobs"] += 1
        else:  # a resumed job is set against the projection of the part its benchmark file timed
            row["projected_cpu_seconds"] += projected * benchmarked / steps
    return list(rows.values())


def wall_clock_seconds(job_seconds: list[float], cores: int, threads: int = 1) -> float:
    """Longest-job-first on ``cores // threads`` workers (each job takes ``threads`` cores)."""
    workers = [0.0] * max(1, cores // max(1, threads))
    for seconds in sorted(job_seconds, reverse=True):
        workers[workers.index(min(workers))] += seconds
    return max(workers)


def project(config: dict, jobs: list[Job], root: Path, time_here: bool = False, cores: int = 1) -> dict:
    """The jobs' projected cost; with ``time_here``, each kind's update is timed with as many jobs
    side by side as ``cores`` packs (at most the number of jobs)."""
    scale = jobs[0].runs[0].scale if jobs else config["scale"]
    threads = int(config.get("threads", 1))
    side_by_side = max(1, min(cores // max(1, threads), len(jobs)))
    model = CostModel(config, scale, root, time_here=time_here, side_by_side=side_by_side)
    estimates = [model.estimate(j) for j in jobs]
    known = [e.cpu_seconds for e in estimates if e.cpu_seconds is not None]
    walls = [e.cpu_seconds if e.wall_seconds is None else e.wall_seconds for e in estimates if e.cpu_seconds is not None]
    timed = {_kind_label(kind): seconds for (kind, _), seconds in model.timed_here.items() if seconds is not None}
    return {"scale": scale, "jobs": len(jobs), "runs": sum(e.runs for e in estimates), "estimates": estimates,
            "cpu_seconds": sum(known), "unknown_jobs": sum(e.cpu_seconds is None for e in estimates),
            "known_seconds": walls, "threads": model.threads, "timed_here": timed, "side_by_side": side_by_side}


def _kind_label(kind: tuple) -> str:
    """e.g. "drawer-open-v3 mr_iql 3x256 fp32, 1 run per job" for a ``_kind`` key."""
    _, task, method, arch, variant, data_source, precision, runs = kind
    extra = "".join(f", {v}" for v, default in ((variant, "paper"), (data_source, "regenerated")) if v != default)
    return f"{task} {method} {arch} {precision}{extra}, {runs} run{'s' if runs > 1 else ''} per job"


def pending_jobs(config: dict, experiments: list[str], root: Path) -> list[Job]:
    """Training jobs of these experiments with at least one unfinished run."""
    from ipl.plan import experiment_runs

    wanted = {r.run_dir for e in experiments for r in experiment_runs(config, e, config["scale"])}
    finished = lambda run: _finished(run.run_dir, root)  # noqa: E731 (as the workflow plans them)
    return [j for j in plan_jobs(config, config["scale"], finished=finished) if any(r.run_dir in wanted for r in j.runs)]


def hours(seconds: float) -> str:
    whole, minutes = divmod(int(round(seconds / 60)), 60)  # rounded once: 59.9 min is "1 h 00 min"
    return f"{whole} h {minutes:02d} min"


def describe(projection: dict, cores: list[int], label: str) -> str:
    if not projection["jobs"]:
        return f"{label}: nothing to train (every run is finished)"
    sources = sorted({e.source for e in projection["estimates"]})
    lines = [f"{label}: {projection['runs']} runs to train in {projection['jobs']} jobs at scale "
             f"'{projection['scale']}': {projection['cpu_seconds'] / 3600:.1f} CPU-hours projected ({'; '.join(sources)})"]
    threads = projection.get("threads", 1)
    per_job = f" ({threads} threads per job)" if threads > 1 else ""
    for n in cores:
        wall = wall_clock_seconds(projection["known_seconds"], n, threads)
        lines.append(f"  wall-clock with --cores {n}{per_job}: {hours(wall)}")
    if projection["known_seconds"]:  # what a scheduler's time limit (or a working sitting) must fit
        lines.append(f"  longest job: {hours(max(projection['known_seconds']))} wall-clock{per_job}")
    beside = projection.get("side_by_side", 1)
    for kind, seconds in sorted(projection.get("timed_here", {}).items()):
        lines.append(f"  timed here: {kind}: {1000 * seconds:.1f} ms per update step"
                     + (f" (each of {beside} jobs side by side)" if beside > 1 else ""))
    if projection["unknown_jobs"]:
        lines.append(f"  {projection['unknown_jobs']} jobs have no measured rate and are not counted "
                     "(run bench/run.py, or finish one job of that kind)")
    return "\n".join(lines)


def _parse_settings(items: list[str]) -> dict:
    settings = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep:
            raise ConfigError(f"--config '{item}': expected KEY=VALUE")
        settings[key] = yaml.safe_load(value)
    return settings


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="ipl cost", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("targets", nargs="+", help="e.g. results/table6.csv results/fig5.png")
    parser.add_argument("--config", nargs="*", default=[], metavar="KEY=VALUE", help="as Snakemake's --config")
    parser.add_argument("--configfile", default="config/config.yaml")
    parser.add_argument("--cores", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--root", type=Path, default=Path("."))
    parser.add_argument("--time-here", action="store_true",
                        help="time each kind of job's update on this machine first (a few seconds each, "
                             "no dataset needed): a projection for this CPU, not the CPUs the finished jobs ran on")
    args = parser.parse_args(argv)
    try:
        config = deep_merge(yaml.safe_load((args.root / args.configfile).read_text()), _parse_settings(args.config))
        if config["scale"] not in config["scales"]:
            raise ConfigError(f"config key 'scale': '{config['scale']}' is not defined (allowed: {', '.join(config['scales'])})")
        experiments = list(dict.fromkeys(e for t in args.targets for e in target_experiments(config, t)))
        projection = project(config, pending_jobs(config, experiments, args.root), args.root,
                             time_here=args.time_here, cores=max(args.cores))
    except ConfigError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    print(describe(projection, args.cores, " ".join(args.targets)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
