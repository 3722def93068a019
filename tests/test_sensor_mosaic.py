"""The Bayer mosaic sensor option (generator/sensor.py): plain numpy/OpenCV, no Blender."""
import numpy as np

from generator.sensor import bayer_mosaic, demosaic, expose
from generator.spec import resolve_text

SENSOR = {"noise_sigma": 0.0, "blur_sigma_px": 0.0, "jpeg_quality": None, "bayer_mosaic": False}


def test_the_mosaic_keeps_one_colour_per_pixel_in_rggb_order():
    rgb = np.zeros((4, 4, 3), np.uint8)
    rgb[..., 0], rgb[..., 1], rgb[..., 2] = 10, 20, 30
    raw = bayer_mosaic(rgb)
    assert raw[0, 0] == 10 and raw[0, 1] == 20 and raw[1, 0] == 20 and raw[1, 1] == 30


def test_a_flat_colour_survives_the_mosaic_and_demosaicing():
    for channel in range(3):
        rgb = np.zeros((16, 16, 3), np.uint8)
        rgb[..., channel] = 200
        out = demosaic(bayer_mosaic(rgb))
        assert np.array_equal(out[2:-2, 2:-2], rgb[2:-2, 2:-2])


def test_the_mosaic_is_off_unless_a_scene_asks_for_it():
    assert resolve_text("seed: 1\n")["sensor"]["bayer_mosaic"] is False
    assert resolve_text("sensor: {bayer_mosaic: true}\n")["sensor"]["bayer_mosaic"] is True


def test_the_mosaic_softens_single_pixel_detail():
    rng = np.random.default_rng(0)
    linear = rng.uniform(0.0, 1.0, (32, 32, 3)).astype(np.float32)
    plain = expose(linear, SENSOR, 0.0, 1.0, seed=1, frame=0)
    mosaic = expose(linear, {**SENSOR, "bayer_mosaic": True}, 0.0, 1.0, seed=1, frame=0)
    grey = lambda im: im.astype(float).mean(axis=2)
    detail = lambda im: np.abs(np.diff(grey(im), axis=1)).mean()
    assert detail(mosaic) < 0.8 * detail(plain)
