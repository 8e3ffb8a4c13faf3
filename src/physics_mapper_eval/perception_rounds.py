"""The simulated perception of the protocols (Sec. IV-B, IV-C and beyond): per run, one seeded
SimulatedPerception (the demo's particle filters) stepped once per filter iteration, and after
each step the hypotheses H_i of every object (:mod:`.hypothesis_sets`). Every experiment that
maps a scene through the filters takes its hypotheses from :func:`rounds`, so that a seed gives
the same hypotheses in each."""

import numpy as np

from physics_mapper_demo.perception import PerceptionSettings, SimulatedPerception

from .hypothesis_sets import scene_hypotheses


def perception_settings(seed, settings, sigma_m=None, rotation_sigma_rad=None):
    """The filters of a protocol: ``settings['particles']`` particles, ``settings['hypotheses']``
    (M) hypotheses, observation noise ``sigma_m`` per axis and ``rotation_sigma_rad`` per angle
    (default: ``settings['sigma_m']`` and ``settings['rotation_sigma_rad']``; the pyramid's are
    the report's sigma = 3 cm, 1000 particles)."""
    sigma = settings["sigma_m"] if sigma_m is None else sigma_m
    rotation = settings["rotation_sigma_rad"] if rotation_sigma_rad is None else rotation_sigma_rad
    return PerceptionSettings(seed=seed, num_particles=settings["particles"], num_hypotheses=settings["hypotheses"],
                              position_sigma_m=[sigma] * 3, rotation_sigma_rad=[rotation] * 3)


def rounds(scene, settings, seed, sigma_m=None, rotation_sigma_rad=None, last_only=False):
    """One run of the perception on ``scene``: ``settings['iterations']`` steps of the filters of
    :func:`perception_settings` (``seed``, ``sigma_m``, ``rotation_sigma_rad``).

    Yields ``(iteration, perception, hypotheses)`` after each step (iteration from 1), or after
    the last step alone with ``last_only``: ``hypotheses`` is :func:`.scene_hypotheses` of
    ``settings['hypotheses']`` particles in ``settings['hypothesis_mode']``, whose 'spread' draws
    come from the run's own stream ``default_rng([seed, 1])``, apart from the filters' streams.
    ``perception`` is yielded as that step left it; what the caller reads from its filters
    (means, estimates) or does to them (feedback) before asking for the next round holds for
    that round."""
    perception = SimulatedPerception(scene, perception_settings(seed, settings, sigma_m, rotation_sigma_rad))
    pick = np.random.default_rng([seed, 1])
    for iteration in range(1, settings["iterations"] + 1):
        perception.step()
        if last_only and iteration < settings["iterations"]:
            continue
        yield iteration, perception, scene_hypotheses(perception, settings["hypotheses"], settings["hypothesis_mode"],
                                                      pick)


def last_round(scene, settings, seed, sigma_m=None, rotation_sigma_rad=None):
    """The one round of :func:`rounds` after the last iteration (a protocol with one search per run)."""
    return next(rounds(scene, settings, seed, sigma_m, rotation_sigma_rad, last_only=True))
