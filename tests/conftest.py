import os

# One numba thread per process, as in the workers.
os.environ.setdefault("NUMBA_NUM_THREADS", "1")
