"""The realism report (benchmark/realism, docs/realism.md): metrics on images drawn with OpenCV
whose answer is known, the regions file and its errors, shadows from geometry, and the CLI
end to end on hand-made clips. Needs no real footage."""
from __future__ import annotations

import json
import math

import cv2
import numpy as np
import OpenEXR
import pytest

from benchmark.cli import main
from benchmark.realism import metrics, open_source, measure_source
from benchmark.realism import regions as rg
from benchmark.realism.regions_file import load_regions
from clipformat.yaml_loader import SpecError
from tests.handmade_clips import Figure, write_clip

GROUND = 100


def flat(shape=(360, 640), value=GROUND):
    return np.full(shape, value, np.uint8)


def dots(image, points, value=230, size=1):
    for x, y in points:
        image[y:y + size, x:x + size] = value
    return image


def grid(x0, y0, nx, ny, step):
    return [(x0 + i * step, y0 + j * step) for i in range(nx) for j in range(ny)]


# --- metrics ------------------------------------------------------------------------------------

def test_fast_counts_isolated_dots_one_each():
    points = grid(20, 20, 10, 6, 30)
    image = dots(flat(), points)
    found = metrics.fast_points(image)
    assert len(found) == len(points)
    mask = np.zeros(image.shape, bool)
    mask[:100, :] = True  # rows 20, 50, 80 of the grid: 3 rows of 10
    assert metrics.count_in(found, mask) == 30


def test_edge_width_grows_with_blur_as_the_theory_says():
    image = flat(value=150)
    cv2.rectangle(image, (200, 100), (260, 220), 60, -1)
    mask = np.ones(image.shape, bool)
    sharp = np.median(metrics.edge_widths(image, metrics.canny(image), mask))
    sigma = 1.5
    blurred_img = cv2.GaussianBlur(image, (0, 0), sigma)
    blurred = np.median(metrics.edge_widths(blurred_img, metrics.canny(blurred_img), mask))
    assert sharp == pytest.approx(1.0, abs=0.15)            # a pixel step
    assert blurred == pytest.approx(math.sqrt(2 * math.pi) * sigma, rel=0.15)  # 2.51 sigma
    assert blurred > sharp + 1.5


@pytest.mark.parametrize("sigma", [2.0, 5.0, 10.0])
def test_immerkaer_estimates_added_gaussian_noise(sigma):
    rng = np.random.default_rng(int(sigma * 10))
    image = np.clip(128 + rng.normal(0, sigma, (360, 640)), 0, 255).round().astype(np.uint8)
    mask = np.ones(image.shape, bool)
    assert metrics.immerkaer_sigma(image, mask) == pytest.approx(sigma, rel=0.1)  # it does 1.5 %
    assert metrics.immerkaer_sigma(flat(), mask) == pytest.approx(0.0, abs=1e-6)


def test_immerkaer_uses_only_the_mask():
    rng = np.random.default_rng(1)
    image = np.clip(128 + rng.normal(0, 3.0, (360, 640)), 0, 255).round().astype(np.uint8)
    image[:, 320:] = dots(flat((360, 320)), grid(0, 0, 80, 90, 4), value=250)  # a textured half
    left = np.zeros(image.shape, bool)
    left[:, :300] = True
    assert metrics.immerkaer_sigma(image, left) == pytest.approx(3.0, rel=0.2)


def _texture(rng, shape=(240, 320)):
    return cv2.GaussianBlur(rng.uniform(0, 255, shape).astype(np.float32), (0, 0), 1.5) * 1.5 - 60


def _noisy(image, rng, sigma):
    return np.clip(image + rng.normal(0, sigma, image.shape), 0, 255).round().astype(np.uint8)


@pytest.mark.parametrize("sigma", [1.0, 3.0])
def test_temporal_noise_sees_what_changes_between_frames_only(sigma):
    rng = np.random.default_rng(7)
    texture = _texture(rng)
    mask = np.ones(texture.shape, bool)
    still = _noisy(texture, rng, 0.0)
    assert metrics.temporal_noise(still, still, mask) == pytest.approx(0.0, abs=1e-6)
    assert metrics.immerkaer_sigma(still, mask) > 0.3  # a single frame's estimate sees the texture
    pair = _noisy(texture, rng, sigma), _noisy(texture, rng, sigma)
    assert metrics.temporal_noise(*pair, mask) == pytest.approx(sigma, rel=0.12)
    for dx, dy, bound in ((2.0, -1.0, 1.12), (2.0, -1.5, None)):  # the camera moved: registered first
        moved = cv2.warpAffine(texture, np.float32([[1, 0, dx], [0, 1, dy]]), texture.shape[::-1],
                               borderMode=cv2.BORDER_REFLECT)
        measured = metrics.temporal_noise(_noisy(texture, rng, sigma), _noisy(moved, rng, sigma), mask)
        # a whole-pixel shift resamples exactly; a sub-pixel one adds interpolation error (an upper bound)
        assert sigma * 0.88 <= measured <= sigma * (bound or 1.12 + 0.6 / sigma)


def test_blockiness_sees_jpeg_and_not_png():
    rng = np.random.default_rng(2)
    image = cv2.GaussianBlur(rng.integers(0, 255, (240, 320), dtype=np.uint8), (0, 0), 3)
    image = cv2.normalize(image, None, 0, 255, cv2.NORM_MINMAX)
    jpeg = cv2.imdecode(cv2.imencode(".jpg", image, [cv2.IMWRITE_JPEG_QUALITY, 20])[1], cv2.IMREAD_GRAYSCALE)
    assert metrics.blockiness(image) == pytest.approx(1.0, abs=0.05)
    assert metrics.blockiness(jpeg) > 1.15


def test_person_contrast_against_the_ring():
    rng = np.random.default_rng(3)
    image = np.clip(120 + rng.normal(0, 3, (360, 640)), 0, 255).astype(np.uint8)
    image[110:190, 300:320] = 60                  # the person: 20x80, 60 levels darker, in a 40x90 box
    box = (290.0, 105.0, 330.0, 195.0)
    ring = metrics.ring_mask(image.shape, box, np.ones(image.shape, bool))
    inside = rg.Shape("box", np.array(box)).mask(image.shape)
    c = metrics.person_contrast(image, inside, ring)
    assert c["contrast"] == pytest.approx(60, abs=2)
    assert c["standout"] == pytest.approx(20 * 80 / (40 * 90), abs=0.02)
    assert not ring[105:195, 290:330].any() and ring.sum() > 1000


def test_marker_detector_finds_small_white_blobs_only():
    rng = np.random.default_rng(4)
    grass = np.dstack([np.clip(g + rng.normal(0, 4, (360, 640)), 0, 255) for g in (60, 120, 70)]).astype(np.uint8)
    whites = [(60, 60), (200, 80), (400, 200), (550, 300)]
    for x, y in whites:
        cv2.ellipse(grass, (x, y), (4, 2), 0, 0, 360, (235, 240, 240), -1)
    cv2.ellipse(grass, (300, 300), (4, 2), 0, 0, 360, (0, 220, 240), -1)  # saturated yellow
    cv2.rectangle(grass, (100, 200), (160, 260), (240, 240, 240), -1)     # far too big
    found = rg.detect_markers(grass)
    count, _ = cv2.connectedComponents(found.astype(np.uint8))
    assert count - 1 == len(whites)
    assert all(found[y, x] for x, y in whites)
    assert not found[300, 300] and not found[230, 130]


# --- regions: a real-style image folder with a regions file ---------------------------------------

def write_regions(path, text):
    path.write_text("format: wavebench-regions/1\n" + text)
    return path


def test_fast_per_region_on_an_image_folder_with_a_regions_file(tmp_path):
    folder = tmp_path / "frames"
    folder.mkdir()
    # 1280x720: 2x2 dots on even pixels become single-pixel dots at 640 px wide (INTER_AREA)
    ground_pts = grid(40, 40, 12, 4, 60)                      # rows 40..220, away from the boxes
    marker_pts = grid(100, 520, 4, 2, 40)                     # inside the markers box
    person_pts = grid(900, 500, 3, 3, 20)                     # inside the person box
    for name in ("a.png", "b.png"):
        image = np.dstack([flat((720, 1280))] * 3)
        for pts in (ground_pts, marker_pts, person_pts):
            dots(image, [(2 * (x // 2), 2 * (y // 2)) for x, y in pts], 230, size=2)
        cv2.imwrite(str(folder / name), image)
    regions = write_regions(tmp_path / "r.yaml", """
image_size: [1280, 720]
all_frames:
  markers: [[80, 500, 260, 580]]
frames:
  a.png: {people: [[880, 480, 960, 560]]}
  1: {people: [[880, 480, 960, 560]]}
""")
    result = measure_source(open_source(folder, regions), 12)
    r = result["regions"]
    assert result["frames_sampled"] == ["a.png", "b.png"]
    assert r["all"]["fast_per_frame"] == len(ground_pts) + len(marker_pts) + len(person_pts)
    assert r["ground"]["fast_per_frame"] == len(ground_pts)
    assert r["markers"]["fast_per_frame"] == len(marker_pts)
    assert r["people"]["fast_per_frame"] == len(person_pts)
    assert r["people"]["box_w_px"] == 40 and r["people"]["box_h_px"] == 40
    assert r["people"]["h_frac"] == pytest.approx(40 / 360)
    area = 640 * 360 * r["ground"]["area_pct"] / 100
    assert r["ground"]["fast_per_360"] == pytest.approx(len(ground_pts) * 640 * 360 / area)
    assert "vegetation" not in r and "shadows" not in r


def test_only_annotated_frames_are_sampled(tmp_path):
    folder = tmp_path / "frames"
    folder.mkdir()
    for k in range(10):
        cv2.imwrite(str(folder / f"{k:02d}.png"), np.dstack([flat()] * 3))
    regions = write_regions(tmp_path / "r.yaml", "frames:\n  03.png: {people: [[1, 1, 20, 40]]}\n"
                                                 "  07.png: {people: [[1, 1, 20, 40]]}\n")
    assert open_source(folder, regions).sample(12) == [3, 7]
    assert open_source(folder).sample(4) == [0, 3, 6, 9]


@pytest.mark.parametrize("text, line, key", [
    ("all_frames:\n  person: [[1, 2, 3, 4]]\n", 3, "all_frames.person"),
    ("all_frames:\n  ground: [[1, 2, 3, 4]]\n", 3, "all_frames.ground"),
    ("frames:\n  a.png:\n    people: [[5, 2, 3, 4]]\n", 4, "frames.a.png.people[0]"),
    ("frames:\n  a.png:\n    people: [[1, 2], [3, 4]]\n", 4, "frames.a.png.people[0]"),
    ("colour: red\n", 2, "colour"),
])
def test_bad_regions_files_name_file_line_and_key(tmp_path, text, line, key):
    path = write_regions(tmp_path / "bad.yaml", text)
    with pytest.raises(SpecError) as err:
        load_regions(path)
    assert (err.value.file, err.value.line, err.value.key) == (str(path), line, key)


def test_a_frame_the_source_does_not_have(tmp_path):
    folder = tmp_path / "frames"
    folder.mkdir()
    cv2.imwrite(str(folder / "a.png"), np.dstack([flat()] * 3))
    path = write_regions(tmp_path / "r.yaml", "frames:\n  b.png: {people: [[1, 1, 5, 5]]}\n")
    with pytest.raises(SpecError, match=r"r\.yaml:3: key 'frames\.b\.png': no frame named 'b\.png'"):
        open_source(folder, path)


# --- shadows from geometry ----------------------------------------------------------------------

NADIR = {"K": [[400.0, 0, 320.0], [0, 400.0, 240.0], [0, 0, 1]],
         "R_wc": [[1.0, 0, 0], [0, -1.0, 0], [0, 0, -1.0]], "t_wc": [0.0, 0.0, 10.0]}  # 10 m up, looking down


def test_shadow_polygon_points_away_from_the_sun_with_length_h_over_tan_elevation():
    sun = rg.sun_direction(45.0, 0.0)  # sun towards +x: shadow towards -x, as long as the person is tall
    poly = rg.shadow_polygon(NADIR, np.array([0.0, 0.0, 0.0]), 1.8, sun, 1.0)
    px_per_m = 400.0 / 10.0
    assert poly[:, 0].min() == pytest.approx(320 - (1.8 + 0.25) * px_per_m, abs=0.5)
    assert poly[:, 0].max() == pytest.approx(320 + 0.25 * px_per_m, abs=0.5)
    assert poly[:, 1].max() - poly[:, 1].min() == pytest.approx(0.5 * px_per_m, abs=0.5)
    sun = rg.sun_direction(60.0, 90.0)  # sun towards +y: shadow towards -y, which is down in this image
    poly = rg.shadow_polygon(NADIR, np.array([0.0, 0.0, 0.0]), 1.8, sun, 0.5)
    assert poly[:, 1].max() == pytest.approx(0.5 * (240 + (1.8 / math.tan(math.radians(60)) + 0.25) * px_per_m), abs=0.5)


def test_feet_back_projected_onto_the_ground():
    feet = rg.feet_on_ground(NADIR, (300.0, 180.0, 340.0, 280.0))  # bottom centre (320, 280)
    assert feet == pytest.approx([0.0, -1.0, 0.0])


def test_instance_id_ranges():
    ids = np.array([0, 1, 999, 1000, 1001, 1100, 2000, 3001, 4000, 4010])
    named = rg.id_regions(ids, {"sky": 0, "ground": 1000, "paths": 1001, "rocks": 1100, "trees": 2000,
                                "bushes": 3000, "markers": 4000})
    assert ids[named["paths"]].tolist() == [1001] and ids[named["rocks"]].tolist() == [1100]
    assert ids[named["vegetation"]].tolist() == [2000, 3001] and ids[named["markers"]].tolist() == [4000, 4010]
    assert ids[named["ignore"]].tolist() == [0]


# --- hand-made clips, end to end ----------------------------------------------------------------

def add_exr_and_light(clip, figures, size, fps, tree_box=None):
    """exr/ with instance ids (1000 ground, figure ids, 2000 a tree) as generator/blender/worker.py
    writes them, and a scene.resolved.yaml naming the sun."""
    (clip / "exr").mkdir()
    ann = json.loads((clip / "annotations.json").read_text())
    ann["world"] = {"instance_ids": {"sky": 0, "ground": 1000, "paths": 1001, "rocks": 1100,
                                     "trees": 2000, "bushes": 3000}}
    ann["exr_layers"] = {"depth": "Depth.V", "instance_id": "IndexOB.V"}
    (clip / "annotations.json").write_text(json.dumps(ann))
    (clip / "COMPLETE").write_text(json.dumps({"frames": ann["num_frames"]}))
    for index in range(ann["num_frames"]):
        ids = np.full((size[1], size[0]), 1000, np.uint32)
        for figure in figures:
            drawn = np.zeros((size[1], size[0], 3), np.uint8)
            figure.draw(drawn, index, fps)
            ids[drawn.any(axis=2)] = figure.id
        if tree_box is not None:
            x0, y0, x1, y1 = tree_box
            ids[y0:y1, x0:x1] = 2000
        channels = {"Depth.V": np.full(ids.shape, 12.0, np.float32), "IndexOB.V": ids}
        with OpenEXR.File({"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}, channels) as f:
            f.write(str(clip / "exr" / f"{index:06d}.exr"))
    (clip / "scene.resolved.yaml").write_text("light: {sun_elevation_deg: 45.0, sun_azimuth_deg: 0.0}\n")


def test_cli_end_to_end_on_a_clip_and_an_image_folder(tmp_path, capsys):
    size, fps = (640, 480), 15.0
    figures = [Figure(1, "wave_both", 200, 300, height=80), Figure(2, "walk", 450, 250, height=70, vx=2)]
    clip = write_clip(tmp_path, "handmade", figures, num_frames=6, fps=fps, size=size)
    add_exr_and_light(clip, figures, size, fps, tree_box=(560, 20, 620, 120))
    folder = tmp_path / "real"
    folder.mkdir()
    rng = np.random.default_rng(5)
    for k in range(3):  # flat ground with noise of sigma 4 (about 2 at 640 px wide, after 2x2 averaging)
        grey = np.clip(120 + rng.normal(0, 4, (720, 1280)), 0, 255).round().astype(np.uint8)
        cv2.imwrite(str(folder / f"f{k}.png"), cv2.cvtColor(grey, cv2.COLOR_GRAY2BGR))
    regions = write_regions(tmp_path / "real.yaml", "all_frames:\n  people: [[600, 300, 660, 420]]\n")
    out = tmp_path / "report.json"
    rc = main(["realism", "--frames", "4", str(clip), str(folder), "--regions", str(regions),
               "--json", str(out), "--overlays", str(tmp_path / "ov")])
    text = capsys.readouterr().out
    assert rc == 0
    header = next(line for line in text.splitlines() if line.startswith("source"))
    assert header.split()[1:] == ["handmade", "real"]
    doc = json.loads(out.read_text())
    clip_r, real_r = (s["regions"] for s in doc["sources"])
    assert doc["sources"][0]["frames_sampled"] == ["000000", "000002", "000003", "000005"]
    assert clip_r["people"]["count_per_frame"] == 2
    ann = json.loads((clip / "annotations.json").read_text())
    heights = [p["box_visible"][3] - p["box_visible"][1] for k in (0, 2, 3, 5) for p in ann["frames"][k]["persons"]]
    assert clip_r["people"]["box_h_px"] == pytest.approx(float(np.median(heights)))
    assert clip_r["people"]["mask_contrast"] > 20
    assert clip_r["vegetation"]["area_pct"] == pytest.approx(100 * 60 * 100 / (640 * 480), rel=0.01)
    # the sun in +x: shadows lie to the left of the feet, on ground only, outside the people's boxes
    assert clip_r["shadows"]["area_pct"] > 0.3
    assert clip_r["ground"]["noise_sigma"] > 1  # the hand-made ground is a noise texture
    assert real_r["people"]["box_w_px"] == 30 and real_r["people"]["box_h_px"] == 60
    assert real_r["ground"]["fast_per_frame"] == 0
    assert real_r["ground"]["noise_sigma_native"] == pytest.approx(4.0, rel=0.2)
    assert real_r["ground"]["noise_sigma"] == pytest.approx(2.0, rel=0.25)
    assert real_r["ground"]["temporal_noise_native"] is None  # a folder of images: not known to be consecutive
    assert real_r["all"]["blockiness"] == pytest.approx(1.0, abs=0.05)
    assert sorted(p.name for p in (tmp_path / "ov").iterdir()) == ["01-handmade.png", "02-real.png"]


def test_clip_shadow_region_is_left_of_the_feet(tmp_path):
    size, fps = (640, 480), 15.0
    figures = [Figure(1, "stand", 320, 300, height=80)]
    clip = write_clip(tmp_path, "one", figures, num_frames=1, fps=fps, size=size)
    add_exr_and_light(clip, figures, size, fps)
    source = open_source(clip)
    image = source.read(0)
    regions = source.regions(0, image, image.shape[:2])
    ys, xs = np.nonzero(regions.masks["shadows"])
    box = regions.people[0]["box"]
    assert len(xs) > 50 and xs.mean() < box[0] and abs(ys.mean() - 300) < 3
    assert not regions.masks["shadows"][round(box[1]):round(box[3]), round(box[0]):round(box[2])].any()
    # length: the feet are 12 m below a camera with f = 512 px; the default height 1.75 m at 45 deg
    assert box[0] - xs.min() == pytest.approx((1.75 + 0.25) * 512 / 12 - (320 - box[0]), abs=3)


def test_clip_without_exr_still_measures(tmp_path, capsys):
    clip = write_clip(tmp_path, "noexr", [Figure(1, "walk", 80, 90)], num_frames=3)
    assert main(["realism", str(clip)]) == 0
    text = capsys.readouterr().out
    assert "no exr/" in text and "no scene.resolved.yaml" in text


@pytest.mark.parametrize("make_args, expect", [
    (lambda t: [str(t / "missing")], "missing: no such file or folder"),
    (lambda t: [str(t), "--regions", str(t / "nope.yaml")], "nope.yaml: key '<root>': file not found"),
    (lambda t: [str(t), "--regions", str(write_regions(t / "r.yaml", "all_frames:\n  trees: []\n"))],
     "r.yaml:3: key 'all_frames.trees': unknown region"),
    (lambda t: ["--regions", "r.yaml", str(t)], "--regions FILE must follow the SOURCE"),
    (lambda t: [str(t / "empty")], "holds no images"),
])
def test_bad_input_gives_one_clear_line(tmp_path, capsys, make_args, expect):
    (tmp_path / "empty").mkdir()
    cv2.imwrite(str(tmp_path / "a.png"), np.dstack([flat()] * 3))
    rc = main(["realism", *make_args(tmp_path)])
    err = capsys.readouterr().err.strip()
    assert rc == 2
    assert len(err.splitlines()) == 1 and expect in err and err.startswith("wavebench realism: ")


def test_an_unfinished_clip_is_refused(tmp_path, capsys):
    clip = write_clip(tmp_path, "half", [Figure(1, "walk", 80, 90)], num_frames=2)
    (clip / "COMPLETE").unlink()
    assert main(["realism", str(clip)]) == 2
    assert "no COMPLETE marker" in capsys.readouterr().err


def test_a_video_source_with_per_frame_regions_by_index(tmp_path):
    video = tmp_path / "v.avi"
    writer = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"MJPG"), 10, (320, 240))
    for k in range(15):
        image = np.full((240, 320, 3), 100, np.uint8)
        image[100:140, 50 + 5 * k:70 + 5 * k] = 30
        writer.write(image)
    writer.release()
    regions = write_regions(tmp_path / "v.yaml", "frames:\n  0: {people: [[50, 100, 70, 140]]}\n"
                                                 "  14: {people: [[120, 100, 140, 140]]}\n")
    source = open_source(video, regions)
    assert source.kind == "video" and source.num_frames == 15
    result = measure_source(source, 12)
    assert result["frames_sampled"] == ["0", "14"]
    people = result["regions"]["people"]
    assert (people["box_w_px"], people["box_h_px"]) == (40, 80)  # 320 px wide: scaled x2 to 640
    assert people["contrast"] == pytest.approx(70, abs=4) and people["standout_pct"] > 90
    assert result["regions"]["ground"]["temporal_noise_native"] < 1.0  # flat frames; frame 14 has no next
