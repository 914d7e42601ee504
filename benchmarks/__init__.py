"""Time-against-error benchmarks of geom and its peers (see docs/benchmarks.md).

Importing the package pins numpy's BLAS to one thread before numpy loads: after a BLAS
call (the families' rotations) OpenBLAS keeps its worker threads spinning, and on a
2-core machine they took about a tenth of the CPU from whichever engine ran next
(``perf record`` showed ``blas_thread_server`` at 9% of a geom run). No engine uses BLAS.
"""

import os

for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")
