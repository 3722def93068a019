"""The actors section without Blender: errors name file, line and key; resolution is seeded,
complete and idempotent; motion curves keep their rates and speeds."""
from __future__ import annotations

import textwrap

import numpy as np
import pytest
import yaml

from generator.humans.actions import ACTIONS
from generator.humans.body import macros_of, resolve_body
from generator.humans.mesh import build_body, dressed, vertex_normals
from generator.humans.motion import actor_state
from generator.humans.pose import solve_pose
from generator.humans.regions import dominant_bones, garment_offsets
from generator.humans.spec import resolve_actors
from clipformat.yaml_loader import SpecError, parse_yaml_text

SCENE = {"duration": 6.0, "world": {"extent_m": [40.0, 40.0]}, "camera": {"fps": 30.0}}
GOOD = textwrap.dedent("""\
    actors:
      - id: 1
        position: [0.0, 1.0]
        timeline:
          - {action: stand, start_s: 0.0, end_s: 2.0}
          - {action: wave_both, start_s: 2.0, rate_hz: 1.2}
      - id: 2
        path: [[-5.0, 0.0], [5.0, 0.0]]
        action: {name: walk, speed_mps: 1.4}
    """)


def resolve(text, seed=3, scene=SCENE):
    return resolve_actors(parse_yaml_text(text, "scene.yaml"), ("actors",), scene, np.random.default_rng(seed))


@pytest.mark.parametrize("old,new,line,key,words", [
    ("action: wave_both,", "action: wave_bothh,", 6, "actors[0].timeline[1].action", "unknown action 'wave_bothh'"),
    ("rate_hz: 1.2", "rate_hz: -1.2", 6, "actors[0].timeline[1].rate_hz", "must be a positive rate"),
    ("position: [0.0, 1.0]", "position: [0.0, 25.0]", 3, "actors[0].position", "outside the world"),
    ("[5.0, 0.0]]", "[50.0, 0.0]]", 8, "actors[1].path[1]", "outside the world"),
    ("start_s: 2.0, rate", "start_s: 1.5, rate", 6, "actors[0].timeline[1].start_s", "overlaps the previous segment"),
    ("end_s: 2.0}", "end_s: -2.0}", 5, "actors[0].timeline[0].end_s", "a time in seconds"),
    ("speed_mps: 1.4", "speed_mps: 14", 9, "actors[1].action.speed_mps", "walking speed"),
    ("- id: 2", "- id: 1", 7, "actors[1].id", "used by another actor"),
    ("rate_hz: 1.2}", "rate_hz: 1.2, style: kth}", 6, "actors[0].timeline[1].style", "must be one of overhead, raise_lower"),
    ("speed_mps: 1.4}", "speed_mps: 1.4, style: raise_lower}", 9, "actors[1].action.style", "walk has one form only"),
    ("rate_hz: 1.2}", "rate_hz: 2.0, style: raise_lower}", 6, "actors[0].timeline[1].rate_hz", "a rate in Hz for wave_both"),
])
def test_bad_actors_name_file_line_and_key(old, new, line, key, words):
    assert old in GOOD
    with pytest.raises(SpecError) as err:
        resolve(GOOD.replace(old, new))
    message = str(err.value)
    assert message.startswith(f"scene.yaml:{line}: key '{key}'"), message
    assert words in message


def test_resolution_is_seeded_complete_and_idempotent():
    first = resolve(GOOD)
    assert first == resolve(GOOD)
    assert first != resolve(GOOD, seed=4)
    again = resolve(yaml.safe_dump({"actors": first}), seed=99)
    assert again == first
    waver, walker = first
    assert [s["action"] for s in waver["timeline"]] == ["stand", "wave_both"]
    assert waver["timeline"][-1]["end_s"] == SCENE["duration"]
    for key in ("sex", "height_m", "age_years", "skin_tone", "upper", "lower", "hair", "headwear"):
        assert key in waver["body"]
    assert walker["timeline"][0]["rate_hz"] == pytest.approx(0.97)


def test_a_garment_thickness_out_of_range_names_its_key():
    thick = GOOD.replace("    position: [0.0, 1.0]\n", "    position: [0.0, 1.0]\n    body: {upper: {thickness_cm: 9}}\n")
    with pytest.raises(SpecError) as err:
        resolve(thick)
    assert str(err.value).startswith("scene.yaml:4: key 'actors[0].body.upper.thickness_cm'"), str(err.value)
    assert "a thickness in centimetres between 0 and 8" in str(err.value)


def test_a_garment_thickness_leaves_the_seeded_draws_alone():
    plain, thick = (resolve(GOOD.replace("    position: [0.0, 1.0]\n", f"    position: [0.0, 1.0]\n{extra}"))
                    for extra in ("", "    body: {upper: {thickness_cm: 2.5}}\n"))
    assert plain[0]["body"]["upper"].pop("thickness_cm") == 0.0
    assert thick[0]["body"]["upper"].pop("thickness_cm") == 2.5
    assert plain == thick


def test_vertex_normals_of_a_cube_point_out_through_its_corners():
    corners = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    faces = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]]  # outward CCW
    normals = vertex_normals(corners, faces)
    assert np.allclose(normals, (corners - 0.5) / np.linalg.norm(corners - 0.5, axis=1, keepdims=True))


def test_clothes_stand_off_the_skin_by_their_thickness():
    look = resolve_body({"upper": {"length": "long", "thickness_cm": 3.0}, "lower": {"thickness_cm": 1.0}},
                        np.random.default_rng(1))
    body = build_body(macros_of(look), look["height_m"])
    worn = dressed(body, garment_offsets(body, look)).vertices
    bones = dominant_bones(body.weights, len(body.vertices))

    def radius(points, bone):  # distance from the bone's axis, m
        head, tail = (np.asarray(body.bones[bone][k]) for k in ("head", "tail"))
        axis = (tail - head) / np.linalg.norm(tail - head)
        rel = points - head
        return np.median(np.linalg.norm(rel - np.outer(rel @ axis, axis), axis=1))

    for bone, thickness in (("upperarm_l", 0.03), ("lowerarm_r", 0.03), ("thigh_l", 0.01)):
        on = [i for i, b in enumerate(bones) if b == bone]
        assert radius(worn[on], bone) - radius(body.vertices[on], bone) == pytest.approx(thickness, rel=0.15)
    skin = [i for i, b in enumerate(bones) if b.startswith(("hand", "head"))]
    assert np.array_equal(worn[skin], body.vertices[skin])


def test_every_action_poses_a_body_with_feet_on_the_ground():
    body = build_body({"gender": 0.5, "age": 0.5, "muscle": 0.5, "weight": 0.5}, 1.75)
    for name in ACTIONS:
        actor = resolve(f"actors:\n  - position: [0, 0]\n    action: {name}\n")[0]
        for t in np.linspace(0.0, 5.0, 11):
            _, offset, fk = solve_pose(body.bones, actor_state(actor, t).params)
            lowest = min(fk[k][n][2] for k in ("head", "tail") for n in ("ball_l", "ball_r"))
            assert -0.02 < lowest < 0.25, (name, t, lowest)
            head = fk["tail"]["head"][2]
            assert 0.9 < head < 1.85, (name, t, head)


def test_wave_hand_trajectory_has_the_requested_rate():
    """Plain-Python forward kinematics (the rendered check is in test_humans_render.py)."""
    body = build_body({"gender": 0.0, "age": 0.5, "muscle": 0.5, "weight": 0.5}, 1.65)
    actor = resolve("actors:\n  - position: [0, 0]\n    action: {name: wave_both, rate_hz: 1.7}\n")[0]
    t = np.arange(0, 6.0, 1 / 30)
    x = np.array([solve_pose(body.bones, actor_state(actor, ti).params)[2]["head"]["hand_l"][0] for ti in t])
    spec = np.abs(np.fft.rfft((x - x.mean()) * np.hanning(len(x)), 16 * len(x)))
    freq = np.fft.rfftfreq(16 * len(x), 1 / 30)[np.argmax(spec)]
    assert abs(freq - 1.7) / 1.7 < 0.02


def test_raise_lower_wave_lifts_the_hands_over_the_head_and_keeps_moving():
    """wave_both's KTH form (0.5 Hz by default): up from the sides in half a cycle, the hands
    together over the head at the top, down in the other half; still only at the turns, as the
    real clip's motion image (empty in 9 of 238 frames); the truth still calls it wave_both."""
    body = build_body({"gender": 0.5, "age": 0.5, "muscle": 0.5, "weight": 0.5}, 1.75)
    actor = resolve("actors:\n  - position: [0, 0]\n    action: {name: wave_both, style: raise_lower, "
                    "phase_deg: 0, variation: 0}\n")[0]
    segment = actor["timeline"][0]
    assert (segment["style"], segment["rate_hz"], segment["amplitude_deg"]) == ("raise_lower", 0.5, 153.0)
    t = np.arange(0, 6.0, 1 / 25)
    states = [actor_state(actor, ti) for ti in t]
    assert {(s.action, s.gesture_active, s.gesture_rate_hz) for s in states} == {("wave_both", True, 0.5)}
    fk = [solve_pose(body.bones, s.params)[2] for s in states]
    above_head = np.array([min(f["head"]["hand_l"][2], f["head"]["hand_r"][2]) - f["tail"]["head"][2] for f in fk])
    hanging = np.array([max(f["head"]["hand_l"][2], f["head"]["hand_r"][2]) < 1.0 for f in fk])
    u = (t * 0.5) % 1.0
    assert np.all(above_head[(u > 0.4) & (u < 0.6)] > 0)       # both hands over the head at the top
    assert np.all(hanging[(u < 0.08) | (u > 0.92)])             # by the sides at the bottom
    assert not hanging[(u > 0.2) & (u < 0.8)].any()
    step = np.linalg.norm(np.diff([f["head"]["hand_l"] for f in fk], axis=0), axis=1)
    assert (step < 0.1 * step.max()).mean() < 0.1               # nearly still in under 10 % of the frames


def test_walker_keeps_speed_and_stays_in_the_world():
    actor = resolve("actors:\n  - position: [15, 0]\n    heading_deg: 0\n    action: {name: run, speed_mps: 4.0}\n")[0]
    pos = np.array([actor_state(actor, t).position for t in np.arange(0, 6.0, 0.1)])
    assert np.all(np.abs(pos) <= 20.0)
    steps = np.linalg.norm(np.diff(pos, axis=0), axis=1) / 0.1
    assert np.median(steps) == pytest.approx(4.0, rel=1e-6)


def test_a_gaits_amplitude_scales_its_swing():
    """Walk and run amplitudes are relative to the stride's own swing (default 1.0)."""
    def hip_swing(amplitude):
        actor = resolve("actors:\n  - path: [[-5, 0], [5, 0]]\n    timeline:\n"
                        f"      - {{action: walk, speed_mps: 1.4, amplitude_deg: {amplitude}}}\n")[0]
        return max(abs(actor_state(actor, t).params.hip_flex["l"]) for t in np.arange(0.5, 3.0, 1 / 30))
    assert hip_swing(1.5) == pytest.approx(3 * hip_swing(0.5), rel=1e-6)
    assert hip_swing(1.0) == pytest.approx(2 * hip_swing(0.5), rel=1e-6)


def test_silhouette_counts_pixel_centres_like_a_brute_force_test():
    from generator.humans.truth import silhouette_pixels
    rng = np.random.default_rng(1)
    centres = rng.uniform(5, 60, (600, 1, 2))
    uv = (centres + rng.uniform(-4.0, 4.0, (600, 3, 2))).reshape(-1, 2)
    tris = np.arange(len(uv)).reshape(-1, 3)
    ys, xs = np.mgrid[0:70, 0:70] + 0.5
    pts = np.stack([xs.ravel(), ys.ravel()], axis=1)
    hit = np.zeros(len(pts), bool)
    for t in uv[tris]:
        e = [(t[(i + 1) % 3, 0] - t[i, 0]) * (pts[:, 1] - t[i, 1])
             - (t[(i + 1) % 3, 1] - t[i, 1]) * (pts[:, 0] - t[i, 0]) for i in range(3)]
        hit |= ((e[0] >= 0) & (e[1] >= 0) & (e[2] >= 0)) | ((e[0] <= 0) & (e[1] <= 0) & (e[2] <= 0))
    assert silhouette_pixels(uv, np.ones(len(uv)), tris, cull_back=False) == hit.sum() > 1000
    square = np.array([[10.0, 10.0], [20.0, 10.0], [20.0, 20.0], [10.0, 20.0]])
    assert silhouette_pixels(square, np.ones(4), np.array([[0, 1, 2], [0, 2, 3]]), cull_back=False) == 100
