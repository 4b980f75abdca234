#!/usr/bin/env python3
"""Coverage accuracy: the largest |kernel - oracle| of the exact and approx kernels by
spread band, over the 4000 seeded random configurations per shape of test_coverage's
*MatchesOracleOverRandomConfigurations tests (built with -DCONETRACE_TESTS=ON). The oracle
is an independent adaptive quadrature in long double (tests/unit/core/coverage/coverage_oracle.h). The
tests print their error tables (testcfg::ErrorTable::print); this reads those lines.

    python3 tools/bench/coverage_accuracy.py [--json FILE]
"""
import argparse
import re
import subprocess

from benchlib import BUILD_BIN, Table, add_json_option, emit

TEST_COVERAGE = BUILD_BIN / "test_coverage"
TITLE = re.compile(r"^(\w+), (\d+) random configurations: max \|kernel - oracle\|$")
BAND = re.compile(r"^  (.+?)\s+n=\s*(\d+)\s+exact (\S+)\s+approx (\S+)$")


def error_bands():
    """(shape, spread band, n, exact, approx) per band of each shape's printed table, in
    test_coverage's order (approx_trade.py reads them too)."""
    proc = subprocess.run([str(TEST_COVERAGE), "--gtest_filter=*MatchesOracleOverRandomConfigurations"],
                          capture_output=True, text=True)
    bands, shape = [], None
    for line in proc.stdout.splitlines():
        if m := TITLE.match(line):
            shape = m.group(1)
        elif shape and (m := BAND.match(line)):
            bands.append((shape, m.group(1).replace("<=", "≤"), int(m.group(2)), float(m.group(3)), float(m.group(4))))
    if proc.returncode != 0 or not bands:
        raise SystemExit(f"test_coverage failed or printed no error table (exit {proc.returncode}):\n{proc.stdout[-2000:]}")
    return bands


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_json_option(p)
    a = p.parse_args()
    t = Table("coverage_accuracy", "Largest |kernel - oracle| by spread a",
              [("shape", ""), ("spread a", ""), ("n", ""), ("exact", "{:.2e}"), ("approx (the paper's polynomials)",
                                                                            "{:.2e}")])
    for band in error_bands():
        t.add(*band)
    emit(a, [t], settings={"test": "test_coverage --gtest_filter=*MatchesOracleOverRandomConfigurations"})


if __name__ == "__main__":
    main()
