"""Camera maths: intrinsics, the gimbal's pose with shake, ground-plane homographies.

Plain Python. Conventions (docs/dataset-format.md):
- pixels: x right, y down, origin at the top-left corner of the top-left pixel;
- world: metres, z up, ground z = 0; camera (OpenCV): x right, y down, z forward;
- ``R_wc, t_wc`` map world to camera: X_cam = R_wc @ X_world + t_wc;
- ``K`` maps camera to pixels: u ~ K @ X_cam;
- ``H_to_prev`` maps a ground point's pixel in frame t to its pixel in frame t-1.
"""
from __future__ import annotations

import math

import numpy as np

from generator import shake
from generator.flight import flight_state


def intrinsics(width: int, height: int, hfov_deg: float) -> np.ndarray:
    """Pinhole K with square pixels and the principal point at the image centre."""
    f = (width / 2) / math.tan(math.radians(hfov_deg) / 2)
    return np.array([[f, 0.0, width / 2], [0.0, f, height / 2], [0.0, 0.0, 1.0]])


def look_rotation(heading_deg: float, pitch_deg: float) -> np.ndarray:
    """R_cw (camera to world) of a camera looking along `heading` (ccw from +x), tilted by
    `pitch` (negative = down), with no roll: the image's x axis stays horizontal."""
    h, p = math.radians(heading_deg), math.radians(pitch_deg)
    forward = np.array([math.cos(p) * math.cos(h), math.cos(p) * math.sin(h), math.sin(p)])
    right = np.array([math.sin(h), -math.cos(h), 0.0])
    down = np.cross(forward, right)
    return np.stack([right, down, forward], axis=1)


def axis_rotation(axis: np.ndarray, angle_rad: float) -> np.ndarray:
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    x = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle_rad) * x + (1 - math.cos(angle_rad)) * (x @ x)


def jitter_rotation(off: dict) -> np.ndarray:
    """Small rotation in the camera frame (maps jittered-camera to nominal-camera coordinates)."""
    return (axis_rotation([1, 0, 0], math.radians(off["pitch"]))
            @ axis_rotation([0, 1, 0], math.radians(off["yaw"]))
            @ axis_rotation([0, 0, 1], math.radians(off["roll"])))


def frame_time(spec: dict, frame: int) -> float:
    """Clip time of timeline frame `frame` (seconds; frame 0 is t = 0)."""
    return frame / spec["camera"]["fps"]


def camera_pose(spec: dict, frame: int) -> tuple[np.ndarray, np.ndarray]:
    """(R_wc, t_wc) of timeline frame `frame`: flight position and gimbal, plus shake."""
    t = frame_time(spec, frame)
    state = flight_state(spec["flight"], spec["flight"]["start_s"] + t)
    off = shake.offsets(spec["shake"]["components"], t)
    centre = np.array(state.position) + np.array([off["x"], off["y"], off["z"]])
    R_cw = look_rotation(spec["flight"]["heading_deg"], spec["camera"]["gimbal_pitch_deg"]) @ jitter_rotation(off)
    R_wc = R_cw.T
    return R_wc, -R_wc @ centre


def camera_centre(R_wc: np.ndarray, t_wc: np.ndarray) -> np.ndarray:
    return -R_wc.T @ t_wc


def ground_to_image(K: np.ndarray, R_wc: np.ndarray, t_wc: np.ndarray) -> np.ndarray:
    """G with u ~ G @ (x, y, 1) for a ground point (x, y, 0)."""
    return K @ np.column_stack([R_wc[:, 0], R_wc[:, 1], t_wc])


def homography_to_prev(K: np.ndarray, pose_this: tuple, pose_prev: tuple) -> np.ndarray:
    """H with u_prev ~ H @ u_this for ground-plane points, scaled so H[2, 2] = 1."""
    H = ground_to_image(K, *pose_prev) @ np.linalg.inv(ground_to_image(K, *pose_this))
    return H / H[2, 2]


def project(K: np.ndarray, R_wc: np.ndarray, t_wc: np.ndarray, points_world: np.ndarray) -> np.ndarray:
    """Pixels (N, 2) of world points (N, 3) in front of the camera."""
    cam = (R_wc @ np.asarray(points_world, float).T).T + t_wc
    uv = (K @ cam.T).T
    return uv[:, :2] / uv[:, 2:3]


def image_corner_rays(K: np.ndarray, R_wc: np.ndarray, t_wc: np.ndarray, width: int, height: int):
    """Camera centre and world-frame ray directions through the four image corners."""
    corners = np.array([[0, 0, 1], [width, 0, 1], [0, height, 1], [width, height, 1]], float)
    rays = (R_wc.T @ np.linalg.inv(K) @ corners.T).T
    return camera_centre(R_wc, t_wc), rays


def ground_sample_distance(spec: dict) -> float:
    """Metres of ground per pixel at the image centre, at the flight's altitude and gimbal pitch."""
    cam = spec["camera"]
    width, height = cam["resolution"]
    focal_px = intrinsics(width, height, cam["hfov_deg"])[0, 0]
    distance = spec["flight"]["altitude_m"] / math.sin(math.radians(-cam["gimbal_pitch_deg"]))
    return distance / focal_px


def camera_record(K: np.ndarray, R_wc: np.ndarray, t_wc: np.ndarray) -> dict:
    return {"K": K.tolist(), "R_wc": R_wc.tolist(), "t_wc": t_wc.tolist()}
