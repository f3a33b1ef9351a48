"""The activity truth rule: which of paper 002's Table 1 classes (`Activity`, the vocabulary the algorithms share) a
scripted person is doing at an instant, from what the script makes them do.

The area of interest is not applied here: it depends on where the person is, not on what they do, and the scorer
applies it with `most_urgent` from the true position and the scenario's polygon.
"""

from __future__ import annotations

from typing import Literal

from rigbench.algorithms.types import WALKING_TOP_SPEED_M_S, Activity
from rigbench.sim.people.script import Action, Fall, GetUp, LieDown, Loiter, Stand, WaitUntil, Walk

Down = Literal["fallen", "bench"]
LiePhase = Literal["approach", "turn", "sit", "lie", "hold"]

# A person getting up from a fall still counts as fallen until their body is nearer upright than lying (45 degrees):
# chosen (paper 002 gives no rule), the same half-way mark either way, so the label flips once.
RISEN_FALL_FRACTION = 0.5


def true_activity(action: Action | None, *, down: Down | None, lie_phase: LiePhase | None, fall_fraction: float,
                  bench_s: float, loiter_s: float, action_s: float = 0.0) -> Activity:
    """The Activity truth label of a scripted person.

    The rule, in order:
      * Fall, and any time lying after a fall (Stand or WaitUntil before the GetUp, or the script's end): FALLEN.
        GetUp from a fall: FALLEN while the body is more than 45 degrees from upright, then STOPPED.
      * On a bench (LieDown from sitting down on, the time lying after it; paper 002, 3.3.1.2 sequence 6: "the
        system classified the pedestrian as loitering once he or she had remained on the bench for an extended
        period"): STOPPED until `loiter_s` seconds after sitting down, then LOITERING. GetUp from a bench: STOPPED.
      * Walk, and LieDown's walk to the bench: RUNNING faster than WALKING_TOP_SPEED_M_S (2.25 m/s, paper 002,
        section 3.2), WALKING otherwise, whatever the gait looks like (the figure changes gait at RUN_SPEED_M_S).
      * Loiter, Stand and WaitUntil: LOITERING once the action has lasted `loiter_s` (paper 002, 3.2.3: a pedestrian
        "loiters in the area for a long period of time": loitering is a duration, the scenario's; the classifier
        is given the same one); before that a Loiter's slow wander is WALKING and standing is STOPPED.
      * Everything else (Turn, RaiseHand, Pick, Place, CoverLens, LieDown's turn at the bench, before the script
        starts and after it ends standing): STOPPED.

    Args:
      action: the action being played, None before the script starts and after it ends.
      down: "fallen" or "bench" while the person lies after a Fall or a LieDown (until GetUp ends), else None.
      lie_phase: the part of a LieDown being played, None outside one.
      fall_fraction: 0 upright .. 1 lying, of a fall (GetUp from a fall plays it backwards).
      bench_s: seconds since the person sat down on a bench (used only on one).
      loiter_s: the scenario's loitering time, seconds.
      action_s: seconds since the action being played began.
    """
    if isinstance(action, Fall):
        return Activity.FALLEN
    if isinstance(action, GetUp):
        if down == "fallen" and fall_fraction > RISEN_FALL_FRACTION:
            return Activity.FALLEN
        return Activity.STOPPED
    if down == "fallen":
        return Activity.FALLEN
    if down == "bench" or lie_phase in ("sit", "lie", "hold"):
        return Activity.LOITERING if bench_s >= loiter_s else Activity.STOPPED
    if isinstance(action, (Walk, LieDown)) and (isinstance(action, Walk) or lie_phase == "approach"):
        return Activity.RUNNING if action.speed_m_s > WALKING_TOP_SPEED_M_S else Activity.WALKING
    if isinstance(action, (Loiter, Stand, WaitUntil)) and action_s >= loiter_s:
        return Activity.LOITERING
    if isinstance(action, Loiter):
        return Activity.RUNNING if action.speed_m_s > WALKING_TOP_SPEED_M_S else Activity.WALKING
    return Activity.STOPPED
