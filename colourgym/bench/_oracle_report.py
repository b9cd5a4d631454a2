"""The ``oracle-report``: how simulated people agree, repeat themselves and resist lighting.

It compares the people's names with names read off the camera's raw pixels, and shows what
each colour-vision deficiency changes.

Everything is computed on surfaces (the 24 ColorChecker patches and reflectances recovered
from seeded random sRGB), so the report is fast and exact; the camera side runs the same
spectral pipeline the renderer uses (:class:`colourgym.optics.CameraPipeline`).
"""

from __future__ import annotations

from itertools import combinations
from typing import Any, cast

import numpy as np

from colourgym.optics._camera import CameraModel, CameraPipeline
from colourgym.oracle._constancy import categorical_constancy
from colourgym.oracle._perception import DEFICIENCIES
from colourgym.oracle._person import ScreenPerson, SimulatedPerson, face_light, face_ratio
from colourgym.oracle._population import sample_population
from colourgym.oracle._registry import make_oracle
from colourgym.scene._lighting import DAY_REGIMES
from colourgym.scene._spectral import daylight_spd, illuminant_d65, reflectance_from_srgb
from colourgym.utils._errors import ColourGymError, require
from colourgym.utils._figure import subplots

#: Lights the stability table compares with D65.
REPORT_LIGHTS = ("A", "FL11", "2500K")


def _light(name: str) -> np.ndarray:
    if name.endswith("K") and name[:-1].isdigit():
        return daylight_spd(float(name[:-1]))
    colour = require("colour", "colour-science")
    from colourgym.scene._spectral import WAVELENGTHS, _on_grid

    if name not in colour.SDS_ILLUMINANTS:
        raise ColourGymError(
            f"unknown light {name!r}; valid: a CCT such as '2500K', or one of "
            f"{', '.join(sorted(colour.SDS_ILLUMINANTS))}"
        )
    values = _on_grid(colour.SDS_ILLUMINANTS[name])
    return values / values[int(np.searchsorted(WAVELENGTHS, 560.0))]


def report_surfaces(n_random: int, seed: int) -> tuple[list[str], np.ndarray]:
    """The 24 ColorChecker patches and ``n_random`` surfaces from seeded random sRGB."""
    colour = require("colour", "colour-science")
    from colourgym.scene._spectral import _on_grid

    patches = colour.SDS_COLOURCHECKERS["ColorChecker N Ohta"]
    names = [f"colorchecker:{k}" for k in patches]
    refl = [np.stack([_on_grid(sd) for sd in patches.values()])]
    if n_random:
        srgb = np.random.default_rng(np.random.SeedSequence(seed).spawn(1)[0]).random((n_random, 3))
        refl.append(reflectance_from_srgb(srgb))
        names += [f"random:{i}" for i in range(n_random)]
    return names, np.vstack(refl)


def camera_names(
    reflectance: np.ndarray, spd: np.ndarray, vocabulary: str = "basic11"
) -> list[str]:
    """Names read off a daylight-balanced camera's pixels (auto-exposed for the light)."""
    camera = CameraPipeline()
    raw = camera.raw(reflectance, spd)
    raw = raw * camera.model.exposure / camera.raw(np.ones_like(spd), spd)[1]
    screen = cast(ScreenPerson, make_oracle("screen", vocabulary=vocabulary))
    return screen.names_of_pixels(list(camera.to_srgb(raw)[:, None, :]))


#: Scenarios and regimes of the categorical-constancy table (the same seeded objects under
#: each regime, compared with noon).
CONSTANCY_SCENARIOS = ("totems", "buoys", "dock", "deliver")
CONSTANCY_REGIMES = DAY_REGIMES

#: Outdoor regimes the drift table draws lights from, and lights drawn per regime.
DRIFT_REGIMES = ("noon", "afternoon", "golden-hour", "sunset", "blue-hour", "overcast", "haze")
DRIFT_LIGHTS = 20


def regime_drift(refl, person, person_d65, camera_d65, vocabulary: str, seed: int) -> dict:
    """Per outdoor regime, the share of surfaces named as under D65, by person and camera.

    Each surface is a vertical face lit by one of :data:`DRIFT_LIGHTS` seeded lights of the
    regime, turned to a seeded azimuth (towards the sun or away from it): the sun by its
    angle, half the sky, half the water. The person adapts to the face's light mixed with the
    ambient (:meth:`SimulatedPerson.seen_light`'s rule); the camera is on its fixed 5500 K
    preset, exposed for a white face in the same light, and on the scene preset.
    """
    from colourgym.optics._human import adapted_xyz, adapting_white, lab_of_adapted
    from colourgym.scene._lighting import LIGHT_DRAWS, REGIMES, outdoor_lights

    rng = np.random.default_rng(np.random.SeedSequence(seed).spawn(3)[2])
    n = len(refl)
    screen = cast(ScreenPerson, make_oracle("screen", vocabulary=vocabulary))
    fixed, scene_wb = CameraPipeline(), CameraPipeline(CameraModel(white_balance="scene"))
    out = {}
    for name in DRIFT_REGIMES:
        lights = outdoor_lights(rng.random((DRIFT_LIGHTS, LIGHT_DRAWS)), REGIMES[name])
        which = np.arange(n) % DRIFT_LIGHTS
        face_az = rng.uniform(-np.pi, np.pi, n)
        normal = np.stack([np.cos(face_az), np.sin(face_az)], axis=1)
        cos = np.clip(-(lights.sun_direction[which, :2] * normal).sum(axis=1), 0.0, None)
        face = face_light(
            cos, lights.sun_irradiance[which], lights.sun_spd[which],
            lights.sky_irradiance[which], lights.sky_spd[which],
            lights.water_irradiance[which], lights.water_spd[which],
        )  # fmt: skip
        sun_up = np.maximum(0.0, -lights.sun_direction[which, 2])
        ambient = ((lights.sun_irradiance[which] * sun_up)[:, None] * lights.sun_spd[which]
                   + lights.sky_irradiance[which, None] * lights.sky_spd[which])  # fmt: skip
        white = adapting_white(face, ambient, person.surface_weight)
        degree = np.asarray(person.viewing.degree(ambient)) if person.adaptation_degree is None \
            else np.full(n, person.adaptation_degree)  # fmt: skip
        lab = lab_of_adapted(adapted_xyz(refl * face_ratio(face, white), white, degree=degree,
                                         transform=person.transform))  # fmt: skip
        seen = np.array(person.names_of(lab))
        shots = {}
        for label, camera in (("camera", fixed), ("camera_scene_wb", scene_wb)):
            raw = np.stack([camera.raw(r, f) for r, f in zip(refl, face, strict=True)])
            white_raw = np.stack([camera.raw(np.ones_like(f), f) for f in face])
            raw = raw * camera.model.exposure / white_raw[:, 1:2]
            gains = np.stack([camera.gains(illuminant=f) for f in face])
            srgb = np.stack([camera.to_srgb(r, g) for r, g in zip(raw, gains, strict=True)])
            shots[label] = np.array(screen.names_of_pixels(list(srgb[:, None, :])))
        out[name] = {
            "person": float(np.mean(seen == person_d65)),
            "camera": float(np.mean(shots["camera"] == camera_d65)),
            "camera_scene_wb": float(np.mean(shots["camera_scene_wb"] == camera_d65)),
        }
    return out


def _answers(person: SimulatedPerson, lab: np.ndarray, rng: np.random.Generator) -> list:
    return [person.respond(x, rng).term for x in lab]


def oracle_report(
    *,
    n_people: int = 20,
    n_surfaces: int = 300,
    seed: int = 0,
    vocabulary: str = "basic11",
    lights: tuple[str, ...] = REPORT_LIGHTS,
    severity: float = 1.0,
    n_scenes: int = 300,
) -> dict[str, Any]:
    """Compute the oracle report as plain data (JSON-ready).

    Parameters
    ----------
    n_people
        People drawn from the seeded population for agreement and consistency.
    n_surfaces
        Random surfaces added to the 24 ColorChecker patches.
    seed
        Seed of the population, the surfaces and the answers.
    vocabulary
        The vocabulary everyone answers in.
    lights
        Lights compared with D65 for stability (CIE names or a CCT such as ``"2500K"``).
    severity
        Severity of the deficiencies compared with normal vision.
    n_scenes
        Scenes per scenario of the categorical-constancy table (0 for none).

    Returns
    -------
    dict
        ``parameters``; ``agreement`` (mean pairwise agreement of the population, the share
        of surfaces all name alike, abstentions counted as answers); ``consistency`` (share
        of surfaces a person names alike when asked twice, mean and range over people);
        ``stability`` (per light, the share of surfaces named as under D65 by the person
        and off the camera's pixels); ``deficiencies`` (per deficiency, the share of names
        changed and the commonest changes); ``constancy`` (the default ``person``'s
        categorical constancy by scenario and regime,
        :func:`~colourgym.oracle.categorical_constancy`).
    """
    if n_scenes < 0:
        raise ColourGymError(f"n_scenes must be >= 0, got {n_scenes}")
    if n_people < 2:
        raise ColourGymError(f"n_people must be >= 2 to measure agreement, got {n_people}")
    if n_surfaces < 0:
        raise ColourGymError(f"n_surfaces must be >= 0, got {n_surfaces}")
    names, refl = report_surfaces(n_surfaces, seed)
    d65 = illuminant_d65()
    ss = np.random.SeedSequence(seed)
    pop_seed, ask_seed = ss.spawn(2)
    people = [
        SimulatedPerson.from_persona(p, vocabulary) for p in sample_population(n_people, pop_seed)
    ]
    streams = [np.random.default_rng(s) for s in ask_seed.spawn(n_people)]
    first, second = [], []
    for person, rng in zip(people, streams, strict=True):
        lab = person.perceive(refl, d65)
        first.append(_answers(person, lab, rng))
        second.append(_answers(person, lab, rng))
    answers = np.array([[str(t) for t in row] for row in first])
    pairwise = [
        float(np.mean(answers[i] == answers[j])) for i, j in combinations(range(n_people), 2)
    ]
    unanimous = float(np.mean((answers == answers[0]).all(axis=0)))
    again = [
        float(np.mean(np.array(a, dtype=object) == np.array(b, dtype=object)))
        for a, b in zip(first, second, strict=True)
    ]
    abstained = float(np.mean(answers == "None"))

    person = cast(SimulatedPerson, make_oracle("noiseless", vocabulary=vocabulary))
    person_d65 = np.array(person.names_of(person.perceive(refl, d65)))
    camera_d65 = np.array(camera_names(refl, d65, vocabulary))
    stability = {}
    for light in lights:
        spd = _light(light)
        seen = np.array(person.names_of(person.perceive(refl, spd)))
        shot = np.array(camera_names(refl, spd, vocabulary))
        stability[light] = {
            "person": float(np.mean(seen == person_d65)),
            "camera": float(np.mean(shot == camera_d65)),
        }

    drift = regime_drift(refl, person, person_d65, camera_d65, vocabulary, seed)

    deficiencies = {}
    for kind in DEFICIENCIES:
        cvd = cast(SimulatedPerson, make_oracle(kind, vocabulary=vocabulary, severity=severity))
        seen = np.array(cvd.names_of(cvd.perceive(refl, d65)))
        changed = seen != person_d65
        pairs: dict[tuple[str, str], int] = {}
        for a, b in zip(person_d65[changed], seen[changed], strict=True):
            pairs[(str(a), str(b))] = pairs.get((str(a), str(b)), 0) + 1
        top = sorted(pairs.items(), key=lambda kv: (-kv[1], kv[0]))[:8]
        deficiencies[kind] = {
            "changed": float(changed.mean()),
            "changes": [{"normal": a, "seen": b, "count": n} for (a, b), n in top],
        }

    constancy = {}
    if n_scenes:
        default = cast(SimulatedPerson, make_oracle("person", vocabulary=vocabulary))
        constancy = categorical_constancy(
            default, CONSTANCY_SCENARIOS, CONSTANCY_REGIMES, n_scenes=n_scenes, seed=seed
        )

    return {
        "parameters": {
            "n_people": n_people,
            "n_surfaces": len(names),
            "seed": seed,
            "vocabulary": vocabulary,
            "lights": list(lights),
            "severity": severity,
            "surfaces": "24 ColorChecker N Ohta patches + Mallett 2019 reflectances of "
            f"{n_surfaces} seeded random sRGB colours",
            "n_scenes": n_scenes,
        },  # fmt: skip
        "agreement": {
            "pairwise": float(np.mean(pairwise)),
            "unanimous": unanimous,
            "abstained": abstained,
        },  # fmt: skip
        "consistency": {
            "mean": float(np.mean(again)),
            "min": float(np.min(again)),
            "max": float(np.max(again)),
        },  # fmt: skip
        "stability": stability,
        "regimes": drift,
        "deficiencies": deficiencies,
        "constancy": constancy,
    }


def _share(value) -> str:
    return "-" if value is None else f"{value:.1%}"


def _index(value) -> str:
    return "-" if value is None else f"{value:.2f}"


def format_constancy(constancy: dict[str, Any]) -> list[str]:
    """The categorical-constancy table, one line per scenario and regime."""
    if not constancy:
        return []
    lines = [
        "categorical constancy of the default person (the same objects in each regime; "
        "constancy index of a neutral face, 1 = the light discounted)",
        f"  {'scenario':9s} {'regime':12s} {'asked twice':>11s} {'as at noon':>10s} "
        f"{'paint name':>10s} {'index sunlit':>12s} {'shaded':>7s}",
    ]
    for scenario, rows in constancy.items():
        for regime, r in rows.items():
            lines.append(
                f"  {scenario:9s} {regime:12s} {r['retest']:11.1%} {r['vs_reference']:10.1%} "
                f"{_share(r['paint']):>10s} {_index(r['sunlit']):>12s} {_index(r['shaded']):>7s}"
            )
    return lines


def format_oracle_report(report: dict[str, Any]) -> str:
    """The report as plain-text tables."""
    p, a, c = report["parameters"], report["agreement"], report["consistency"]
    lines = [
        f"{p['n_people']} people, {p['n_surfaces']} surfaces, vocabulary {p['vocabulary']}, "
        f"seed {p['seed']}",
        f"agreement: pairwise {a['pairwise']:.1%}, unanimous {a['unanimous']:.1%}, "
        f"abstained {a['abstained']:.1%}",
        f"asked twice: same name {c['mean']:.1%} (people range {c['min']:.1%}-{c['max']:.1%})",
        "names as under D65:   person   camera",
    ]
    for light, s in report["stability"].items():
        lines.append(f"  {light:18s} {s['person']:7.1%} {s['camera']:8.1%}")
    if "regimes" in report:
        lines.append("name drift outdoors (faces in each regime's light): share named as under D65")
        lines.append(
            f"  {'regime':18s} {'person':>7s} {'camera 5500 K':>14s} {'camera scene':>13s}"
        )
        for regime, s in report["regimes"].items():
            lines.append(f"  {regime:18s} {s['person']:7.1%} {s['camera']:14.1%} "
                         f"{s['camera_scene_wb']:13.1%}")  # fmt: skip
    lines.append(f"deficiencies (severity {p['severity']}): names changed, commonest changes")
    for kind, d in report["deficiencies"].items():
        changes = ", ".join(f"{x['normal']}->{x['seen']} {x['count']}" for x in d["changes"][:4])
        lines.append(f"  {kind:7s} {d['changed']:6.1%}  {changes}")
    lines += format_constancy(report.get("constancy") or {})
    return "\n".join(lines)


def plot_oracle_report(report: dict[str, Any], path) -> None:
    """Draw the report as one PNG.

    Agreement and consistency, name stability across lighting for the person and the camera,
    and the share of names each deficiency changes; with a categorical-constancy table, a
    second row: per scenario and regime, names as at noon against names asked twice, names
    of the paint under D65, and the constancy index of sunlit and shaded neutral faces.
    """
    constancy = report.get("constancy") or {}
    rows = 2 if constancy else 1
    fig, grid = subplots(rows, 3, figsize=(13, 3.8 * rows), dpi=100, squeeze=False)
    axes = grid[0]
    ag, co = report["agreement"], report["consistency"]
    ax = axes[0]
    ax.bar(["pairwise", "unanimous", "asked twice"], [ag["pairwise"], ag["unanimous"], co["mean"]],
           color=["#4c72b0", "#55a868", "#c44e52"])  # fmt: skip
    ax.errorbar([2], [co["mean"]], yerr=[[co["mean"] - co["min"]], [co["max"] - co["mean"]]],
                color="black", capsize=4)  # fmt: skip
    ax.set_ylim(0, 1)
    ax.set_title("people agree (range over people)")
    lights = list(report["stability"])
    x = np.arange(len(lights))
    ax = axes[1]
    ax.bar(x - 0.2, [report["stability"][k]["person"] for k in lights], 0.4, label="person")
    ax.bar(x + 0.2, [report["stability"][k]["camera"] for k in lights], 0.4, label="camera pixels")
    ax.set_xticks(x, lights)
    ax.set_ylim(0, 1)
    ax.set_title("names kept from D65")
    ax.legend(fontsize="small")
    ax = axes[2]
    kinds = list(report["deficiencies"])
    ax.bar(kinds, [report["deficiencies"][k]["changed"] for k in kinds], color="#8172b2")
    ax.set_ylim(0, 1)
    ax.set_title(f"names changed by deficiency (severity {report['parameters']['severity']})")
    if constancy:
        _plot_constancy(grid[1], constancy)
    p = report["parameters"]
    fig.suptitle(
        f"{p['n_people']} people, {p['n_surfaces']} surfaces, vocabulary {p['vocabulary']}, "
        f"seed {p['seed']}",
        fontsize="small",
    )
    fig.tight_layout()
    fig.savefig(path, metadata={"Software": None})


def _plot_constancy(axes, constancy: dict[str, Any]) -> None:
    """The categorical-constancy row of :func:`plot_oracle_report`."""
    colours = ("#4c72b0", "#55a868", "#c44e52", "#8172b2", "#ccb974", "#64b5cd")
    for k, (scenario, rows) in enumerate(constancy.items()):
        regimes = list(rows)
        x = np.arange(len(regimes))
        c = colours[k % len(colours)]
        retest = rows[regimes[0]]["retest"]
        axes[0].plot(x, [rows[r]["vs_reference"] for r in regimes], "o-", color=c, label=scenario)
        axes[0].axhline(retest, color=c, ls=":", lw=1)
        paint = [np.nan if rows[r]["paint"] is None else rows[r]["paint"] for r in regimes]
        axes[1].plot(x, paint, "o-", color=c, label=scenario)
        for kind, marker in (("sunlit", "o-"), ("shaded", "s--")):
            values = [np.nan if rows[r][kind] is None else rows[r][kind] for r in regimes]
            axes[2].plot(x, values, marker, color=c, ms=4)
    for kind, marker in (("sunlit faces", "o-"), ("shaded faces", "s--")):
        axes[2].plot([], [], marker, color="black", ms=4, label=kind)
    for ax in axes:
        ax.set_xticks(x, regimes, rotation=40, ha="right", fontsize="small")
    axes[0].set_ylim(0.6, 1.0)
    axes[0].set_title("names as at noon (dotted: asked twice at noon)", fontsize="medium")
    axes[0].legend(fontsize="x-small")
    axes[1].set_ylim(0.6, 1.0)
    axes[1].set_title("noise-free names equal to the paint's under D65", fontsize="medium")
    axes[2].axhspan(0.7, 0.9, color="0.9", zorder=0)
    axes[2].set_ylim(0.4, 1.0)
    axes[2].set_title("constancy index of a neutral face (grey: 0.7-0.9)", fontsize="medium")
    axes[2].legend(fontsize="x-small")
