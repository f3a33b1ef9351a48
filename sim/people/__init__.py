"""People actors: persons built from primitives, animated kinematically from a script.

    configs = (PersonConfig("alice", start_xy_m=(1.8, 1.8), actions=(
                   Walk(to_camera="patrolbot/rig/front/left", distance_m=0.4),
                   Turn(face_camera="patrolbot/rig/front/left"),
                   CoverLens("patrolbot/rig/front/left", duration_s=3.0),
                   Walk(to_xy_m=(1.8, 1.8)))),)
    world = World.build(config, edit=[attach_people(configs)])
    people = People(world.model, world.data, configs, rng)
    for _ in range(steps):
        people.update(world.time_s)      # before each physics step
        world.step()

Parts are mocap bodies named `person.<name>.<part>` (see figure.py for why not '/'); `People.person_ids` maps
geoms to people for segmentation ground truth, `People.state` gives position, heading, velocity, the free-text action
and the Activity truth label (activity.py).
"""

from rigbench.sim.people.activity import true_activity
from rigbench.sim.people.figure import COVER_ZNEAR, PARTS, Figure, attach_people, body_name, person_of_body
from rigbench.sim.people.runtime import LOITER_S, RUN_SPEED_M_S, People, PersonState
from rigbench.sim.people.script import (Action, Clothing, CoverLens, Fall, GetUp, LieDown, Loiter, PeopleError,
                                        PersonConfig, Pick, Place, RaiseHand, Stand, Turn, WaitUntil, Walk)

__all__ = [
    "Action", "COVER_ZNEAR", "Clothing", "CoverLens", "Fall", "Figure", "GetUp", "LOITER_S", "LieDown", "Loiter",
    "PARTS", "People", "PeopleError", "PersonConfig", "PersonState", "Pick", "Place", "RUN_SPEED_M_S", "RaiseHand",
    "Stand", "Turn", "WaitUntil", "Walk", "attach_people", "body_name", "person_of_body", "true_activity",
]
