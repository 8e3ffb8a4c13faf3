"""The loop closed: the physics mapper's result fed back into the perception's particle filters
(docs/demo.md, "Feedback"). ROS-free: simulated_perception.py calls it with the fields of a
ConfigurationResult, the evaluation (physics_mapper_eval.refinement_experiment) with the
solver's result.

Two steps per filter, after a search over the hypotheses the filter sent:

1. **Reweighting.** Every particle takes the physics evidence of its nearest hypothesis (by
   position): the likelihood ratio ``p(h | valid) / p(h)``, the physics posterior divided by the
   hypothesis' prior as the search normalised it (the particle's own weight already holds the
   prior), scaled to at most 1 and floored at ``floor`` so that no particle is ruled out by one
   search. Nothing changes when the posterior is empty (no valid configuration tested).
2. **Re-seeding.** When the refined poses pass both tests, the ``reseed_fraction`` of particles
   of lowest weight are redrawn around the object's refined pose (Gaussian, ``reseed_sigma_m``
   and ``reseed_rotation_sigma_rad`` per axis; 0: the filter's own weighted spread) with the
   filter's mean weight: a physically
   informed proposal, which the next observation then weighs like every other particle.

The filters stay the perception's own: the observation model and the resampling are untouched.
"""

import numpy as np

from .geometry import normalise_quaternion, quaternion_from_rotation_vector, quaternion_multiply


class FeedbackSettings(object):
    """The feedback's parameters (the demo's ``~feedback_*`` parameters)."""

    FIELDS = ("floor", "reseed_fraction", "reseed_sigma_m", "reseed_rotation_sigma_rad")

    def __init__(self, floor=0.1, reseed_fraction=0.2, reseed_sigma_m=0.005, reseed_rotation_sigma_rad=0.01):
        self.floor = float(floor)
        self.reseed_fraction = float(reseed_fraction)
        self.reseed_sigma_m = float(reseed_sigma_m)
        self.reseed_rotation_sigma_rad = float(reseed_rotation_sigma_rad)
        self.validate()

    def validate(self):
        if not 0.0 < self.floor <= 1.0:
            raise ValueError("feedback floor must be in (0, 1], got %s" % self.floor)
        if not 0.0 <= self.reseed_fraction <= 1.0:
            raise ValueError("feedback reseed_fraction must be in [0, 1], got %s" % self.reseed_fraction)
        if not (self.reseed_sigma_m >= 0.0 and self.reseed_rotation_sigma_rad >= 0.0):
            raise ValueError("feedback reseed sigmas must be >= 0")
        return self


def reweight(particle_filter, hypothesis_positions, prior, posterior, floor):
    """Step 1 on one filter. ``hypothesis_positions`` (M x 3), ``prior`` and ``posterior`` (M)
    index the hypotheses the filter sent. @return False when there was nothing to apply."""
    posterior = np.asarray(posterior, dtype=float)
    prior = np.asarray(prior, dtype=float)
    hypotheses = np.asarray(hypothesis_positions, dtype=float)
    if posterior.size == 0 or posterior.size != prior.size or hypotheses.shape[0] != posterior.size:
        return False
    prior = prior / np.sum(prior) if np.sum(prior) > 0.0 else np.full(prior.size, 1.0 / prior.size)
    ratio = np.where(prior > 0.0, posterior / np.maximum(prior, 1e-300), 0.0)
    if not np.max(ratio) > 0.0:
        return False
    factor = np.maximum(ratio / np.max(ratio), floor)
    d2 = np.sum((particle_filter.positions[:, None, :] - hypotheses[None, :, :]) ** 2, axis=2)
    nearest = np.argmin(d2, axis=1)
    particle_filter.log_weights = particle_filter.log_weights + np.log(factor[nearest])
    particle_filter.log_weights = particle_filter.log_weights - np.max(particle_filter.log_weights)
    return True


def reseed(particle_filter, position, orientation, settings, rng):
    """Step 2 on one filter: around ``position`` (3), ``orientation`` ([x, y, z, w]).
    @return the number of particles redrawn."""
    n = particle_filter.num_particles
    count = int(round(settings.reseed_fraction * n))
    if count < 1:
        return 0
    weights = particle_filter.weights
    worst = np.argsort(weights, kind="stable")[:count]
    mean_log_weight = float(np.log(np.mean(weights)) + np.max(particle_filter.log_weights))
    position_std, rotation_std = particle_filter._spread()
    sigma_p = settings.reseed_sigma_m if settings.reseed_sigma_m > 0.0 else position_std
    sigma_r = settings.reseed_rotation_sigma_rad if settings.reseed_rotation_sigma_rad > 0.0 else rotation_std
    particle_filter.positions[worst] = np.asarray(position, dtype=float) + rng.normal(0.0, 1.0, (count, 3)) * sigma_p
    rotation = rng.normal(0.0, 1.0, (count, 3)) * sigma_r
    base = np.tile(normalise_quaternion(np.asarray(orientation, dtype=float)), (count, 1))
    particle_filter.orientations[worst] = normalise_quaternion(
        quaternion_multiply(base, quaternion_from_rotation_vector(rotation)))
    particle_filter.log_weights[worst] = mean_log_weight
    particle_filter.log_weights = particle_filter.log_weights - np.max(particle_filter.log_weights)
    return count


def apply_feedback(filters, sent, posteriors, refined_poses, refined_valid, settings, rng):
    """Both steps on every filter.

    @param filters the perception's ParticleFilter list, in the result's object order
    @param sent per filter, (positions M x 3, probabilities M) of the hypotheses it sent
    @param posteriors per filter, the physics posterior (M, or empty)
    @param refined_poses per filter, (position, quaternion [x, y, z, w]), or empty
    @param refined_valid the refined poses pass both tests
    @return dict: how many filters were reweighted and particles re-seeded
    """
    out = {"reweighted": 0, "reseeded": 0}
    for k, pf in enumerate(filters):
        if not pf.initialised:
            continue
        positions, prior = sent[k]
        if k < len(posteriors) and reweight(pf, positions, prior, posteriors[k], settings.floor):
            out["reweighted"] += 1
        if refined_valid and k < len(refined_poses) and refined_poses[k] is not None:
            out["reseeded"] += reseed(pf, refined_poses[k][0], refined_poses[k][1], settings, rng)
    return out


class FeedbackLoop(object):
    """What simulated_perception.py keeps between a cycle and the result computed from it: the
    hypotheses each filter sent, by stamp (the node answers the newest input, perhaps a cycle
    late), and the settings. ROS-free: the script converts the messages."""

    def __init__(self, perception, settings=None, seed=0, keep=10):
        self.perception = perception
        self.settings = (settings or FeedbackSettings()).validate()
        self.rng = np.random.default_rng([int(seed), 2])
        self.keep = int(keep)
        self.sent = {}  # stamp key -> {object_id: (positions, probabilities)}
        self.applied = 0

    def remember(self, stamp_key, estimates):
        self.sent[stamp_key] = {e.object_id: (np.array(e.positions), np.array(e.probabilities)) for e in estimates}
        for old in sorted(self.sent)[:-self.keep]:
            del self.sent[old]

    def on_result(self, stamp_key, object_ids, posteriors, refined_poses, refined_valid):
        """A result for the hypotheses sent at ``stamp_key``: posteriors by object id, refined poses
        in ``object_ids`` order. @return the apply_feedback counts, or None (unknown stamp)."""
        sent = self.sent.get(stamp_key)
        if sent is None:
            return None
        ids = [o.object_id for o in self.perception.scene.objects]
        filters, hyps, posts, refined = [], [], [], []
        for k, object_id in enumerate(ids):
            if object_id not in sent or object_id not in object_ids:
                continue
            j = object_ids.index(object_id)
            filters.append(self.perception.filters[k])
            hyps.append(sent[object_id])
            posts.append(posteriors[j] if j < len(posteriors) else [])
            refined.append(refined_poses[j] if j < len(refined_poses) else None)
        self.applied += 1
        return apply_feedback(filters, hyps, posts, refined, refined_valid, self.settings, self.rng)
