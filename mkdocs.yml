# The results site. Built by the DAG: `snakemake --cores 2 site` renders workflow/templates into
# site/ (the sources, docs_dir) and runs `mkdocs build --strict` into site_html/ (the HTML).
# Offline and private: no CDN fonts or scripts, no plugin that fetches, relative links.
site_name: "IPL reproduction: paper versus ours"
site_description: Inverse Preference Learning (Hejna & Sadigh, NeurIPS 2023), reproduced cell by cell
docs_dir: site
site_dir: site_html
use_directory_urls: false   # page.html links work from file:// as well as from a server
theme:
  name: material
  font: false               # system fonts; the default loads Google Fonts
  features:
    - navigation.sections
plugins:
  - search                  # local lunr index, no network
extra:
  generator: false          # drop the "Made with Material" footer link
extra_css:
  - assets/extra.css
markdown_extensions:
  - admonition
  - pymdownx.details         # collapsible notes (??? info)
  - attr_list
  - tables
  - toc:
      permalink: true
validation:
  nav:
    omitted_files: warn
    not_found: warn
  links:
    not_found: warn
    absolute_links: warn
    unrecognized_links: warn
nav:
  - Home: index.md
  - Tables:
      - Table 1 (D4RL, RoboMimic): tables/table1.md
      - Table 2 (data scaling): tables/table2.md
      - Table 6 (parameter efficiency): tables/table6.md
      - Controls (not in the paper): tables/controls.md
      - Precision check, fp32 vs bf16 (not in the paper): checks/precision.md
  - Figures:
      - Figure 3 (D4RL): figures/fig3.md
      - Figure 4 (RoboMimic): figures/fig4.md
      - Figure 5 (data scaling): figures/fig5.md
      - Figure 6 (ablations): figures/fig6.md
      - Figure 6 (MetaWorld panels): figures/fig6_metaworld.md
  - Hyperparameters:
      - Table 4 (D4RL, RoboMimic): hyperparameters/table4.md
      - Table 5 (MetaWorld): hyperparameters/table5.md
      - Paper versus official code: official-code.md
  - Provenance: provenance.md
