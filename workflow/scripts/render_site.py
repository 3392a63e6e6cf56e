"""Snakemake script: results/ -> mkdocs page sources in the docs folder (ipl.site.render)."""

import sys
from pathlib import Path

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (snakemake is injected)

from ipl.site.render import render_site

pages = render_site(
    root=Path.cwd(),
    config=snakemake.config,  # noqa: F821
    templates=Path(snakemake.params.templates),  # noqa: F821
    out_dir=Path(snakemake.output.docs),  # noqa: F821
    discrepancies=Path(snakemake.input.discrepancies),  # noqa: F821
)
print(f"rendered {len(pages)} pages into {snakemake.output.docs}", file=sys.stderr)  # noqa: F821
