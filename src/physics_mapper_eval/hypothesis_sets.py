"""Which particles of each filter become an object's hypotheses H_i (Sec. III-A).

The report hands "the particle filter hypotheses" to the search without saying which. Two
readings, both keeping the filter's best particle as rank 1 (so C_1 is the report's baseline,
"the best hypothesis of each particle filter"):

- ``top``: the M particles of highest weight (the demo's ``ParticleFilter.best``). Right after
  a resampling step the weights only carry the latest observation, so these M particles sit
  together on the side of the cloud nearest that observation.
- ``spread``: the best particle plus M - 1 distinct particles drawn in proportion to their
  weights (without replacement), so that H_i covers the posterior, not one corner of it.

Probabilities are the particles' normalised weights; the search normalises them over the M.
"""

import numpy as np

MODES = ("top", "spread")


def select(particle_filter, count, mode, rng):
    """(positions, orientations, weights) of ``count`` particles, by decreasing weight."""
    if mode == "top":
        return particle_filter.best(count)
    if mode != "spread":
        raise ValueError("hypothesis mode must be one of %s, got '%s'" % (MODES, mode))
    weights = particle_filter.weights
    best = int(np.argmax(weights))
    others = np.delete(np.arange(weights.size), best)
    p = weights[others]
    if np.sum(p) <= 0.0:
        p = np.full(others.size, 1.0)
    p = p / np.sum(p)
    drawn = rng.choice(others, size=min(count - 1, others.size), replace=False, p=p)
    chosen = np.concatenate([[best], drawn])
    chosen = chosen[np.argsort(-weights[chosen], kind="stable")]
    return (particle_filter.positions[chosen].copy(), particle_filter.orientations[chosen].copy(),
            weights[chosen].copy())


def scene_hypotheses(perception, count, mode, rng):
    """One (positions, orientations, weights) per object of a SimulatedPerception after a step."""
    return [select(pf, count, mode, rng) for pf in perception.filters]
