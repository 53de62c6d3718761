"""How the push-recovery family reads a parameter set made for the paper's model.

Every named set (``literature``, ``calibrated``, ``paper-like``) runs with both families. The
push family reads the shared settings (strength model and velocity factor, ``velocity_scale``,
``velocity_hold_deg_s``, ``sign_rule``, ``inc_form``, ``shoulder_x``, the overrides) and its own
(``push_arms``, ``hand_contact``, the recovery settings, ...). Two kinds of paper setting are
read differently, and each is said in one line by :func:`notes` (the command line and the sweep
print them on stderr):

* ``torso_rule: step`` -- the paper model's best torso angle at every 1 deg of the rim (an upper
  bound, the calibrated and paper-like sets' reading). A push holds the shoulder still while the
  hand is on the rim, so the finest rule the push sprint has is a new torso angle at every push:
  ``step`` is read as ``cycle`` (:data:`TORSO_RULE`). A ``torso_rule`` passed explicitly to
  :func:`rcmodel.model.push.sprint.simulate` must be ``cycle`` or ``fixed``.
* settings of the paper's energy balance that the push model has no place for, left unread
  (:data:`PAPER_ONLY`): ``energy_per`` and ``arms`` (the push model integrates both arms' force,
  ``push_arms``, against the resistance in time), ``push_direction`` (the hand moves with the rim),
  ``start_rule`` (a push race starts from rest, push by push) and ``alpha_label`` (a reporting
  frame). A value other than the default is named in a note.
"""

from __future__ import annotations

import dataclasses

#: The set's ``torso_rule`` -> the push sprint's rule.
TORSO_RULE = {"cycle": "cycle", "fixed": "fixed", "step": "cycle"}
#: Settings of the paper's model that the push family does not read.
PAPER_ONLY = ("energy_per", "arms", "push_direction", "start_rule", "alpha_label")


def torso_rule(params) -> str:
    """The push sprint's torso rule for a parameter set (``step`` read as ``cycle``)."""
    return TORSO_RULE[params.torso_rule]


def notes(params) -> list[str]:
    """One line per setting of ``params`` that the push family reads differently or not at all."""
    name = params.name
    out = []
    if torso_rule(params) != params.torso_rule:
        out.append(f"parameter set {name!r}: torso_rule = {params.torso_rule!r} (the paper model's "
                   "best torso angle at every 1 deg) is read by the push model as "
                   f"{torso_rule(params)!r}, the best torso angle per push (the shoulder holds "
                   "still while the hand is on the rim)")
    defaults = {f.name: f.default for f in dataclasses.fields(type(params))}
    unread = [f"{k} = {getattr(params, k)!r}" for k in PAPER_ONLY
              if getattr(params, k) != defaults[k]]
    if unread:
        out.append(f"parameter set {name!r}: {', '.join(unread)}: a reading of the paper's model "
                   "that the push model does not use")
    return out
