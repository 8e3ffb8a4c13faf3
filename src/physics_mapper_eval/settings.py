"""The evaluation's settings: ``full`` regenerates docs/results.md, ``quick`` is the CI
regression test's few runs. Every choice the report leaves open is here, with its reason."""

import copy
import math

#: Penetration threshold of the experiments whose hypotheses come from the 3 cm (10 cm)
#: perception: overlaps of a few cm are what that noise produces, and with the core's default
#: of 5 mm (chosen for the ROS node's accurate inputs) almost no configuration of the
#: particle filters' hypotheses is collision-free (see the sensitivity rows in results.md).
MATCHED_PENETRATION_M = 0.02

FULL = {
    "tree": {"seed": 0, "hypotheses": 5, "sigma_m": 0.02, "rotation_sigma_rad": math.radians(1.0),
             "threshold": 0.0002, "penetration_threshold_m": MATCHED_PENETRATION_M, "dirichlet_alpha": 1.0,
             # Fig. 4 draws 14 nodes; the picture stops there, the full search is reported beside it.
             "figure_nodes": 14},
    "pyramid": {"seed": 1000, "runs": 20, "iterations": 10, "particles": 1000, "hypotheses": 10,
                "sigma_m": 0.03, "rotation_sigma_rad": math.radians(3.0), "hypothesis_mode": "top",
                "penetration_threshold_m": MATCHED_PENETRATION_M,
                "search": {"probability_threshold": 0.0, "max_configurations": 0, "time_budget_sec": 60.0,
                           "normalise_probabilities": True, "refine": False},
                # Sensitivity: (hypothesis mode, penetration threshold m, rotation sigma rad) besides
                # the main one. 1 degree is the demo's default rotation noise (its reading of the
                # report's unitless "3" for angles); 3 degrees is ours (cm and degrees).
                "variants": [("spread", MATCHED_PENETRATION_M, math.radians(3.0)), ("top", 0.005, math.radians(3.0)),
                             ("spread", 0.005, math.radians(3.0)), ("top", MATCHED_PENETRATION_M, math.radians(1.0)),
                             ("top", 0.005, math.radians(1.0))]},
    "sphere": {"seed": 2000, "runs": 20, "iterations": 10, "particles": 1000, "hypotheses": 10,
               "hypothesis_mode": "top", "groove_length_m": 2.0,
               "search": {"probability_threshold": 0.0, "max_configurations": 0, "time_budget_sec": 60.0,
                          "normalise_probabilities": True, "refine": False},
               "variants": [{"name": "sigma 10 cm, 2 cm threshold", "sigma_m": 0.10, "penetration_threshold_m": 0.02},
                            {"name": "sigma 10 cm, 5 mm threshold", "sigma_m": 0.10, "penetration_threshold_m": 0.005},
                            {"name": "sigma 10 mm, 2 cm threshold", "sigma_m": 0.01, "penetration_threshold_m": 0.02}]},
    "peg": {"seed": 3000, "hypotheses": 1000, "sigma_m": 0.03, "rotation_sigma_rad": math.radians(3.0),
            "penetration_threshold_m": 0.005,
            "releases": [(0.0, 0.0), (0.003, 0.0), (0.0, 3.0), (0.006, 0.0), (0.004, 5.0), (0.012, 0.0),
                         (0.03, 0.0)]},
    "scaling": {"seed": 5000, "runs": 20, "iterations": 10, "particles": 1000, "hypotheses": 5, "sigma_m": 0.03,
                # 'spread' hypotheses: with the 5 'top' particles the search found nothing valid
                # beyond 3 objects in a trial run (the pyramid's sensitivity rows compare the two).
                "rotation_sigma_rad": math.radians(3.0), "hypothesis_mode": "spread",
                "penetration_threshold_m": MATCHED_PENETRATION_M,
                "search": {"probability_threshold": 0.0, "normalise_probabilities": True, "max_configurations": 50000,
                           "time_budget_sec": 10.0, "refine": False},
                "search_by_size": {}},
}


# The selection experiments above run with refinement off (their numbers are the search's
# alone); the "refine" experiment reruns their protocols with it on (refinement_experiment.py).


def profile(name):
    """A deep copy of the named settings (``full`` or ``quick``)."""
    if name == "full":
        return copy.deepcopy(FULL)
    if name == "quick":
        quick = copy.deepcopy(FULL)
        quick["pyramid"].update({"runs": 3, "iterations": 10, "variants": []})
        quick["sphere"].update({"runs": 4, "variants": quick["sphere"]["variants"][:1]})
        quick["scaling"].update({"runs": 2})
        return quick
    raise ValueError("unknown profile '%s' (full, quick)" % name)
