#!/usr/bin/python3
"""The code, tests, scripts and docs speak of the project alone.

No text file of the source tree refers to an external tracker (an "issue" with a number) or
cites notes that are not in the repository (the ODE facts the code relies on are in docs/ode.md,
with their measurements). Binary files and data/ (meshes, bags) are not read.
Run alone: /usr/bin/python3 test/tools/self_contained_text_test.py --text
"""

import os
import re
import sys
import unittest

SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
SKIPPED_DIRS = {".git", "data", "__pycache__"}
# Built from pieces so that this file does not match itself.
PATTERNS = [re.compile(r"\bissues?\s?#?\d", re.I), re.compile("ODE" + "_NOTES")]


def text_files():
    for root, dirs, files in os.walk(SOURCE_DIR):
        dirs[:] = [d for d in dirs if d not in SKIPPED_DIRS and not (root == SOURCE_DIR and d == "build")]
        for name in files:
            path = os.path.join(root, name)
            try:
                with open(path, encoding="utf-8") as f:
                    yield path, f.read()
            except (UnicodeDecodeError, OSError):
                continue  # binary (pictures, bags) or unreadable


class SelfContainedTextTest(unittest.TestCase):
    def test_no_external_tracker_or_missing_notes_is_cited(self):
        hits = []
        count = 0
        for path, text in text_files():
            count += 1
            for number, line in enumerate(text.splitlines(), 1):
                if any(p.search(line) for p in PATTERNS):
                    hits.append("%s:%d: %s" % (os.path.relpath(path, SOURCE_DIR), number, line.strip()[:120]))
        self.assertGreater(count, 100, "the source tree was not found at %s" % SOURCE_DIR)
        self.assertEqual(hits, [], "\n".join(hits))


if __name__ == "__main__":
    if "--text" in sys.argv:
        unittest.main(argv=[sys.argv[0]], verbosity=2)
    else:
        import rosunit
        rosunit.unitrun("physics_mapper", "self_contained_text", SelfContainedTextTest)
