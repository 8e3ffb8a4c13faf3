"""The report's name of a configuration (Fig. 4), for Python code that reads ROS messages.

This is the Python twin of the core's one formatter, ``core::ConfigurationCode::format``
(include/physics_mapper/core/result/configuration_code.h): the same rule, tested against the same
examples (test/core/configuration_code_test.cpp, test/demo/demo_perception_test.py). It is the
only one in Python: the evaluation reads the codes the solver writes (``code`` of each trace
entry, ``selected_code``), which come from the C++ formatter.
"""


def configuration_code(ranks):
    """"C_" and rank + 1 of each object: run together while every one is a single digit
    (ranks 0, 3, 3 -> "C_144"), else joined by dots ("C_1.10.2")."""
    ranks = [int(r) for r in ranks]
    separator = "" if all(0 <= r < 9 for r in ranks) else "."
    return "C_" + separator.join(str(r + 1) for r in ranks)
