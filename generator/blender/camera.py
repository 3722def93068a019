"""The Blender camera from the plain-Python intrinsics and world-to-camera pose."""
from __future__ import annotations

import bpy
import numpy as np
from mathutils import Matrix

SENSOR_WIDTH_MM = 36.0
# OpenCV camera axes (x right, y down, z forward) to Blender's (x right, y up, looking along -z).
CV_TO_BLENDER = np.diag([1.0, -1.0, -1.0])


def add_camera(scene: bpy.types.Scene, K: np.ndarray, width: int, height: int) -> bpy.types.Object:
    """A pinhole camera whose image matches K (square pixels, centred principal point)."""
    data = bpy.data.cameras.new("camera")
    data.sensor_fit = "HORIZONTAL"
    data.sensor_width = SENSOR_WIDTH_MM
    data.lens = K[0, 0] * SENSOR_WIDTH_MM / width
    data.shift_x = (width / 2 - K[0, 2]) / width
    data.shift_y = (K[1, 2] - height / 2) / width
    data.clip_start, data.clip_end = 0.05, 5000.0
    obj = bpy.data.objects.new("camera", data)
    scene.collection.objects.link(obj)
    scene.camera = obj
    return obj


def set_pose(obj: bpy.types.Object, R_wc: np.ndarray, t_wc: np.ndarray) -> None:
    """Place the camera so that X_cam = R_wc @ X_world + t_wc (OpenCV camera frame)."""
    R_cw = R_wc.T
    centre = -R_cw @ t_wc
    m = np.eye(4)
    m[:3, :3] = R_cw @ CV_TO_BLENDER
    m[:3, 3] = centre
    obj.matrix_world = Matrix(m.tolist())
