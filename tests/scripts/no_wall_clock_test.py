"""No test reads a clock: speed is for the benchmarks, never an assertion of the suite.

The suite runs on quiet and on loaded machines alike; any threshold on elapsed time fails
one or the other. This scans every test source (C++, Python, CMake) under tests/ for a
clock read and fails naming the file and line. A test that needs to wait for another
process polls a condition a bounded number of times instead.
"""
import pathlib
import re
import sys
import unittest

CLOCK_READS = re.compile(
    r"perf_counter|process_time|time\.time\(|time\.monotonic|\btimeit\b|datetime\.now"
    r"|steady_clock|system_clock|high_resolution_clock|clock_gettime|gettimeofday"
    r"|\bclock\(\)|string\(TIMESTAMP")
SUFFIXES = {".py", ".cpp", ".h", ".inc", ".cmake", ".txt"}
TESTS = pathlib.Path(__file__).resolve().parents[1]
SELF = pathlib.Path(__file__).resolve()


def clock_reads(root):
    hits = []
    for path in sorted(root.rglob("*")):
        if path.suffix not in SUFFIXES or not path.is_file() or path.resolve() == SELF:
            continue
        if "regressions" in path.parts or "seeds" in path.parts:  # fuzz inputs, not code
            continue
        for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            if CLOCK_READS.search(line):
                hits.append(f"{path.relative_to(root.parent)}:{number}: {line.strip()}")
    return hits


class NoWallClock(unittest.TestCase):
    def test_the_pattern_finds_clock_reads(self):
        for line in ["t0 = time.perf_counter()", "auto t = std::chrono::steady_clock::now();",
                     "start = time.time()", "gettimeofday(&tv, nullptr);"]:
            self.assertRegex(line, CLOCK_READS)
        for line in ["wall_time_s", "time_history.png", "usleep(5000);", "t_s = sim.t"]:
            self.assertNotRegex(line, CLOCK_READS)

    def test_no_test_reads_a_clock(self):
        hits = clock_reads(TESTS)
        self.assertEqual(hits, [], "tests must not time themselves:\n" + "\n".join(hits))


if __name__ == "__main__":
    sys.exit(unittest.main())
