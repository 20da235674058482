#!/usr/bin/python3
"""Prints one line per test file and a closing 'N passed, N failed, N skipped' line.

Exit code 1 when any test failed or errored, or when no test ran at all.
"""
import pathlib
import sys
import xml.etree.ElementTree as ET


def count(path):
    root = ET.parse(path).getroot()
    suites = [root] if root.tag == "testsuite" else root.findall("testsuite")
    passed = failed = skipped = 0
    for suite in suites:
        for case in suite.iter("testcase"):
            if case.find("failure") is not None or case.find("error") is not None:
                failed += 1
            elif (case.find("skipped") is not None or case.get("status") == "notrun"
                  or case.get("result") == "skipped"):
                skipped += 1
            else:
                passed += 1
    return passed, failed, skipped


def main(results_dir):
    files = sorted(pathlib.Path(results_dir).glob("*.xml"))
    total = [0, 0, 0]
    for f in files:
        try:
            p, fl, s = count(f)
        except ET.ParseError as e:
            print(f"  {f.name}: unreadable ({e})")
            total[1] += 1
            continue
        print(f"  {f.name}: {p} passed, {fl} failed, {s} skipped")
        total = [total[0] + p, total[1] + fl, total[2] + s]
    print(f"{total[0]} passed, {total[1]} failed, {total[2]} skipped")
    return 1 if total[1] or total[0] == 0 else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))
