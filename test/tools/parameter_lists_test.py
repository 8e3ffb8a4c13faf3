#!/usr/bin/python3
"""cfg/PhysicsMapper.cfg, config/default.yaml and the README's parameter table say what the
node's parameter list (NodeParameters::fields(), printed by physics_mapper_parameters) says.

- The .cfg: exactly the reconfigurable parameters, each with the list's type and default, its
  bounds the closure of the list's range (the node refuses an open bound itself) and, for a
  string with choices, those choices.
- default.yaml: exactly the list's keys, each set to its default (object_models excepted: the
  file ships the model library, the node's own default is none), and the comment above each key
  giving that default ("Default: ...") and its range.
- The README's table (the node's Parameters section): one row per parameter with the list's
  type, unit, default and range, "(dyn)" on the reconfigurable ones.

Run alone: /usr/bin/python3 test/tools/parameter_lists_test.py --dumper PATH --text
"""

import json
import os
import re
import runpy
import subprocess
import sys
import types
import unittest

import yaml

SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
CFG = os.path.join(SOURCE_DIR, "cfg", "PhysicsMapper.cfg")
DEFAULT_YAML = os.path.join(SOURCE_DIR, "config", "default.yaml")
README = os.path.join(SOURCE_DIR, "README.md")
DUMPER = os.environ.get("PHYSICS_MAPPER_PARAMETERS", "physics_mapper_parameters")
CFG_TYPES = {"double": "double", "int": "int", "bool": "bool", "str": "string"}
#: Keys of default.yaml whose value is not the node's default (the shipped model library).
SHIPPED_NOT_DEFAULT = {"object_models"}


def fields():
    """The dumper's list, as {name: field}."""
    out = subprocess.run([DUMPER], stdout=subprocess.PIPE, universal_newlines=True, check=True).stdout
    return {f["name"]: f for f in json.loads(out)}


def same(a, b):
    """Equal values, numbers compared as numbers (YAML's 256 is the list's 256.0)."""
    if isinstance(a, bool) or isinstance(b, bool):
        return a is b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return float(a) == float(b)
    return a == b


def cfg_parameters(path):
    """{name: {type, default, min, max, choices}} of a .cfg, run against a stand-in generator."""
    added = {}

    class Generator:
        def add(self, name, paramtype, level, description, default=None, min=None, max=None, edit_method=""):
            choices = [c["value"] for c in edit_method["constants"]] if edit_method else []
            added[name] = {"type": CFG_TYPES[paramtype], "default": default, "min": min, "max": max,
                           "choices": choices}

        def enum(self, constants, description):
            return {"constants": constants}

        def const(self, name, paramtype, value, description):
            return {"value": value}

        def generate(self, package, node, name):
            return 0

    module = types.ModuleType("dynamic_reconfigure.parameter_generator_catkin")
    module.ParameterGenerator = Generator
    for t in CFG_TYPES:
        setattr(module, t + "_t", t)
    saved = {k: sys.modules.get(k) for k in ("dynamic_reconfigure", module.__name__)}
    sys.modules["dynamic_reconfigure"] = types.ModuleType("dynamic_reconfigure")
    sys.modules[module.__name__] = module
    try:
        runpy.run_path(path, run_name="__main__")
    except SystemExit:
        pass
    finally:
        for k, v in saved.items():
            if v is None:
                sys.modules.pop(k, None)
            else:
                sys.modules[k] = v
    return added


def cfg_disagreements(listed, cfg):
    """What the .cfg says otherwise than the list."""
    bad = []
    reconfigurable = {n for n, f in listed.items() if f["reconfigurable"]}
    for name in sorted(reconfigurable ^ set(cfg)):
        bad.append("%s: %s" % (name, "not in the .cfg" if name in reconfigurable else "not reconfigurable in the list"))
    for name in sorted(reconfigurable & set(cfg)):
        f, c = listed[name], cfg[name]
        if f["type"] != c["type"]:
            bad.append("%s: type %s, the list's is %s" % (name, c["type"], f["type"]))
        if not same(f["default"], c["default"]):
            bad.append("%s: default %r, the list's is %r" % (name, c["default"], f["default"]))
        if f["type"] in ("int", "double"):
            for bound in ("min", "max"):
                if not same(f[bound], c[bound]):
                    bad.append("%s: %s %r, the list's range is %s" % (name, bound, c[bound], f["range"]))
        if f["choices"] != c["choices"]:
            bad.append("%s: choices %s, the list's are %s" % (name, c["choices"], f["choices"]))
    return bad


def yaml_comments(text):
    """{key: the comment lines directly above it, joined} of the file's top-level keys."""
    comments, block = {}, []
    for line in text.splitlines():
        if line.startswith("#"):
            block.append(line.lstrip("#").strip())
            continue
        key = re.match(r"^([A-Za-z_][A-Za-z0-9_]*):", line)
        if key:
            comments[key.group(1)] = " ".join(block)
        block = []
    return comments


def stated_default(comment):
    """The value after "Default: " in a comment, or None."""
    m = re.search(r"Default: (\S+)", comment)
    if not m:
        return None
    token = m.group(1)
    return yaml.safe_load(token[:-1] if token.endswith((".", ",", ";")) else token)


def yaml_disagreements(listed, text):
    """What default.yaml's keys, values and comments say otherwise than the list."""
    values = yaml.safe_load(text)
    comments = yaml_comments(text)
    bad = ["%s: %s" % (n, "not in default.yaml" if n in listed else "not in the list")
           for n in sorted(set(listed) ^ set(values))]
    for name in sorted(set(listed) & set(values) - SHIPPED_NOT_DEFAULT):
        f = listed[name]
        if not same(values[name], f["default"]):
            bad.append("%s: %r, the list's default is %r" % (name, values[name], f["default"]))
        comment = comments.get(name, "")
        if not same(stated_default(comment), f["default"]):
            bad.append("%s: its comment states default %r, the list's is %r"
                       % (name, stated_default(comment), f["default"]))
        if f["range"] and f["range"] not in comment:
            bad.append("%s: its comment does not give the range '%s'" % (name, f["range"]))
    return bad


def readme_rows(text):
    """{name: {dyn, type, unit, default, range}} of the table under the node's Parameters."""
    section = text.split("## The node: physics_mapper_node", 1)[1].split("\n### Parameters\n", 1)[1]
    section = re.split(r"\n#{2,3} ", section, 1)[0]
    rows = {}
    for line in section.splitlines():
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]]
        name = re.match(r"^`([a-z_]+)`( \(dyn\))?$", cells[0]) if len(cells) == 6 else None
        if name:
            plain = [c.replace("`", "").replace("\\|", "|") for c in cells]
            rows[name.group(1)] = {"dyn": bool(name.group(2)), "type": plain[1], "unit": plain[2],
                                   "default": yaml.safe_load(plain[3]) if plain[3] else "", "range": plain[4]}
    return rows


def readme_disagreements(listed, text):
    """What the README's table says otherwise than the list."""
    rows = readme_rows(text)
    bad = ["%s: %s" % (n, "not in the README's table" if n in listed else "not in the list")
           for n in sorted(set(listed) ^ set(rows))]
    for name in sorted(set(listed) & set(rows)):
        f, r = listed[name], rows[name]
        for column, expected in (("type", f["type"]), ("unit", f["unit"]), ("range", f["range"])):
            if r[column] != expected:
                bad.append("%s: %s '%s', the list's is '%s'" % (name, column, r[column], expected))
        if not same(r["default"], f["default"]):
            bad.append("%s: default %r, the list's is %r" % (name, r["default"], f["default"]))
        if r["dyn"] != f["reconfigurable"]:
            bad.append("%s: (dyn) %s, the list's reconfigurable is %s" % (name, r["dyn"], f["reconfigurable"]))
    return bad


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


class ParameterListsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.listed = fields()

    def test_the_list_is_complete(self):
        # A few anchors, so that an empty or truncated dump cannot pass.
        for name in ("world_frame", "time_budget_sec", "penetration_threshold_m", "refine", "object_models"):
            self.assertIn(name, self.listed)
        self.assertTrue(self.listed["jitter_bound"]["default"], "the node bounds jitter by default")
        self.assertEqual(self.listed["time_budget_sec"]["range"], "(0, 3600]")

    def test_cfg_matches_the_list(self):
        self.assertEqual(cfg_disagreements(self.listed, cfg_parameters(CFG)), [])

    def test_default_yaml_matches_the_list(self):
        self.assertEqual(yaml_disagreements(self.listed, read(DEFAULT_YAML)), [])

    def test_readme_table_matches_the_list(self):
        self.assertEqual(readme_disagreements(self.listed, read(README)), [])

    def test_a_disagreement_is_found(self):
        cfg = cfg_parameters(CFG)
        cfg["settle_time_sec"]["default"] = 0.25
        cfg["jitter_threshold"]["max"] = 5.0
        self.assertEqual(len(cfg_disagreements(self.listed, cfg)), 2)
        text = read(DEFAULT_YAML).replace("\njitter_bound: true", "\njitter_bound: false")
        self.assertEqual(len(yaml_disagreements(self.listed, text)), 1)
        text = read(README).replace("| `max_rate_hz` | double | Hz | 2.0 | > 0 |", "| `max_rate_hz` | double | Hz | 2.0 | >= 0 |")
        self.assertEqual(len(readme_disagreements(self.listed, text)), 1)


if __name__ == "__main__":
    argv = list(sys.argv)
    if "--dumper" in argv:
        k = argv.index("--dumper")
        DUMPER = argv[k + 1]
        del argv[k:k + 2]
    if "--text" in argv:
        unittest.main(argv=[argv[0]], verbosity=2)
    else:
        import rosunit

        rosunit.unitrun("physics_mapper", "parameter_lists", ParameterListsTest, sysargs=argv)
