#!/usr/bin/python3
"""Every C++ file of the repository is formatted as the repository's .clang-format says.

clang-format-14 (Debian's, installed by tools/setup.sh) is run with --dry-run on each tracked
C++ file (or every .cpp/.h/.hpp under the source tree when it is not a git checkout); a file it
would change fails the test, named with clang-format's first complaint. Fix: clang-format-14 -i FILE.
Run alone: /usr/bin/python3 test/tools/format_test.py --text
"""

import os
import shutil
import subprocess
import sys
import unittest

SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
EXTENSIONS = (".cpp", ".h", ".hpp")
SKIPPED_DIRS = {".git", "build", "devel"}


def cpp_files():
    try:
        listed = subprocess.run(["git", "-C", SOURCE_DIR, "ls-files", "*.cpp", "*.h", "*.hpp"],
                                stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, universal_newlines=True, check=True)
        return [os.path.join(SOURCE_DIR, f) for f in listed.stdout.split()]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for root, dirs, names in os.walk(SOURCE_DIR):
            dirs[:] = [d for d in dirs if d not in SKIPPED_DIRS]
            files += [os.path.join(root, n) for n in names if n.endswith(EXTENSIONS)]
        return files


class FormatTest(unittest.TestCase):
    def test_clang_format_would_change_no_file(self):
        tool = shutil.which("clang-format-14")
        self.assertIsNotNone(tool, "clang-format-14 is not installed (tools/setup.sh installs it)")
        files = cpp_files()
        self.assertGreater(len(files), 100, "no C++ files found under " + SOURCE_DIR)
        unformatted = []
        for start in range(0, len(files), 50):
            batch = files[start:start + 50]
            done = subprocess.run([tool, "--dry-run", "--style=file"] + batch, cwd=SOURCE_DIR,
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
            for line in done.stdout.splitlines():
                if ": warning:" in line:
                    path = os.path.relpath(line.split(":", 1)[0], SOURCE_DIR)
                    if path not in unformatted:
                        unformatted.append(path)
        self.assertEqual(unformatted, [], "clang-format-14 -i would change these files")


if __name__ == "__main__":
    if "--text" in sys.argv:
        sys.argv.remove("--text")
        unittest.main()
    else:
        import rosunit

        rosunit.unitrun("physics_mapper", "format", FormatTest)
