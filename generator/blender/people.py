"""People in the Blender scene: skinned MakeHuman bodies on the game_engine rig, posed per frame,
and their per-frame ground truth (docs/dataset-format.md, `persons`).

Frames: the body frame of generator/humans/mesh.py is each armature's object frame (z up, the
person faces -y). The armature object sits at the person's ground position, yawed so that -y
points along the heading. Camera: X_cam = R_wc @ X_world + t_wc, u ~ K @ X_cam (OpenCV axes,
pixel centres at +0.5).
"""
from __future__ import annotations

import math

import bpy
import numpy as np
from mathutils import Matrix

from generator.blender.people_look import assign_materials
from generator.humans.body import macros_of
from generator.humans.mesh import build_body, dressed
from generator.humans.motion import actor_state
from generator.humans.pose import DRIVEN_BONES, solve_pose
from generator.humans.regions import garment_offsets
from generator.humans.truth import instance_pixels, person_truth

UPPER_BONES = ("spine_02", "spine_03", "neck_01", "head", "clavicle", "upperarm", "lowerarm", "hand",
               "thumb", "index", "middle", "ring", "pinky")
DECIMATE_RATIO = 0.10
HAND_POINT_BONES = {"left": ("hand_l", "middle_01_l"), "right": ("hand_r", "middle_01_r")}


def scene_fps(resolved: dict) -> float:
    cam = resolved.get("camera") if isinstance(resolved.get("camera"), dict) else {}
    return float(cam.get("fps") or resolved.get("fps") or 30.0)


class Person:
    """One actor: its armature, its skinned mesh and its resolved spec."""

    def __init__(self, actor: dict, collection):
        self.actor = actor
        body = build_body(macros_of(actor["body"]), actor["body"]["height_m"])
        body = dressed(body, garment_offsets(body, actor["body"]))
        self.bones_rest = body.bones
        name = f"person_{actor['id']:03d}"
        self.armature = _make_armature(name, body, collection)
        self.mesh_obj = _make_mesh(name, body, collection)
        assign_materials(self.mesh_obj, body, actor["body"], name)
        _decimate(self.mesh_obj, DECIMATE_RATIO)
        self.upper_mask = _upper_vertex_mask(self.mesh_obj)
        self.triangles = _triangles(self.mesh_obj.data)
        self.mesh_obj.parent = self.armature
        mod = self.mesh_obj.modifiers.new("skin", "ARMATURE")
        mod.object = self.armature
        self.mesh_obj.pass_index = actor["instance_id"]
        self.rest_rot = {b.name: np.array(b.matrix_local.to_3x3()) for b in self.armature.data.bones}
        self.pose_bones = {pb.name: pb for pb in self.armature.pose.bones}
        for pb in self.armature.pose.bones:
            pb.rotation_mode = "QUATERNION"

    def pose(self, t: float) -> None:
        state = actor_state(self.actor, t)
        g, root_offset, _ = solve_pose(self.bones_rest, state.params)
        for name in DRIVEN_BONES:
            # Local rotation about the head, relative to the posed parent, in body axes
            # (R = G_parent^T G), expressed in the bone's rest axes Rb: Rb^T R Rb.
            rb = self.rest_rot[name]
            local = g[self.bones_rest[name]["parent"]].T @ g[name]
            self.pose_bones[name].rotation_quaternion = Matrix((rb.T @ local @ rb).tolist()).to_quaternion()
        yaw = math.radians(state.heading_deg + 90.0)   # body -y onto the heading
        c, s = math.cos(yaw), math.sin(yaw)
        off = np.array([c * root_offset[0] - s * root_offset[1], s * root_offset[0] + c * root_offset[1],
                        root_offset[2]])
        self.armature.location = (state.position[0] + off[0], state.position[1] + off[1], off[2])
        self.armature.rotation_euler = (0.0, 0.0, yaw)
        self.state = state

    def world_vertices(self, depsgraph) -> tuple[np.ndarray, np.ndarray]:
        """Posed vertices (world frame) and the mesh's triangles (skinning keeps the topology)."""
        ev = self.mesh_obj.evaluated_get(depsgraph)
        mesh = ev.to_mesh()
        co = np.empty(len(mesh.vertices) * 3)
        mesh.vertices.foreach_get("co", co)
        m = np.array(ev.matrix_world)
        ev.to_mesh_clear()
        return co.reshape(-1, 3) @ m[:3, :3].T + m[:3, 3], self.triangles

    def hand_points(self) -> dict[str, np.ndarray]:
        """Palm centres (world): midway between the wrist and the middle finger's root."""
        m = np.array(self.armature.matrix_world)
        out = {}
        for side, (wrist, finger) in HAND_POINT_BONES.items():
            p = 0.5 * (np.array(self.armature.pose.bones[wrist].head) + np.array(self.armature.pose.bones[finger].head))
            out[side] = m[:3, :3] @ p + m[:3, 3]
        return out


def _make_armature(name: str, body, collection):
    data = bpy.data.armatures.new(name + "_rig")
    obj = bpy.data.objects.new(name + "_rig", data)
    collection.objects.link(obj)
    view_layer = bpy.context.view_layer
    prev_active = view_layer.objects.active
    view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode="EDIT")
    for bname, b in body.bones.items():
        eb = data.edit_bones.new(bname)
        eb.head = tuple(b["head"])
        tail = np.asarray(b["tail"])
        if np.linalg.norm(tail - b["head"]) < 1e-4:
            tail = np.asarray(b["head"]) + np.array([0, 0, 0.01])
        eb.tail = tuple(tail)
        eb.roll = b["roll"]
    for bname, b in body.bones.items():
        if b["parent"]:
            data.edit_bones[bname].parent = data.edit_bones[b["parent"]]
    bpy.ops.object.mode_set(mode="OBJECT")
    view_layer.objects.active = prev_active
    return obj


def _make_mesh(name: str, body, collection):
    mesh = bpy.data.meshes.new(name + "_body")
    mesh.from_pydata(body.vertices.tolist(), [], body.polygons)
    mesh.update()
    for poly in mesh.polygons:
        poly.use_smooth = True
    obj = bpy.data.objects.new(name + "_body", mesh)
    collection.objects.link(obj)
    n = len(body.vertices)
    for bone, pairs in body.weights.items():
        if not pairs:
            continue
        vg = obj.vertex_groups.new(name=bone)
        by_weight: dict[float, list[int]] = {}
        for v, w in pairs:
            if v < n:
                by_weight.setdefault(w, []).append(v)
        for w, verts in by_weight.items():
            vg.add(verts, w, "REPLACE")
    return obj


def _decimate(obj, ratio: float) -> None:
    """Collapse-decimate the rest mesh (vertex weights are interpolated), keeping it skinned."""
    mod = obj.modifiers.new("light", "DECIMATE")
    mod.ratio = ratio
    view_layer = bpy.context.view_layer
    prev = view_layer.objects.active
    view_layer.objects.active = obj
    bpy.ops.object.modifier_apply(modifier=mod.name)
    view_layer.objects.active = prev


def _triangles(mesh) -> np.ndarray:
    mesh.calc_loop_triangles()
    tris = np.empty(len(mesh.loop_triangles) * 3, dtype=np.int64)
    mesh.loop_triangles.foreach_get("vertices", tris)
    return tris.reshape(-1, 3)


def _upper_vertex_mask(obj) -> np.ndarray:
    """Vertices whose strongest bone is a head, torso or arm bone (for box_upper)."""
    names = {g.index: g.name for g in obj.vertex_groups}
    mask = np.zeros(len(obj.data.vertices), dtype=bool)
    for v in obj.data.vertices:
        if v.groups:
            best = max(v.groups, key=lambda g: g.weight)
            mask[v.index] = names[best.group].startswith(UPPER_BONES)
    return mask


class People:
    """The people of one clip. The generator calls pose_frame(f) before rendering frame f and
    frame_ground_truth(f, camera, instance_ids) after reading its instance-id pass."""

    def __init__(self, resolved: dict):
        self.fps = scene_fps(resolved)
        # Linked to the scene's master collection itself: the renderer's ground-truth scene
        # shares exactly the objects found there.
        self.collection = bpy.context.scene.collection
        self.people = [Person(a, self.collection) for a in resolved.get("actors") or []]

    def pose_frame(self, frame: int) -> None:
        t = frame / self.fps
        for p in self.people:
            p.pose(t)

    def frame_ground_truth(self, frame: int, camera: dict, instance_ids: np.ndarray) -> list[dict]:
        depsgraph = bpy.context.evaluated_depsgraph_get()
        scene = bpy.context.scene
        shown = instance_pixels(np.asarray(instance_ids))
        size = (instance_ids.shape[1], instance_ids.shape[0])
        out = []
        for p in self.people:
            verts, tris = p.world_vertices(depsgraph)
            hands = p.hand_points()
            hand_visible = {side: _ray_reaches(scene, depsgraph, camera, xyz, p.mesh_obj)
                            for side, xyz in hands.items()}
            out.append(person_truth(
                person_id=p.actor["id"], instance_id=p.actor["instance_id"], state=p.state,
                vertices=verts, triangles=tris, upper_mask=p.upper_mask, hands=hands,
                hand_unoccluded=hand_visible, camera=camera,
                visible=shown.get(p.actor["instance_id"]), image_size=size))
        return out

    def persons_meta(self) -> list[dict]:
        return [{"id": p.actor["id"], "instance_id": p.actor["instance_id"], "body": p.actor["body"],
                 "timeline": [{k: s[k] for k in ("action", "start_s", "end_s", "rate_hz")}
                              for s in p.actor["timeline"]]}
                for p in self.people]


def _ray_reaches(scene, depsgraph, camera: dict, point: np.ndarray, target_obj) -> bool:
    """True when the first surface on the ray from the camera centre towards `point` belongs to
    `target_obj` and lies within a hand's thickness of the point."""
    R = np.asarray(camera["R_wc"], dtype=float)
    t = np.asarray(camera["t_wc"], dtype=float)
    centre = -R.T @ t
    ray = point - centre
    dist = float(np.linalg.norm(ray))
    hit, location, _, _, obj, _ = scene.ray_cast(depsgraph, tuple(centre), tuple(ray / dist), distance=dist + 0.2)
    if not hit or obj is None:
        return False
    if obj.original != target_obj and obj != target_obj:
        return False
    return dist - float(np.linalg.norm(np.asarray(location) - centre)) < 0.12


def add_people(resolved: dict) -> People:
    """Build every actor of resolved["actors"] into the current Blender scene."""
    return People(resolved)
