#!/usr/bin/python3
"""Counts test cases in the JUnit XML files below a folder and prints `N passed, M failed`.

Exit status: 0 when M == 0 and N > 0, 1 otherwise. `colcon test` itself exits 0 even when tests
fail, so this is what `make test` judges by.
"""
import pathlib
import sys
import xml.etree.ElementTree as ElementTree


def main(root: str) -> int:
    passed, failed, skipped, failures = 0, 0, 0, []
    files = sorted(pathlib.Path(root).rglob("*.xml"))
    for path in files:
        try:
            tree = ElementTree.parse(path)
        except ElementTree.ParseError as error:
            failed += 1
            failures.append(f"{path}: unreadable result file ({error})")
            continue
        for case in tree.iter("testcase"):
            name = f"{case.get('classname', '?')}.{case.get('name', '?')}"
            if case.find("failure") is not None or case.find("error") is not None:
                failed += 1
                failures.append(f"{path.name}: {name}")
            elif case.find("skipped") is not None or case.get("status") == "notrun":
                skipped += 1
            else:
                passed += 1
    for line in failures:
        print(f"FAILED {line}")
    if skipped:
        print(f"({skipped} skipped)")
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "build/perceptive_mpc/test_results"))
