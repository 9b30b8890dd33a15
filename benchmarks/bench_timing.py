"""median_time: the benchmarks' timing of a call, the median wall time of several runs (a shared,
noisy machine: one run says little). Imported as ``bench_markdown`` is (the scripts' folder is
first on sys.path)."""
import statistics
import time


def median_time(fn, n=3):
    """Median wall time (s) of ``n`` calls of ``fn()``."""
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)
