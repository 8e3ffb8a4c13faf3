"""Stable object identities for detections that carry none (docs/connect_your_detector.md, "Ids").

A detector reports, frame after frame, instances of classes, in no particular order. The node
needs one ``object_id`` per physical object: it is the object's tf frame, and the node's
hysteresis (``prefer_previous``) compares each object with its previous pose. So instances of
the same model are matched with the identities of the frames before by position:

- each live identity keeps the position where it was last seen and the time it was;
- the instances of a frame are matched with the live identities of their model by
  :func:`.gated_assignment.gated_assignment` (the nearest within ``gate_m``, Hungarian when
  several compete); a matched instance takes the identity's id, an unmatched one a new id
  ``<model>_<n>``, n counting from 1 per model and never reused while the tracker lives;
- an identity not seen for more than ``forget_after_sec`` is forgotten.

Positions are compared in one frame: that of the identities alive. An array in another frame
while some are alive is refused (:meth:`IdentityTracker.accepts_frame`); once all are forgotten
the next array's frame is taken. Time is the arrays' stamps (s), so a replayed bag gives the
same ids; a stamp more than ``CLOCK_JUMP_SEC`` older than the newest seen (a looped bag, a
restarted simulation) forgets every identity, as the node forgets its stored arrays.
"""

import math

import numpy as np

from .gated_assignment import gated_assignment

#: Default gate (m): the largest move of an object between two frames that keeps its id.
DEFAULT_GATE_M = 0.1
#: Default absence (s) after which an identity is forgotten: the node's max_hypothesis_age_sec,
#: so that the node has dropped the object's last array when its id can no longer come back.
DEFAULT_FORGET_AFTER_SEC = 5.0
#: A stamp this much older than the newest is a jump of the clock back (s), as in the node.
CLOCK_JUMP_SEC = 1.0


class Identity(object):
    """One live object identity."""

    def __init__(self, object_id, model, position, stamp_sec):
        self.object_id = object_id
        self.model = model
        self.position = np.asarray(position, dtype=float)
        self.last_seen_sec = stamp_sec


class IdentityTracker(object):
    """Gives every instance of a frame an id that stays while its object stays in view."""

    def __init__(self, gate_m=DEFAULT_GATE_M, forget_after_sec=DEFAULT_FORGET_AFTER_SEC):
        """@raise ValueError when gate_m is not finite and > 0 or forget_after_sec not finite and >= 0"""
        if not (math.isfinite(gate_m) and gate_m > 0.0):
            raise ValueError("association_gate_m is %s: must be finite and > 0" % gate_m)
        if not (math.isfinite(forget_after_sec) and forget_after_sec >= 0.0):
            raise ValueError("forget_after_sec is %s: must be finite and >= 0" % forget_after_sec)
        self.gate_m = float(gate_m)
        self.forget_after_sec = float(forget_after_sec)
        self.identities = []
        self.frame_id = None
        self.newest_sec = None
        self.counters = {}  # model -> last n given
        #: Identities forgotten, and clock jumps back seen (for the diagnostics).
        self.forgotten = 0
        self.clock_jumps = 0

    def accepts_frame(self, frame_id, stamp_sec):
        """True when an array in ``frame_id`` stamped ``stamp_sec`` can be associated: no
        identity is alive at that time, or they live in that frame."""
        self._forget(stamp_sec)
        return not self.identities or frame_id == self.frame_id

    def assign(self, frame_id, stamp_sec, instances):
        """Ids of one frame's instances.

        @param frame_id frame of the positions (must be accepted by :meth:`accepts_frame`)
        @param stamp_sec the frame's time (s)
        @param instances list of (model, position (3,)) in any order
        @return list of object ids, in the order of ``instances``, all different
        @raise ValueError for a frame the tracker does not accept now
        """
        if not self.accepts_frame(frame_id, stamp_sec):
            raise ValueError("frame '%s' while the identities alive are in '%s'" % (frame_id, self.frame_id))
        self.frame_id = frame_id
        ids = [None] * len(instances)
        for model in sorted(set(m for m, _ in instances)):
            members = [k for k, (m, _) in enumerate(instances) if m == model]
            self._assign_model(model, members, instances, stamp_sec, ids)
        return ids

    def _assign_model(self, model, members, instances, stamp_sec, ids):
        alive = [identity for identity in self.identities if identity.model == model]
        positions = [instances[k][1] for k in members]
        pairs = gated_assignment([identity.position for identity in alive], positions, self.gate_m)
        matched = {}
        for i, j in pairs:
            matched[j] = alive[i]
        for j, k in enumerate(members):
            identity = matched.get(j)
            if identity is None:
                identity = Identity(self._new_id(model), model, positions[j], stamp_sec)
                self.identities.append(identity)
            identity.position = np.asarray(positions[j], dtype=float)
            identity.last_seen_sec = max(identity.last_seen_sec, stamp_sec)
            ids[k] = identity.object_id

    def _new_id(self, model):
        n = self.counters.get(model, 0) + 1
        self.counters[model] = n
        return "%s_%d" % (model, n)

    def _forget(self, stamp_sec):
        if self.newest_sec is not None and stamp_sec < self.newest_sec - CLOCK_JUMP_SEC:
            self.clock_jumps += 1
            self.forgotten += len(self.identities)
            self.identities = []
            self.newest_sec = stamp_sec
        self.newest_sec = stamp_sec if self.newest_sec is None else max(self.newest_sec, stamp_sec)
        kept = [i for i in self.identities if stamp_sec - i.last_seen_sec <= self.forget_after_sec]
        self.forgotten += len(self.identities) - len(kept)
        self.identities = kept
