"""The cost of the Python layer: ``case.simulate()`` from Python against the same Rust call
(``Case::simulate``) timed inside Rust, on the paper's case, in one process.

The three are interleaved run by run (so that the machine's drift hits all alike) and the
medians compared: the Rust call alone; the Python call; the Python call and a read of
``.settling_time`` (which decodes the result's JSON).

Run: ``target/python-venv/bin/python python/benches/overhead.py [RUNS]`` after
``scripts/test`` (or wherever the package is installed).
"""

import statistics
import sys
import time

import smartbeam as sb


def timed(call):
    start = time.perf_counter()
    call()
    return time.perf_counter() - start


def main(runs=201):
    case = sb.paper_case()
    case.simulate()  # warm up
    print(f"paper case, {runs} interleaved runs each, medians")
    for history in (False, True):
        rust, python, read = [], [], []
        for _ in range(runs):
            rust.extend(case._native._bench_simulate(1, history))
            python.append(timed(lambda: case.simulate(history=history)))
            read.append(timed(lambda: case.simulate(history=history).settling_time))
        r, p, q = (statistics.median(x) for x in (rust, python, read))
        label = "with history   " if history else "without history"
        print(
            f"  simulate {label}: Rust {r * 1e3:7.3f} ms   Python {p * 1e3:7.3f} ms "
            f"({100 * (p / r - 1):+5.1f} %)   Python + .settling_time {q * 1e3:7.3f} ms "
            f"({100 * (q / r - 1):+5.1f} %)"
        )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 201)
