#!/usr/bin/python3
"""Counts JUnit XML test results and prints 'N passed, N failed, N skipped'.

Exit status: 0 when at least one test ran and none failed, 1 otherwise. A rostest writes both
its own summary (rostest-*.xml) and the XML of the test node it ran (rosunit-*.xml or the
gtest file); the summary repeats the node's test cases, so the node's own file is skipped
when a summary names the same cases.
"""
import os
import sys
import xml.etree.ElementTree as ET


def cases(path):
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as error:
        return [(os.path.basename(path), "parse", "failed", str(error))]
    out = []
    for case in root.iter("testcase"):
        name = "%s.%s" % (case.get("classname", ""), case.get("name", ""))
        if case.find("failure") is not None or case.find("error") is not None:
            state = "failed"
        elif case.find("skipped") is not None or case.get("status") == "notrun":
            state = "skipped"
        else:
            state = "passed"
        out.append((os.path.basename(path), name, state, ""))
    if not out:
        # A suite that ran nothing but reports errors (e.g. a crashed test binary).
        errors = int(root.get("errors", "0") or 0) + int(root.get("failures", "0") or 0)
        if errors:
            out.append((os.path.basename(path), root.get("name", "suite"), "failed", "suite-level error"))
    return out


def main(directory):
    files = []
    for base, _, names in os.walk(directory):
        files += [os.path.join(base, n) for n in sorted(names) if n.endswith(".xml")]
    summaries = [f for f in files if os.path.basename(f).startswith("rostest-")]
    summary_names = set()
    for f in summaries:
        summary_names |= {name.split(".")[-1] for _, name, _, _ in cases(f)}
    counted = []
    for f in files:
        found = cases(f)
        if not os.path.basename(f).startswith("rostest-") and summaries and found and all(
                name.split(".")[-1] in summary_names for _, name, _, _ in found):
            continue  # already counted through its rostest summary
        counted += found
    passed = sum(1 for c in counted if c[2] == "passed")
    failed = [c for c in counted if c[2] == "failed"]
    skipped = sum(1 for c in counted if c[2] == "skipped")
    for f, name, _, detail in failed:
        print("FAILED: %s (%s) %s" % (name, f, detail))
    print("%d passed, %d failed, %d skipped" % (passed, len(failed), skipped))
    return 0 if passed > 0 and not failed else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "build/test_results"))
