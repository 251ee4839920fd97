"""Experiments: trials and seeding, what-if repetitions, designs and resumable sweeps.

:mod:`.trials` (one realization, what-if tables and their summaries), :mod:`.design` (sweep
designs from TOML or Python, shipped designs by name; their checks in :mod:`.design_checks`),
:mod:`.od` (origin–destination matrices under uncertain obstacles), :mod:`.store` (the
resumable Parquet store), :mod:`.runner` (a design's trials, one process's
runner), :mod:`.backends` (serial, process-pool and Dask execution), :mod:`.sweep` (running a
design on a backend, reading its rows) and :mod:`.variants` (the RD variant study).
"""

from __future__ import annotations

from .backends import Execution
from .design import Design, Obstacles, load_design
from .estimate import estimate_sweep
from .od import ODOptions, ODResult, od_matrix
from .store import SweepStore
from .sweep import (
    BACKENDS,
    DEFAULT_CHUNK,
    SweepPool,
    SweepResult,
    TrialRunner,
    cell_composition,
    default_chunk_size,
    design_scenario,
    process_pool,
    read_sweep,
    run_chunk,
    run_sweep,
    sweep_summary,
)
from .trials import (
    Realization,
    iter_reps,
    realize,
    rep_row,
    summarize,
    traverse,
    trial_rng,
    what_if,
    wilson_interval,
)
from .variants import VARIANTS, VariantStudy, variant_design, variant_study, write_variant_study

__all__ = [
    "BACKENDS",
    "DEFAULT_CHUNK",
    "Design",
    "Execution",
    "ODOptions",
    "ODResult",
    "Obstacles",
    "Realization",
    "SweepPool",
    "SweepResult",
    "SweepStore",
    "TrialRunner",
    "VARIANTS",
    "VariantStudy",
    "cell_composition",
    "default_chunk_size",
    "design_scenario",
    "estimate_sweep",
    "iter_reps",
    "load_design",
    "od_matrix",
    "process_pool",
    "read_sweep",
    "realize",
    "rep_row",
    "run_chunk",
    "run_sweep",
    "summarize",
    "sweep_summary",
    "traverse",
    "trial_rng",
    "variant_design",
    "variant_study",
    "what_if",
    "wilson_interval",
    "write_variant_study",
]
