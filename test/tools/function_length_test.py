#!/usr/bin/python3
"""No C++ function in src/ is longer than 120 lines, except those docs/design.md lists.

A function's length is the lines of its body, from the line of its opening '{' to that of its
closing '}'. The files are formatted by .clang-format (Allman braces, no namespace
indentation), so a namespace-scope definition is a '{' alone at column 0 after its signature;
the parser finds those (not namespaces, classes, enums or initialisers) and matches braces
outside comments, strings and character literals. Member functions defined inside a class body
are indented and not measured.

The exceptions are the list under the heading "Long functions" of docs/design.md, one line per
function: "- `Name` (`path`): why it stays long". An entry that no longer names a long function
fails too, so that the list shrinks with the code.
Run alone: /usr/bin/python3 test/tools/function_length_test.py --text
"""

import os
import re
import sys
import unittest

SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
MAX_LINES = 120
CPP_SUFFIXES = (".cpp", ".h", ".hpp")
NOT_FUNCTIONS = re.compile(r"^(template\s*<[^>]*>\s*)?(namespace|class|struct|enum|union|extern)\b")
FUNCTION_NAME = re.compile(r"((?:[A-Za-z_~][\w]*::)*(?:operator\s*[^\s(]+|~?[A-Za-z_]\w*))\s*\(")
EXCEPTION_ENTRY = re.compile(r"^- `([^`]+)` \(`([^`]+)`\)")


def code_only(text):
    """`text` with comments, string and character literals blanked (newlines kept), so that
    only the code's own braces remain."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            end = text.find("\n", i)
            end = n if end < 0 else end
            out.append(" " * (end - i))
            i = end
        elif text.startswith("/*", i):
            end = text.find("*/", i + 2)
            end = n if end < 0 else end + 2
            out.append(re.sub(r"[^\n]", " ", text[i:end]))
            i = end
        elif c == '"' and i > 0 and text[i - 1] == "R" and (i < 2 or not (text[i - 2].isalnum() or text[i - 2] == "_")
                                                             or text[i - 3:i - 1] == "u8" or text[i - 2] in "uUL"):
            delimiter = text[i + 1:text.find("(", i)]
            end = text.find(")" + delimiter + '"', i)
            end = n if end < 0 else end + len(delimiter) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:end]))
            i = end
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (j + 1 - i))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def signature_before(lines, index):
    """The declaration that ends on the line above `index`: back to a blank line or the end of
    the previous statement, definition or preprocessor line."""
    parts = []
    k = index - 1
    while k >= 0:
        line = lines[k].rstrip()
        stripped = line.strip()
        if not stripped or stripped.startswith("#") or (parts and stripped.endswith((";", "}", "{"))):
            break
        parts.insert(0, stripped)
        k -= 1
    return " ".join(parts)


def functions(text):
    """[(name, first body line, body length in lines)] of the definitions at namespace scope and
    of the member functions defined in the classes there (a class at column c has its members at
    c + 2), named Class::member."""
    lines = code_only(text).split("\n")
    found = []
    scan(lines, 0, len(lines), 0, "", found)
    return found


def closing(lines, index):
    """The line of the '}' that closes the '{' of line `index`."""
    depth = 0
    for end in range(index, len(lines)):
        depth += lines[end].count("{") - lines[end].count("}")
        if depth == 0:
            return end
    return len(lines) - 1


def scan(lines, begin, end, indent, scope, found):
    """Appends to `found` the definitions between lines `begin` and `end` whose '{' stands alone
    at column `indent`; `scope` prefixes their names ("Class::")."""
    index = begin
    while index < end:
        if lines[index].rstrip() != " " * indent + "{":
            index += 1
            continue
        signature = signature_before(lines, index)
        scope_kind = NOT_FUNCTIONS.match(signature)
        name = FUNCTION_NAME.search(signature)
        if scope_kind and scope_kind.group(2) == "namespace":
            index += 1  # namespaces are not indented: their members are scanned in turn
            continue
        close = closing(lines, index)
        if scope_kind and scope_kind.group(2) in ("class", "struct"):
            class_name = re.search(r"\b(?:class|struct)\s+(\w+)", signature)
            scan(lines, index + 1, close, indent + 2, scope + (class_name.group(1) + "::" if class_name else ""), found)
        elif name and not scope_kind and not signature.endswith("="):
            found.append((scope + name.group(1), index + 1, close - index + 1))
        index = close + 1


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def long_functions():
    """{(name, path relative to the source tree): length} of every function of src/ over MAX_LINES."""
    out = {}
    for root, _, files in os.walk(os.path.join(SOURCE_DIR, "src")):
        for file_name in sorted(files):
            if file_name.endswith(CPP_SUFFIXES):
                path = os.path.join(root, file_name)
                for name, _, length in functions(read(path)):
                    if length > MAX_LINES:
                        out[(name, os.path.relpath(path, SOURCE_DIR))] = length
    return out


def listed_exceptions():
    """{(name, path)} of the entries under docs/design.md's heading "Long functions"."""
    listed, inside = set(), False
    for line in read(os.path.join(SOURCE_DIR, "docs", "design.md")).splitlines():
        if line.startswith("#"):
            inside = line.lstrip("#").strip() == "Long functions"
            continue
        entry = EXCEPTION_ENTRY.match(line)
        if inside and entry:
            listed.add((entry.group(1), entry.group(2)))
    return listed


def body(lines):
    return "\n".join("  step();" for _ in range(lines))


class FunctionLengthTest(unittest.TestCase):
    def test_the_parser_measures_namespace_scope_definitions_and_skips_scopes(self):
        text = "\n".join([
            "namespace physics_mapper", "{", "namespace", "{",
            "struct Limits", "{", "  int a;", "};",
            "class Memo", "{", " public:", "  int check(int c) const", "  {", body(2), "  }", "", " private:",
            "  int x_;", "};",
            "const int kTable[] =", "{", "  1, 2,", "};",
            "}  // namespace", "",
            "/** A comment with { braces. */",
            "bool Search::run(const Scene& scene,", "                 Result* result) const", "{",
            "  const char* text = \"}}}\";",
            "  char brace = '{';",
            "  // }",
            "  if (x)", "  {", body(3), "  }",
            "  auto lambda = [&]()", "  {", "    return 1;", "  };",
            "  return true;", "}", "",
            "Search::Search(int x)", "    : x_(x)", "{", "}", "",
            "int main(int argc, char** argv)", "{", body(121), "}",
            "}  // namespace physics_mapper", ""])
        self.assertEqual(functions(text), [("Memo::check", 13, 4), ("Search::run", 30, 16), ("Search::Search", 49, 2),
                                           ("main", 53, 123)])

    def test_the_parser_skips_the_braces_of_raw_strings(self):
        text = "\n".join(["std::string json()", "{", '  return R"({', "}", ')";', "}", ""])
        self.assertEqual(functions(text), [("json", 2, 5)])

    def test_the_parser_reads_the_sources(self):
        # Over a hundred definitions, among them the node's and the search's entry points.
        names = set()
        count = 0
        for root, _, files in os.walk(os.path.join(SOURCE_DIR, "src")):
            for file_name in files:
                if file_name.endswith(CPP_SUFFIXES):
                    found = functions(read(os.path.join(root, file_name)))
                    count += len(found)
                    names.update(name for name, _, _ in found)
        self.assertGreater(count, 300)
        self.assertTrue({"MapperNode::process", "ConfigurationSearch::run", "main"} <= names, sorted(names))

    def test_no_function_is_over_the_limit_unless_listed(self):
        listed = listed_exceptions()
        unlisted = ["%s (%s): %d lines" % (name, path, length)
                    for (name, path), length in sorted(long_functions().items()) if (name, path) not in listed]
        self.assertEqual(unlisted, [], "over %d lines and not under docs/design.md's \"Long functions\":\n%s"
                         % (MAX_LINES, "\n".join(unlisted)))

    def test_every_listed_function_is_still_long(self):
        long_ones = long_functions()
        stale = ["%s (%s)" % entry for entry in sorted(listed_exceptions()) if entry not in long_ones]
        self.assertEqual(stale, [], "listed under docs/design.md's \"Long functions\" but not over %d lines "
                         "(or renamed): remove them:\n%s" % (MAX_LINES, "\n".join(stale)))


if __name__ == "__main__":
    if "--text" in sys.argv:
        unittest.main(argv=[sys.argv[0]], verbosity=2)
    else:
        import rosunit
        rosunit.unitrun("physics_mapper", "function_length", FunctionLengthTest)
