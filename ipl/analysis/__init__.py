"""Analysis of training runs: long curve tables, per-cell statistics, result tables and figures.

``figures`` is not imported here so that table-only users do not pay for matplotlib/seaborn.
"""

from .curves import CurveError, load_curves, read_long_csv, write_long_csv
from .stats import (
    CELL_STAT_COLUMNS,
    IQMResult,
    PointStatistic,
    cell_table,
    final_statistic,
    iqm_with_ci,
    paper_statistic,
)
from .tables import (
    PAPER_RESULTS_CSV,
    ablation_table,
    controls_table,
    hyperparameter_table,
    hyperparameter_table_by_benchmark,
    load_paper_results,
    table2,
    table6,
    verdict,
    write_csv_atomic,
)

__all__ = [
    "CELL_STAT_COLUMNS",
    "PAPER_RESULTS_CSV",
    "CurveError",
    "IQMResult",
    "PointStatistic",
    "ablation_table",
    "cell_table",
    "controls_table",
    "final_statistic",
    "hyperparameter_table",
    "hyperparameter_table_by_benchmark",
    "iqm_with_ci",
    "load_curves",
    "load_paper_results",
    "paper_statistic",
    "read_long_csv",
    "table2",
    "table6",
    "verdict",
    "write_csv_atomic",
    "write_long_csv",
]
