"""Body and clothing sampled from the seed: height, build, sex, age, skin, clothes, hair.

Plain Python. `resolve_body(given, rng)` fills every field the scene left out; the result is
JSON-serialisable and fully determines the mesh (macro targets) and the materials.
Colours are linear-ish RGB in [0, 1].
"""
from __future__ import annotations

import numpy as np

SEXES = ("female", "male")
PATTERNS = ("solid", "stripes", "checks")
HAIR_STYLES = ("short", "long", "bald")
HEADWEAR = ("none", "cap", "hat")
# Skin tones from light to dark (sRGB-ish albedo); a tone in [0, 1] interpolates along them.
SKIN_RAMP = np.array([[0.93, 0.78, 0.67], [0.83, 0.63, 0.50], [0.65, 0.46, 0.33],
                      [0.45, 0.30, 0.20], [0.26, 0.17, 0.11]])
HAIR_COLOURS = np.array([[0.05, 0.04, 0.03], [0.25, 0.15, 0.08], [0.55, 0.40, 0.22],
                         [0.75, 0.65, 0.45], [0.55, 0.55, 0.55]])
CLOTHING_PALETTE = np.array([
    [0.10, 0.12, 0.35], [0.55, 0.08, 0.08], [0.12, 0.35, 0.15], [0.80, 0.80, 0.78],
    [0.08, 0.08, 0.08], [0.75, 0.55, 0.10], [0.35, 0.35, 0.38], [0.20, 0.45, 0.70],
    [0.60, 0.30, 0.45], [0.45, 0.32, 0.20], [0.90, 0.45, 0.10], [0.25, 0.20, 0.45]])
HEIGHT_MEAN_SD = {"female": (1.64, 0.07), "male": (1.77, 0.07)}
HEIGHT_RANGE = (1.40, 2.10)
AGE_RANGE = (16.0, 80.0)
BODY_KEYS = {"sex", "height_m", "age_years", "muscle", "weight", "skin_tone", "upper", "lower",
             "hair", "headwear"}
GARMENT_KEYS = {"colour", "pattern", "colour2", "length", "thickness_cm"}
THICKNESS_RANGE_CM = (0.0, 8.0)  # how far a garment stands off the skin (0: painted on)
LENGTHS = ("long", "short")


def age_to_macro(age_years: float) -> float:
    """MakeHuman's age macro: 0.1875 = 11 years, 0.5 = 25 years, 1.0 = 90 years."""
    if age_years < 25.0:
        return 0.1875 + (age_years - 11.0) / 14.0 * 0.3125
    return 0.5 + (age_years - 25.0) / 65.0 * 0.5


def _colour(rng: np.random.Generator, palette: np.ndarray, jitter: float = 0.06) -> list[float]:
    c = palette[rng.integers(len(palette))] + rng.uniform(-jitter, jitter, 3)
    return [round(float(x), 4) for x in np.clip(c, 0.0, 1.0)]


def _garment(given: dict, rng: np.random.Generator) -> dict:
    out = {"colour": given.get("colour") or _colour(rng, CLOTHING_PALETTE),
           "pattern": given.get("pattern") or str(PATTERNS[rng.choice(3, p=[0.6, 0.25, 0.15])])}
    out["colour2"] = given.get("colour2") or _colour(rng, CLOTHING_PALETTE)
    length = str(LENGTHS[int(rng.random() < 0.3)])
    out["length"] = given.get("length") or length
    out["thickness_cm"] = float(given.get("thickness_cm", 0.0))  # not drawn: the draws above keep their order
    return out


def skin_colour(tone: float) -> list[float]:
    x = float(np.clip(tone, 0, 1)) * (len(SKIN_RAMP) - 1)
    i = min(int(x), len(SKIN_RAMP) - 2)
    c = SKIN_RAMP[i] * (1 - (x - i)) + SKIN_RAMP[i + 1] * (x - i)
    return [round(float(v), 4) for v in c]


def resolve_body(given: dict, rng: np.random.Generator) -> dict:
    """Every body field, the given ones kept, the others drawn from rng (always in the same
    order, so adding a field to the scene does not change the others' draws)."""
    draws = {
        "sex": str(SEXES[rng.integers(2)]),
        "z_height": float(rng.standard_normal()),
        "age_years": round(float(rng.uniform(18.0, 65.0)), 1),
        "muscle": round(float(rng.uniform(0.3, 0.8)), 3),
        "weight": round(float(rng.uniform(0.25, 0.8)), 3),
        "skin_tone": round(float(rng.uniform(0.0, 1.0)), 3),
        "upper": _garment(given.get("upper") or {}, rng),
        "lower": _garment(given.get("lower") or {}, rng),
        "hair_style": str(HAIR_STYLES[rng.choice(3, p=[0.55, 0.35, 0.10])]),
        "hair_colour": _colour(rng, HAIR_COLOURS, 0.03),
        "headwear": str(HEADWEAR[rng.choice(3, p=[0.7, 0.2, 0.1])]),
        "headwear_colour": _colour(rng, CLOTHING_PALETTE),
    }
    sex = given.get("sex", draws["sex"])
    mean, sd = HEIGHT_MEAN_SD[sex]
    height = given.get("height_m", round(float(np.clip(mean + sd * draws["z_height"], *HEIGHT_RANGE)), 3))
    hair = given.get("hair") or {}
    return {
        "sex": sex,
        "height_m": float(height),
        "age_years": float(given.get("age_years", draws["age_years"])),
        "muscle": float(given.get("muscle", draws["muscle"])),
        "weight": float(given.get("weight", draws["weight"])),
        "skin_tone": float(given.get("skin_tone", draws["skin_tone"])),
        "upper": draws["upper"], "lower": draws["lower"],
        "hair": {"style": hair.get("style", draws["hair_style"]),
                 "colour": hair.get("colour", draws["hair_colour"])},
        "headwear": {"kind": (given.get("headwear") or {}).get("kind", draws["headwear"]),
                     "colour": (given.get("headwear") or {}).get("colour", draws["headwear_colour"])},
    }


def macros_of(body: dict) -> dict:
    """The MakeHuman macro values of a resolved body."""
    return {"gender": 1.0 if body["sex"] == "male" else 0.0, "age": age_to_macro(body["age_years"]),
            "muscle": body["muscle"], "weight": body["weight"]}
