# Shared helpers: the experiment plan comes from ipl.plan, which reads only the config.
import json
import shlex
import sys

from ipl.config import ConfigError
from ipl.plan import dataset_path, experiment_records, plan_jobs, validate_plan

SCALE = config["scale"]
if SCALE not in config["scales"]:
    raise ValueError(f"config key 'scale': '{SCALE}' is not defined (allowed: {', '.join(config['scales'])})")
try:
    validate_plan(config)
except ConfigError as error:
    raise ValueError(f"invalid config: {error}") from None

# Jobs run with the interpreter that runs Snakemake, so an un-activated venv still works.
PYTHON = shlex.quote(sys.executable)
TRAIN_JOBS = plan_jobs(config, SCALE)
SCALE_SPEC = config["scales"][SCALE]


def curves_of(experiment):
    return [record["path"] for record in experiment_records(config, experiment, SCALE)]


def records_json(experiment):
    return json.dumps(experiment_records(config, experiment, SCALE))
