import os

# One compute thread per test process: torch and the BLAS default to one per core, and with two test
# workers (or a training job on the other core) those threads spin against each other:
# test_ipl_implied_reward_learns_the_preference took 276 s with two threads and 22 s with one, beside a
# training job on the other core. Training jobs already run single-threaded (ipl/train.py). Set before
# torch or numpy is imported, and again below.
for _name in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

import pytest  # noqa: E402
import torch  # noqa: E402

torch.set_num_threads(1)

# Tiny MetaWorld data (4 blocks x 2 episodes x 60 steps) keeps the data tests fast.
TINY_METAWORLD_TASK = "button-press-v3"
TINY_METAWORLD_OPTIONS = dict(
    episodes_per_block=2, episode_length=60, pool_size=200, segment_length=25, progress=False
)


@pytest.fixture(scope="session")
def make_tiny_metaworld():
    """Generate a tiny dataset: make_tiny_metaworld(out_path, seed=0) -> path."""
    from ipl.data.metaworld_offline import generate_metaworld_dataset

    def make(out_path, seed=0):
        return generate_metaworld_dataset(
            TINY_METAWORLD_TASK, seed, out_path, **TINY_METAWORLD_OPTIONS
        )

    return make


@pytest.fixture(scope="session")
def tiny_metaworld_path(tmp_path_factory, make_tiny_metaworld):
    return make_tiny_metaworld(tmp_path_factory.mktemp("metaworld") / "tiny_seed0.h5")


@pytest.fixture(scope="session")
def tiny_metaworld(tiny_metaworld_path):
    from ipl.data.metaworld_offline import load_metaworld_dataset

    return load_metaworld_dataset(tiny_metaworld_path)


# Every smoke-scale artifact the DAG makes; the site tests and the end-to-end workflow test share one run.
SMOKE_TARGETS = (
    "results/table6.csv", "results/table2.csv", "results/controls.csv", "results/fig5.png", "results/fig6_metaworld.png",
    "results/fig6_lambda.csv", "results/fig6_reward_steps.csv", "results/table4.csv", "results/table5.csv",
)


@pytest.hookimpl(tryfirst=True)  # before pytest-xdist reads the groups
def pytest_collection_modifyitems(items):
    """Every test that uses the smoke DAG joins one xdist group, so under `--dist loadgroup` they all run
    in one worker and the DAG below runs once."""
    for item in items:
        if "smoke_workdir" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.xdist_group("smoke_dag"))


@pytest.fixture(scope="session")
def smoke_workdir(tmp_path_factory):
    """A temporary copy of the workflow in which the smoke DAG has run once (a few minutes on 2 cores)."""
    import shutil
    from pathlib import Path

    from test_workflow import snakemake, workdir_copy

    cwd = workdir_copy(tmp_path_factory.mktemp("smoke_dag"))
    shutil.copy(Path(__file__).resolve().parents[1] / "mkdocs.yml", cwd / "mkdocs.yml")  # for the site tests
    snakemake(cwd, "--cores", "2", *SMOKE_TARGETS, "--config", "scale=smoke")
    return cwd
