"""The observation noise model and a per-object SIR particle filter (report Sec. IV-B).

The report estimates each cube with its own 1000-particle filter from observations with
Gaussian noise ("sigma = 3 in each dimension", cm) and hands each filter's best particles to
the physics search as that object's hypotheses. Objects are static, so the motion model is a
small random walk that keeps the particle set from collapsing.

Poses are a position (m) and a quaternion ``[x, y, z, w]``; orientation noise and errors are
rotation vectors in the object frame (rad per axis). Everything is numpy and seeded through an
explicit ``numpy.random.Generator``: the same generator state gives the same particles.
"""

import math

import numpy as np

from .geometry import (normalise_quaternion, quaternion_conjugate, quaternion_from_rotation_vector,
                       quaternion_multiply, rotation_vector_from_quaternion)

#: The report's observation noise: 3 cm per position axis (Fig. 6).
DEFAULT_POSITION_SIGMA_M = 0.03
#: Our choice of orientation noise: 1 degree per axis. The report gives "sigma = 3 in each
#: dimension" of its 6-DOF hypotheses without a unit for the angles. Read as 3 degrees, a tilt of
#: one sigma dips the edge of a 20 cm cube resting on a face by 0.1 m * sin(3 deg) = 5.2 mm, the
#: penetration threshold itself, so almost every hypothesis of a cube on the ground or on another
#: cube collides, unlike the valid pyramids the report shows; 1 degree (1.7 mm) keeps the position
#: noise the dominant error, as in the report's plots of centre errors.
DEFAULT_ROTATION_SIGMA_RAD = math.radians(1.0)


def _three(values, name):
    values = np.asarray(values, dtype=float).reshape(-1)
    if values.size == 1:
        values = np.repeat(values, 3)
    if values.shape != (3,):
        raise ValueError("%s must be one number or three (x, y, z), got %s" % (name, values.tolist()))
    return values


class NoiseModel(object):
    """Gaussian observation noise, independent per axis.

    An observation of a true pose ``(p, q)`` is ``(p + e_p, q * exp(e_r))`` with
    ``e_p ~ N(0, diag(position_sigma^2))`` (m) and ``e_r ~ N(0, diag(rotation_sigma^2))`` (rad,
    in the object frame). A sigma of 0 on an axis makes that axis exact.
    """

    def __init__(self, position_sigma_m=DEFAULT_POSITION_SIGMA_M, rotation_sigma_rad=DEFAULT_ROTATION_SIGMA_RAD):
        self.position_sigma = _three(position_sigma_m, "position_sigma_m")
        self.rotation_sigma = _three(rotation_sigma_rad, "rotation_sigma_rad")
        if np.any(self.position_sigma < 0) or np.any(self.rotation_sigma < 0):
            raise ValueError("noise sigmas must be >= 0")
        if not (np.all(np.isfinite(self.position_sigma)) and np.all(np.isfinite(self.rotation_sigma))):
            raise ValueError("noise sigmas must be finite")

    def sample(self, position, orientation, rng, size=None):
        """Noisy copies of a pose: ``size`` of them (``None``: one). Returns (positions, quaternions)."""
        shape = (3,) if size is None else (size, 3)
        position = np.asarray(position, dtype=float) + rng.normal(0.0, 1.0, shape) * self.position_sigma
        rotation = rng.normal(0.0, 1.0, shape) * self.rotation_sigma
        orientation = quaternion_multiply(orientation, quaternion_from_rotation_vector(rotation))
        return position, normalise_quaternion(orientation)

    def log_likelihood(self, positions, orientations, observed_position, observed_orientation):
        """Log of the Gaussian density of the observation given each pose, up to a constant.

        Axes with sigma 0 are ignored (they carry no information in this model).
        """
        dp = np.asarray(observed_position, dtype=float) - np.asarray(positions, dtype=float)
        relative = quaternion_multiply(quaternion_conjugate(orientations), observed_orientation)
        dr = rotation_vector_from_quaternion(relative)
        result = np.zeros(dp.shape[:-1])
        for d, sigma in ((dp, self.position_sigma), (dr, self.rotation_sigma)):
            for axis in range(3):
                if sigma[axis] > 0:
                    result = result - 0.5 * (d[..., axis] / sigma[axis]) ** 2
        return result


class ParticleFilter(object):
    """Sequential importance resampling over one static object's 6-DOF pose.

    Each :meth:`update` with an observation: resample (systematic) if the effective sample
    size fell below ``resample_threshold * num_particles``, diffuse every particle by the
    random walk, and multiply the weights by the observation likelihood. The first update
    draws the particles from ``N(observation, (initial_spread * sigma)^2)`` (a detector seeding
    a track) and weights them by that observation.

    The weights after an update are the posterior probabilities of the particles; they sum
    to 1 over the whole set, so the best M of them sum to at most 1.
    """

    def __init__(self, noise, rng, num_particles=1000, diffusion_position_m=0.001,
                 diffusion_rotation_rad=0.002, resample_threshold=0.5, initial_spread=2.0, regularise=True):
        if int(num_particles) < 1:
            raise ValueError("num_particles must be >= 1, got %s" % num_particles)
        if not 0.0 <= resample_threshold <= 1.0:
            raise ValueError("resample_threshold must be in [0, 1], got %s" % resample_threshold)
        if not initial_spread > 0.0:
            raise ValueError("initial_spread must be > 0, got %s" % initial_spread)
        self.noise = noise
        self.rng = rng
        self.num_particles = int(num_particles)
        self.diffusion_position = _three(diffusion_position_m, "diffusion_position_m")
        self.diffusion_rotation = _three(diffusion_rotation_rad, "diffusion_rotation_rad")
        if np.any(self.diffusion_position < 0) or np.any(self.diffusion_rotation < 0):
            raise ValueError("diffusion sigmas must be >= 0")
        self.resample_threshold = float(resample_threshold)
        self.initial_spread = float(initial_spread)
        self.regularise = bool(regularise)
        self.positions = None
        self.orientations = None
        self.log_weights = None
        self.updates = 0
        self.resamples = 0

    @property
    def initialised(self):
        return self.positions is not None

    @property
    def weights(self):
        """Normalised weights (sum 1)."""
        w = np.exp(self.log_weights - np.max(self.log_weights))
        return w / np.sum(w)

    def effective_sample_size(self):
        """``1 / sum(w^2)``: N for uniform weights, 1 when one particle has all the mass."""
        w = self.weights
        return 1.0 / float(np.sum(w * w))

    def _initialise(self, observed_position, observed_orientation):
        spread = NoiseModel(self.noise.position_sigma * self.initial_spread,
                            self.noise.rotation_sigma * self.initial_spread)
        self.positions, self.orientations = spread.sample(observed_position, observed_orientation, self.rng,
                                                          self.num_particles)
        self.log_weights = np.zeros(self.num_particles)

    def _spread(self):
        """Weighted standard deviation per axis of the positions (m) and of the rotations (rad,
        as rotation vectors relative to the weighted mean orientation)."""
        w = self.weights
        mean_position, mean_orientation = self.mean()
        position_std = np.sqrt(np.sum(w[:, None] * (self.positions - mean_position) ** 2, axis=0))
        rotation = rotation_vector_from_quaternion(
            quaternion_multiply(quaternion_conjugate(mean_orientation), self.orientations))
        rotation_std = np.sqrt(np.sum(w[:, None] * rotation**2, axis=0))
        return position_std, rotation_std

    def _resample(self):
        """Systematic resampling (one uniform draw, N evenly spaced pointers into the CDF),
        then regularisation: every copy moves by a Gaussian kernel of bandwidth h times the
        particle set's spread per axis, h = (4 / (N (d + 2)))^(1 / (d + 4)) with d = 6 (the
        regularised particle filter of Musso et al.). Without it, a 6-DOF posterior that
        narrows with every observation is soon carried by a handful of ancestors and the
        estimate stops improving."""
        n = self.num_particles
        position_std, rotation_std = self._spread()
        cdf = np.cumsum(self.weights)
        cdf[-1] = 1.0
        pointers = (self.rng.uniform() + np.arange(n)) / n
        indices = np.searchsorted(cdf, pointers, side="right")
        self.positions = self.positions[indices]
        self.orientations = self.orientations[indices]
        self.log_weights = np.zeros(n)
        if self.regularise:
            h = (4.0 / (n * (6 + 2))) ** (1.0 / (6 + 4))
            self.positions = self.positions + self.rng.normal(0.0, 1.0, (n, 3)) * (h * position_std)
            rotation = self.rng.normal(0.0, 1.0, (n, 3)) * (h * rotation_std)
            self.orientations = normalise_quaternion(
                quaternion_multiply(self.orientations, quaternion_from_rotation_vector(rotation)))
        self.resamples += 1

    def _diffuse(self):
        n = self.num_particles
        self.positions = self.positions + self.rng.normal(0.0, 1.0, (n, 3)) * self.diffusion_position
        rotation = self.rng.normal(0.0, 1.0, (n, 3)) * self.diffusion_rotation
        self.orientations = normalise_quaternion(
            quaternion_multiply(self.orientations, quaternion_from_rotation_vector(rotation)))

    def update(self, observed_position, observed_orientation):
        """Fold in one observation (position in m, quaternion ``[x, y, z, w]``)."""
        observed_orientation = normalise_quaternion(observed_orientation)
        if not self.initialised:
            self._initialise(observed_position, observed_orientation)
        else:
            if self.effective_sample_size() < self.resample_threshold * self.num_particles:
                self._resample()
            self._diffuse()
        self.log_weights = self.log_weights + self.noise.log_likelihood(
            self.positions, self.orientations, observed_position, observed_orientation)
        # Keep the log weights bounded: subtract the maximum (the weights do not change).
        self.log_weights = self.log_weights - np.max(self.log_weights)
        self.updates += 1

    def best(self, count):
        """The ``count`` particles of highest weight, best first.

        @return (positions count x 3, quaternions count x 4, weights count) with the weights
            normalised over the whole particle set; ties keep the particle order (stable sort).
        """
        if not self.initialised:
            raise RuntimeError("the particle filter has no observation yet")
        count = min(int(count), self.num_particles)
        if count < 1:
            raise ValueError("count must be >= 1")
        order = np.argsort(-self.log_weights, kind="stable")[:count]
        return self.positions[order].copy(), self.orientations[order].copy(), self.weights[order]

    def mean(self):
        """Weighted mean position and (sign-aligned, renormalised) mean quaternion."""
        w = self.weights
        position = np.sum(self.positions * w[:, None], axis=0)
        q = self.orientations * np.where(self.orientations.dot(self.orientations[np.argmax(w)]) < 0, -1.0, 1.0)[:, None]
        return position, normalise_quaternion(np.sum(q * w[:, None], axis=0))

    def covariance(self):
        """Weighted 6x6 covariance of the particles about :meth:`mean`, in REP-103 order as
        geometry_msgs/PoseWithCovariance carries it: x, y, z (m), then the rotation vectors
        ``log(q_k * mean^-1)`` about the fixed (world) axes (rad). Row-major 6x6 array."""
        w = self.weights
        position, orientation = self.mean()
        dp = self.positions - position
        r = quaternion_multiply(self.orientations, quaternion_conjugate(orientation))
        r = r * np.where(r[:, 3] < 0, -1.0, 1.0)[:, None]  # q and -q: the shorter way round
        dr = rotation_vector_from_quaternion(r)
        d = np.concatenate([dp, dr], axis=1)
        c = (d * w[:, None]).T.dot(d)
        return 0.5 * (c + c.T)

    def estimate(self):
        """(mean position, mean quaternion, 6x6 covariance): the filter's own distribution."""
        position, orientation = self.mean()
        return position, orientation, self.covariance()
