"""Simulated perception: one particle filter per object of a ground-truth scene.

Each :meth:`SimulatedPerception.step` observes every object once with Gaussian noise, updates
that object's filter and returns its best ``num_hypotheses`` particles with their posterior
weights: the per-object hypothesis sets H_i of the report (Sec. III-A, IV-B).
"""

import numpy as np

from .particle_filter import (DEFAULT_POSITION_SIGMA_M, DEFAULT_ROTATION_SIGMA_RAD, NoiseModel,
                              ParticleFilter)


class PerceptionSettings(object):
    """Settings of the simulated perception, with the defaults of the report where it has them.

    Attribute names are the node's private parameter names.
    """

    #: name -> (default, meaning)
    FIELDS = {
        "seed": (0, "seed of all randomness (observations and filters), int >= 0"),
        "num_particles": (1000, "particles per object (report: 1000), >= 1"),
        "num_hypotheses": (5, "best particles published per object (M), in [1, num_particles]"),
        "position_sigma_m": ([DEFAULT_POSITION_SIGMA_M] * 3,
                             "observation noise per axis x, y, z (m, >= 0; report: 3 cm)"),
        "rotation_sigma_rad": ([DEFAULT_ROTATION_SIGMA_RAD] * 3,
                               "observation noise per rotation axis (rad, >= 0; default 1 deg)"),
        "diffusion_position_m": ([0.001] * 3, "random-walk step of each particle per update (m, >= 0)"),
        "diffusion_rotation_rad": ([0.002] * 3, "random-walk step per update (rad, >= 0)"),
        "resample_threshold": (0.5, "resample when ESS < this * num_particles, in [0, 1]"),
        "initial_spread": (2.0, "first particles ~ N(first observation, (this * sigma)^2), > 0"),
        "normalise_hypotheses": (False, "divide the published weights by their sum over the M"),
    }

    def __init__(self, **values):
        for name, (default, _) in self.FIELDS.items():
            setattr(self, name, values.pop(name, default))
        if values:
            raise ValueError("unknown perception setting(s): %s" % ", ".join(sorted(values)))

    def update(self, values):
        """Override the given fields (a dict); unknown names raise ValueError."""
        for name, value in values.items():
            if name not in self.FIELDS:
                raise ValueError("unknown perception setting '%s'" % name)
            setattr(self, name, value)
        return self

    def validate(self):
        """Raise ValueError naming the field and its allowed range if a value is out of range."""
        if int(self.seed) != self.seed or self.seed < 0:
            raise ValueError("seed must be an integer >= 0, got %s" % self.seed)
        if int(self.num_particles) != self.num_particles or self.num_particles < 1:
            raise ValueError("num_particles must be an integer >= 1, got %s" % self.num_particles)
        if (int(self.num_hypotheses) != self.num_hypotheses or not 1 <= self.num_hypotheses <= self.num_particles):
            raise ValueError("num_hypotheses must be an integer in [1, num_particles=%d], got %s" %
                             (self.num_particles, self.num_hypotheses))
        # The constructors check the sigmas, the threshold and the spread.
        noise = NoiseModel(self.position_sigma_m, self.rotation_sigma_rad)
        ParticleFilter(noise, np.random.default_rng(0), 1, self.diffusion_position_m, self.diffusion_rotation_rad,
                       self.resample_threshold, self.initial_spread)
        return self


class ObjectEstimate(object):
    """One object's hypotheses after a step: best first."""

    def __init__(self, object_id, model, positions, orientations, probabilities, observation, distribution=None):
        self.object_id = object_id
        self.model = model
        self.positions = positions
        self.orientations = orientations
        self.probabilities = probabilities
        #: The noisy observation (position, quaternion) of this step.
        self.observation = observation
        #: The filter's own (mean position, mean quaternion, 6x6 covariance) over all its
        #: particles (ParticleFilter.estimate), sent as ObjectHypotheses.estimate.
        self.distribution = distribution


class SimulatedPerception(object):
    """Noisy observations and a particle filter for every object of a scene.

    Randomness: object i (in scene order) draws both its observations and its filter's
    particles from its own generator, spawned from ``SeedSequence(seed)``. The same seed and
    scene give the same hypotheses, and one object's stream does not depend on the others.
    """

    def __init__(self, scene, settings=None):
        self.scene = scene
        self.settings = (settings or PerceptionSettings()).validate()
        s = self.settings
        self.noise = NoiseModel(s.position_sigma_m, s.rotation_sigma_rad)
        streams = np.random.SeedSequence(int(s.seed)).spawn(len(scene.objects))
        self.rngs = [np.random.default_rng(stream) for stream in streams]
        self.filters = [
            ParticleFilter(self.noise, rng, int(s.num_particles), s.diffusion_position_m, s.diffusion_rotation_rad,
                           float(s.resample_threshold), float(s.initial_spread)) for rng in self.rngs
        ]
        self.iterations = 0

    def step(self):
        """Observe every object once and update its filter. @return list of ObjectEstimate."""
        estimates = []
        for obj, rng, pf in zip(self.scene.objects, self.rngs, self.filters):
            observed = self.noise.sample(obj.position, obj.orientation, rng)
            pf.update(*observed)
            positions, orientations, weights = pf.best(int(self.settings.num_hypotheses))
            if self.settings.normalise_hypotheses:
                weights = weights / np.sum(weights)
            estimates.append(ObjectEstimate(obj.object_id, obj.model, positions, orientations, weights, observed,
                                            pf.estimate()))
        self.iterations += 1
        return estimates
