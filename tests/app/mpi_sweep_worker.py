"""Run the test sweep (grid + bad point) under MPI: ``mpirun -n 2 python -m tests.app.mpi_sweep_worker CASES.sql`` (from the checkout)."""
import sys

from tests.app.doe_models import doe_definition, grid_with_bad_point
from aeroelastic_components.app.doe_driver import run_sweep
from openmdao.utils.mpi import MPI

if __name__ == "__main__":
    if MPI is None:
        sys.exit("mpi_sweep_worker: OpenMDAO sees no MPI (mpi4py/petsc4py missing or not under mpirun)")
    run_sweep(doe_definition(), grid_with_bad_point(), recorder_path=sys.argv[1], run_parallel=True)
