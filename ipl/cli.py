"""Command line: ``python -m ipl <command>`` (also installed as ``ipl``).

  make-data   generate a MetaWorld dataset (rollouts + preference pool) per the paper's Appendix C
  check-data  load a dataset file with every check, print a summary
  config      print the resolved run config (what ``train`` would run)
  train       train one run (or several as one ensemble) into run folders; resumes from a checkpoint
  fetch       download an external file (D4RL, RoboMimic, Preference Transformer labels) into the
              resources folder and check its SHA-256 (ipl/data/external_files.yaml)
  cost        projected CPU-hours and wall-clock of a target before running it (ipl/cost.py)
  replay      retrain one published run from its own config.yaml and compare curves (ipl/replay.py)
"""

from __future__ import annotations

import argparse
import json
import signal
import sys
from pathlib import Path

import yaml


def _add_run_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--hparams", default="metaworld", help="hyperparameter file: a name in ipl/configs or a path")
    p.add_argument("--method", required=True)
    p.add_argument("--variant", default="paper", help="'paper' (default) or a variant of the file, e.g. 'official'")
    p.add_argument("--task", required=True, help="MetaWorld v3 task, e.g. drawer-open-v3")
    p.add_argument("--dataset", required=True, help="dataset file made by make-data")
    p.add_argument("--seed", type=int, nargs="+", default=[1], help="one seed, or several to train as one ensemble")
    p.add_argument("--query-size", type=int, nargs="+", default=None,
                   help="preference queries per run (one value, or one per seed); default: the config's")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a config value, e.g. --set algo.lam=2 --set network.hidden=[64,64]")


def _run_configs(args) -> list[dict]:
    from ipl.config import ConfigError, build_run_configs, parse_overrides

    query_sizes = args.query_size or [None]
    if len(query_sizes) == 1:
        query_sizes = query_sizes * len(args.seed)
    if len(query_sizes) != len(args.seed):
        raise ConfigError(f"--query-size needs one value or one per seed ({len(args.seed)}), got {len(query_sizes)}")
    return build_run_configs(args.hparams, args.method, task=args.task, dataset=args.dataset, seeds=args.seed,
                             query_sizes=query_sizes, variant=args.variant, overrides=parse_overrides(args.overrides))


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["cost"]:  # its own parser: targets and Snakemake-style --config KEY=VALUE
        from ipl.cost import main as cost_main

        return cost_main(argv[1:])
    if argv[:1] == ["replay"]:
        from ipl.replay import main as replay_main

        return replay_main(argv[1:])
    parser = argparse.ArgumentParser(prog="ipl", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("make-data", help="generate a MetaWorld dataset")
    p.add_argument("--task", required=True)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", required=True)
    p.add_argument("--episodes-per-block", type=int, default=100)
    p.add_argument("--episode-length", type=int, default=500)
    p.add_argument("--pool-size", type=int, default=10000)
    p.add_argument("--segment-length", type=int, default=25)
    p.add_argument("--label-discount", type=float, default=1.0)
    p.add_argument("--no-progress", action="store_true")

    p = sub.add_parser("check-data", help="load a dataset with all checks and summarise it")
    p.add_argument("path")

    p = sub.add_parser("config", help="print the resolved run config")
    _add_run_arguments(p)

    p = sub.add_parser("train", help="train into --out (resumes from its checkpoint)")
    _add_run_arguments(p)
    p.add_argument("--out", required=True, nargs="+", help="run folder (one per seed)")
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("--threads", type=_positive_int, default=None,
                   help="torch threads (default 1): 2 lets one large-network run use both cores of a "
                        "machine; recorded in meta.json, not in the run's config")

    from ipl.data.fetch import add_fetch_arguments

    p = sub.add_parser("fetch", help="download and verify external files into the resources folder")
    add_fetch_arguments(p)
    p.add_argument("--no-download", action="store_true", help="only verify files already in the resources folder")
    p.add_argument("--record", default=None, help="write '<sha256>  <relpath>' of the verified file(s) here")

    args = parser.parse_args(argv)
    from ipl.config import ConfigError
    from ipl.data.errors import DatasetError

    try:
        if args.command == "fetch":
            return _fetch(args)
        if args.command == "make-data":
            from ipl.data.metaworld_offline import generate_metaworld_dataset

            path = generate_metaworld_dataset(
                args.task, args.seed, args.out, episodes_per_block=args.episodes_per_block,
                episode_length=args.episode_length, pool_size=args.pool_size,
                segment_length=args.segment_length, label_discount=args.label_discount,
                progress=not args.no_progress,
            )
            print(path)
        elif args.command == "check-data":
            from ipl.data.metaworld_offline import load_metaworld_dataset

            dataset = load_metaworld_dataset(args.path)
            summary = {
                "path": args.path,
                "steps": int(len(dataset.rewards)),
                "episodes": int(len(dataset.episode_starts)),
                "preference_pool": int(len(dataset.preference_labels)),
                "attrs": {k: (v.item() if hasattr(v, "item") else v) for k, v in dataset.attrs.items()},
            }
            print(json.dumps(summary, indent=2, default=str))
        elif args.command == "config":
            for config in _run_configs(args):
                print(yaml.safe_dump(config, sort_keys=False))
        elif args.command == "train":
            from ipl.train import TrainingInterrupted, train_runs

            configs = _run_configs(args)
            if len(args.out) != len(configs):
                parser.error(f"--out needs one folder per seed ({len(configs)}), got {len(args.out)}")
            # A scheduler's SIGTERM (SLURM cancel or time limit) ends the job like Ctrl-C does.
            signal.signal(signal.SIGTERM, _raise_keyboard_interrupt)
            try:
                for curve in train_runs(configs, args.out, progress=not args.no_progress, threads=args.threads):
                    print(curve)
            except TrainingInterrupted as stop:
                print(f"ipl train: {stop}", file=sys.stderr)
                return 130
    except (ConfigError, DatasetError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    return 0


def _positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be 1 or more, got {value}")
    return value


def _raise_keyboard_interrupt(signum, frame):
    raise KeyboardInterrupt


def _fetch(args) -> int:
    from ipl.data.fetch import run_fetch, verify_file
    from ipl.utils import atomic_write_text

    if not args.no_download and run_fetch(args) != 0:
        return 1
    lines = []
    for relpath in args.relpaths:  # run_fetch verified them already; this reads the digest
        digest = verify_file(relpath, args.resources, allow_unpinned=args.allow_unpinned)
        lines.append(f"{digest}  {relpath}")
        print(f"verified  {relpath}  {digest}")
    if args.record:
        Path(args.record).parent.mkdir(parents=True, exist_ok=True)
        atomic_write_text(Path(args.record), "\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
