"""hhv from Python: the C++ engine's vehicles, cycles, DP and practical EMS runs, design sweeps,
driveline vibration, and the generic DP engine on a vectorized NumPy model (docs/python.md).

Every function runs the same library code as the `hhv` command of the same name, with the
command's flags as keyword options in snake case (``--grid-pressure 41`` is ``grid_pressure=41``);
each result's ``summary`` has the keys and values of the command's ``--json``, its arrays are
NumPy arrays with their units in their names (``speed_kmh``) or in ``units``, and ``to_hdf5(path)``
writes the command's result file. Bad input raises ``InputError``, an infeasible run
``InfeasibleError``, each with the command's one-line message. Long calls release the GIL.
"""
from ._hhv import (  # noqa: F401  (the package's API)
    CompareResult,
    Cycle,
    InfeasibleError,
    InputError,
    ModalResult,
    QuarterCarResult,
    RunResult,
    SweepResult,
    Vehicle,
    __version__,
    compare,
    dp,
    dp_solve,
    git_commit,
    modal,
    quarter_car,
    simulate,
    sweep,
)

__all__ = [
    "CompareResult", "Cycle", "InfeasibleError", "InputError", "ModalResult", "QuarterCarResult",
    "RunResult", "SweepResult", "Vehicle", "compare", "dp", "dp_solve", "modal", "quarter_car",
    "simulate", "sweep",
]
