"""The results site: everything under results/ turned into mkdocs-material page sources.

``render_site`` reads the tables, figures, pictures, curves, run folders (``meta.json``,
``config.yaml``) and Snakemake benchmark files that the pipeline wrote, and renders the jinja2
templates in ``workflow/templates`` into a docs folder; ``mkdocs build --strict`` then turns that into
HTML. It never trains or aggregates: a missing result is shown as "not yet" with the command that
makes it, and, for the benchmark track (D4RL / RoboMimic), with the external files that were not on
the machine that built the site and where they come from (``ipl/data/external_files.yaml``).

The work is split by responsibility; this module keeps the names the workflow and tests import:

- ``artifacts``: the catalogue of artifacts and pictures, and where each scale keeps its files;
- ``evidence``: what the pipeline left (runs, jobs, benchmark files, tables, external files);
- ``status``: each artifact's status-matrix row (scale, runs, cost, state);
- ``format``: how values are written on the pages;
- ``hyperparameters``, ``provenance``: the data of those pages;
- ``pages``: the rendering, one function per page.
"""

from .artifacts import (  # noqa: F401
    ABLATIONS,
    ARTIFACT_BY_ID,
    ARTIFACTS,
    FIGURE_CURVES,
    FIGURES,
    PICTURES,
    RESULT_TABLES,
    SCALE_FREE,
    Artifact,
    Picture,
    at_scale,
    result_files,
    scale_order,
)
from .evidence import (  # noqa: F401
    EXTERNAL_REGISTRY,
    Evidence,
    best_located,
    data_benchmark_path,
    load_external_registry,
    missing_data,
    resources_dir,
)
from .format import MISSING, fmt, fmt_hours, fmt_pm, fmt_signed, fmt_steps, method_label, short_rev  # noqa: F401
from .pages import environment, render_site  # noqa: F401
from .status import artifact_scale, artifact_status, run_protocol, scale_description  # noqa: F401
