import pytest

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
