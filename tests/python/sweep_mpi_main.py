"""The sweep of test_sweep.py on MPI: run as
    mpiexec -n 3 python3 -m mpi4py.futures sweep_mpi_main.py OUT.json
Rank 0 runs main(); the other ranks are the MPIPoolExecutor's workers, which import this file
as __worker__ (hence the guard)."""

import json
import sys

from mpi4py.futures import MPIPoolExecutor

import ancf
from sweep_cases import BASE, PARAMETERS


def main(path):
    with MPIPoolExecutor() as executor:
        rows = ancf.sweep(BASE, PARAMETERS, executor=executor, progress=False)
    with open(path, "w") as f:
        json.dump(list(rows), f)  # JSON keeps every bit of a double (shortest round-trip repr)


if __name__ == "__main__":
    main(sys.argv[1])
