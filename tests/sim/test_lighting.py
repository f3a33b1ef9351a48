"""Lighting steps (sim/lighting.py): the schedule, its errors, and a rendered ground that brightens by the factor
MuJoCo's lighting model predicts."""

from __future__ import annotations

import numpy as np
import pytest

from rigbench.sim.cameras import CameraSpec
from rigbench.sim.lighting import LightingError, LightSchedule, LightStep, apply_lighting, light_scale
from rigbench.sim.render import TiledRenderer, ViewRequest
from rigbench.sim.world import World, WorldConfig

# Straight down onto open paving of courtyard 1 (x in [-6, -2], y in [-6, -4]: no path, lawn, marker or bench).
DOWN = CameraSpec("down", 64, 48, 20.0, 30.0, kind="rgb", mount="world", pos_m=(-4.0, -5.2, 3.0), pitch_deg=-90.0)


def _world() -> World:
    return World.build(WorldConfig(scene="courtyard1", robot=None, rig=None, cameras=(DOWN,)))


def _lit_colour(world: World, scales: dict[str, float]) -> np.ndarray:
    """(3,) the fixed-function lit colour of an upward-facing Lambertian surface of material rgba 1: the headlight's
    ambient (sim/visual.py) plus, per light, its ambient and its diffuse times the cosine to the light, each light at
    `scales[name]` of what the model holds now."""
    m = world.model
    total = np.array(m.vis.headlight.ambient, np.float64)
    for k in range(m.nlight):
        s = scales.get(m.light(k).name, 1.0)
        cos = max(0.0, -float(m.light_dir[k] @ (0.0, 0.0, 1.0)) / float(np.linalg.norm(m.light_dir[k])))
        total += s * (m.light_ambient[k] + m.light_diffuse[k] * cos)
    return total


def test_the_ground_brightens_by_the_predicted_factor_after_the_step() -> None:
    world = _world()
    # A cloud over the sun until 1 s (half its light), then sunshine: the step the paper's background model failed on.
    steps = [LightStep("sun", 0.0, 0.5), LightStep("sun", 1.0, 1.0)]
    expected = _lit_colour(world, {"sun": 1.0}) / _lit_colour(world, {"sun": 0.5})
    rgba = world.model.mat_rgba[world.model.material("paving").id, :3]
    assert np.all(rgba * _lit_colour(world, {}) < 1.0)  # below GL's clamp of the lit colour: the factor is exact
    schedule = LightSchedule.for_model(world.model, steps)
    with TiledRenderer(world.model, [ViewRequest("down", 64, 48)]) as renderer:
        apply_lighting(world.model, schedule, 0.5)
        before = renderer.render(world.data)["down"].image.astype(np.float64)
        apply_lighting(world.model, schedule, 1.5)
        after = renderer.render(world.data)["down"].image.astype(np.float64)
    assert before.mean() > 60  # the view is the paving, lit
    ratio = after.reshape(-1, 3).sum(axis=0) / before.reshape(-1, 3).sum(axis=0)
    # Pixels are uint8: rounding each of ~3000 pixels by up to 0.5 grey level moves a sum by far less than 0.5 %.
    np.testing.assert_allclose(ratio, expected, rtol=0.005)
    assert np.all(expected > 1.2)  # a real step, not a flicker


def test_a_step_scales_the_light_as_built_diffuse_and_ambient() -> None:
    world = _world()
    m = world.model
    sun = m.light("sun").id
    m.light_ambient[sun] = (0.1, 0.1, 0.1)  # so that the ambient part shows too
    built_diffuse, built_ambient = m.light_diffuse[sun].copy(), m.light_ambient[sun].copy()
    schedule = LightSchedule.for_model(m, [LightStep("sun", 2.0, 0.25), LightStep("sun", 1.0, 3.0)])
    for t_s, scale in ((0.0, 1.0), (0.999, 1.0), (1.0, 3.0), (1.5, 3.0), (2.0, 0.25), (100.0, 0.25), (1.2, 3.0)):
        apply_lighting(m, schedule, t_s)  # any order: each call sets the light from its intensity as built
        np.testing.assert_allclose(m.light_diffuse[sun], built_diffuse * scale, rtol=1e-6)
        np.testing.assert_allclose(m.light_ambient[sun], built_ambient * scale, rtol=1e-6)
    sky = m.light("sky_1").id
    assert np.all(m.light_diffuse[sky] == m.light_diffuse[m.light("sky_2").id])  # lights without steps untouched


def test_light_scale_is_the_latest_step_at_or_before_t() -> None:
    times, scales = (1.0, 2.0, 5.0), (0.4, 1.0, 2.0)
    assert [light_scale(times, scales, t) for t in (0.0, 1.0, 1.99, 2.0, 4.0, 5.0, 9.0)] == [
        1.0, 0.4, 0.4, 1.0, 1.0, 2.0, 2.0]
    assert light_scale((), (), 3.0) == 1.0


def test_bad_steps_are_refused_naming_the_field() -> None:
    world = _world()
    with pytest.raises(LightingError, match=r"no light 'moon'.*\['sun', 'sky_1', 'sky_2'\]"):
        LightSchedule.for_model(world.model, [LightStep("moon", 1.0, 0.5)])
    with pytest.raises(LightingError, match="two steps at the same time"):
        LightSchedule.for_model(world.model, [LightStep("sun", 1.0, 0.5), LightStep("sun", 1.0, 0.7)])
    with pytest.raises(LightingError, match="LightStep.scale"):
        LightStep("sun", 1.0, -0.5)
    with pytest.raises(LightingError, match="LightStep.at_s"):
        LightStep("sun", float("nan"), 0.5)
    with pytest.raises(ValueError, match="LightStep.light"):  # LightingError is a ValueError
        LightStep("", 1.0, 0.5)
