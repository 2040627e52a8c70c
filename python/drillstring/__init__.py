"""drillstring: static equilibrium and Campbell diagram of a drill string in a 3D well.

The Python face of the Rust program: a case is read and validated by the same code as
the CLI's, and :func:`run` calls the very function the CLI calls, so its tables are the
CLI's files, to the last digit written.

>>> import drillstring
>>> case = drillstring.Case.from_file("cases/paper_s_well.toml")
>>> result = drillstring.run(case.replace({"loads": {"wob": 80e3}}), "static")
>>> result.summary["hook_load"]                                   # doctest: +SKIP
>>> result.static_nodes.head()                                    # doctest: +SKIP

Design studies (many independent cases, serially, on local processes or on a Dask
cluster) are run by :func:`study`.
"""

from ._native import CaseError, DrillstringError, SolverError
from .case import Case
from .result import Result, run
from .study import study

__all__ = [
    "Case",
    "CaseError",
    "DrillstringError",
    "Result",
    "SolverError",
    "run",
    "study",
]
__version__ = "0.1.0"
