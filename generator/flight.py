"""The drone's flight: A<->B legs, waypoints or a hover, with smooth starts and stops.

Plain Python. Positions are in the world frame (metres, z up); the drone holds its
altitude and heading (paper Sec. IV-B: a 10 m path back and forth at fixed altitude and
heading). Travel between two points follows a trapezoidal speed profile (accelerate,
cruise, brake) and ends in a hover of the given length.
"""
from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class FlightState:
    position: tuple          # (x, y, z) world metres
    leg: int                 # index of the current leg (0 = first traverse A->B)
    hovering: bool


def _travel_time(distance: float, speed: float, accel: float) -> float:
    if distance <= speed * speed / accel:                       # never reaches cruise speed
        return 2 * math.sqrt(distance / accel)
    return distance / speed + speed / accel


def _travelled(t: float, distance: float, speed: float, accel: float) -> float:
    """Distance covered t seconds into a travel of `distance` (trapezoidal profile)."""
    total = _travel_time(distance, speed, accel)
    t = min(max(t, 0.0), total)
    v_peak = min(speed, math.sqrt(distance * accel))
    t_ramp = v_peak / accel
    if t < t_ramp:
        return 0.5 * accel * t * t
    if t > total - t_ramp:
        return distance - 0.5 * accel * (total - t) ** 2
    return 0.5 * accel * t_ramp * t_ramp + v_peak * (t - t_ramp)


def segments(flight: dict) -> list:
    """[(start_xy, end_xy, hover_after_s)] for one pass of the route (legs repeat it)."""
    if flight["mode"] == "hover":
        return [(flight["a"], flight["a"], math.inf)]
    if flight["mode"] == "legs":
        return [(flight["a"], flight["b"], flight["hover_s"]), (flight["b"], flight["a"], flight["hover_s"])]
    points = flight["waypoints"]
    route = [(p["xy"], q["xy"], q["hover_s"]) for p, q in zip(points, points[1:])]
    last = points[-1]["xy"]
    return route + [(last, last, math.inf)]


def flight_state(flight: dict, time_s: float) -> FlightState:
    route = segments(flight)
    speed, accel = flight["speed_mps"], flight["accel_mps2"]
    timings = []
    for start, end, hover in route:
        distance = math.dist(start, end)
        timings.append((distance, _travel_time(distance, speed, accel) if distance > 0 else 0.0, hover))
    period = sum(travel + hover for _, travel, hover in timings)
    t, leg = time_s, 0
    if flight["mode"] == "legs":
        cycles = math.floor(t / period)
        t -= cycles * period
        leg = 2 * cycles
    for (start, end, _), (distance, travel, hover) in zip(route, timings):
        if t < travel + hover:
            s = _travelled(t, distance, speed, accel) / distance if distance > 0 else 1.0
            xy = (start[0] + s * (end[0] - start[0]), start[1] + s * (end[1] - start[1]))
            return FlightState((xy[0], xy[1], flight["altitude_m"]), leg, t >= travel)
        t -= travel + hover
        leg += 1
    end = route[-1][1]
    return FlightState((end[0], end[1], flight["altitude_m"]), leg - 1, True)
