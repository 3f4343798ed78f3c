"""The cost of the Python layer: ``case.simulate()`` from Python against the same Rust call
timed inside Rust (``Case::simulate``), on the paper's case, in one process.

Run: ``target/python-venv/bin/python python/benches/overhead.py`` (after scripts/test, or
any environment where the package is installed). Prints the medians and the overhead.
"""

import statistics
import sys
import time

import smartbeam as sb


def median_python(case, repeats, history):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        case.simulate(history=history)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main(repeats=41):
    case = sb.paper_case()
    case.simulate()  # warm up
    print(f"paper case, {repeats} runs each, medians")
    for history in (False, True):
        rust = statistics.median(case._native._bench_simulate(repeats, history))
        python = median_python(case, repeats, history)
        label = "with history   " if history else "without history"
        print(
            f"  simulate {label}: Rust {rust * 1e3:8.3f} ms   Python {python * 1e3:8.3f} ms   "
            f"overhead {100 * (python / rust - 1):+6.1f} %"
        )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 41)
