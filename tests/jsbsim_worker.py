"""The subprocess side of the JSBSim reference harness (``tests/jsbsim_reference.py``).

Run as ``python tests/jsbsim_worker.py`` by :class:`jsbsim_reference.Reference`: it reads one
JSON request per line on stdin and answers one JSON line per request on its stdout (JSBSim's
own console output is sent to stderr, so that it cannot mix with the answers).  One worker
serves one aircraft: JSBSim can crash on some models, and a crash then ends this process, not
the test session.

**The reference model** (:func:`build_reference`) is a modified copy of the aircraft, written
in a temporary root whose ``engine/``, ``systems/`` and the aircraft folder's other entries are
links to the original ones:

- the ``<flight_control>``, ``<autopilot>`` and every ``<system>`` are removed, and replaced by
  one channel of plain ``<summer>`` components, one per property the aerodynamics read that an
  FCS or a system writes (or that nothing in the core writes: ``fcs/*``, ``gear/*``,
  ``systems/*`` …); each summer's input is ``reference/<name>``, so what the harness sets is
  what the aero reads.  A static map of a surface position that the aero reads (an
  ``aerosurface_scale`` or ``pure_gain`` whose input is a ``…-pos-rad``/``…-pos-deg``, e.g. the
  787-8's ``fcs/elevator-pos-norm``) is kept, after the summers.  Everything a system computed
  is held at 0 unless set; ``fcs/mag-*`` of the core follow their surface;
- gear up (``gear/gear-pos-norm`` and ``gear/gear-cmd-norm`` 0);
- the top-level ``<input>`` (sockets) and ``<output>`` (files) are removed;
- a ``<planet>``: a sphere of radius a = 20 925 646.32546 ft (WGS84's equatorial radius),
  ``rotation_rate`` 0, ``J2`` 0, and the standard gravity model (``simulation/gravity-model``
  0: g = GM/r², radial); the aircraft flies over latitude 0, longitude 0.

**A state** is set through the ICs in this order: position (latitude, longitude, terrain, then
``ic/h-sl-ft``: the position moves a velocity set before it), Euler angles, then the velocity
in the local frame (``ic/vn-fps``…, each stored exactly: the body-axis setters ``ic/u-fps``…
rotate the stored velocity back and forth and drift by ~30 ulp over many states) and the body
rates (relative to the ECEF frame, which is inertial here).  Then the controls, ``run_ic``, the
wind zeroed (the IC turns the rounding of (vt, α, β) − v_NED into a wind of ~1e-13 ft/s),
the engines' N2 at their steady value, and ``run()`` with integration
suspended until α̇ and ``aero/cl-squared`` (both taken by JSBSim from the previous frame) and
the six accelerations move by at most 16 ulp between two frames (``SETTLED``; 2–4 frames
after ``run_ic`` measured, the f16 and the gliders without α̇ or cl-squared 1–2).  With integration suspended
JSBSim's turbine computes its steady thrust for the throttle (``FGTurbine::Trim``), whatever N2.
"""

from __future__ import annotations

import copy
import json
import math
import os
import re
import shutil
import sys
import tempfile
from pathlib import Path
from typing import Any

try:  # parse the shipped XML without entity expansion where defusedxml is installed
    from defusedxml import ElementTree as SafeET
except ImportError:  # pragma: no cover - the harness needs only jsbsim
    import xml.etree.ElementTree as SafeET
import xml.etree.ElementTree as ET

#: WGS84's semi-major axis, the reference planet's radius (ft)
RADIUS_FT = 20925646.32546
#: JSBSim's (WGS84) GM, ft^3/s^2
GM_FT3_S2 = 14.0764417572e15

#: property namespaces the JSBSim core writes: never given a summer
CORE = (
    "aero/",
    "velocities/",
    "metrics/",
    "atmosphere/",
    "attitude/",
    "position/",
    "inertia/",
    "accelerations/",
    "simulation/",
    "propulsion/",
    "forces/",
    "moments/",
    "inertial/",
    "ic/",
)
#: FCS surfaces whose ``fcs/mag-<x>`` the core derives from ``fcs/<x>``
MAG_OF = {
    "fcs/mag-elevator-pos-rad": "fcs/elevator-pos-rad",
    "fcs/mag-left-aileron-pos-rad": "fcs/left-aileron-pos-rad",
    "fcs/mag-right-aileron-pos-rad": "fcs/right-aileron-pos-rad",
    "fcs/mag-rudder-pos-rad": "fcs/rudder-pos-rad",
    "fcs/mag-speedbrake-pos-rad": "fcs/speedbrake-pos-rad",
    "fcs/mag-spoiler-pos-rad": "fcs/spoiler-pos-rad",
}
FCS_ELEMENTS = ("flight_control", "autopilot", "system")
STATIC_MAPS = ("aerosurface_scale", "pure_gain")
POSITION = re.compile(r"-pos-(rad|deg)$")

#: the body forces and moments (lbf, lbf ft), accelerations and state read back
READ = [
    *(f"forces/fb{a}-{k}-lbs" for k in ("aero", "prop", "total") for a in "xyz"),
    *(f"moments/{a}-{k}-lbsft" for k in ("aero", "prop", "total") for a in "lmn"),
    *(f"forces/fw{a}-aero-lbs" for a in "xyz"),
    *(f"accelerations/{a}dot-ft_sec2" for a in "uvw"),
    *(f"accelerations/{a}dot-rad_sec2" for a in "pqr"),
    "accelerations/gravity-ft_sec2",
    *(f"velocities/{a}-fps" for a in "uvw"),
    *(f"velocities/{a}-rad_sec" for a in "pqr"),
    "velocities/vt-fps",
    "velocities/h-dot-fps",
    *(f"velocities/{a}dot-rad_sec" for a in ("phi", "theta", "psi")),
    "velocities/mach",
    "velocities/vc-kts",
    "velocities/ve-kts",
    *(f"attitude/{a}-rad" for a in ("phi", "theta", "psi")),
    "aero/alpha-rad",
    "aero/beta-rad",
    "aero/alphadot-rad_sec",
    "aero/betadot-rad_sec",
    "aero/cl-squared",
    "aero/qbar-psf",
    "aero/bi2vel",
    "aero/ci2vel",
    "aero/h_b-mac-ft",
    "position/h-sl-ft",
    "atmosphere/T-R",
    "atmosphere/P-psf",
    "atmosphere/rho-slugs_ft3",
    "atmosphere/a-fps",
    "atmosphere/density-altitude",
    "inertia/mass-slugs",
    "inertia/weight-lbs",
    *(f"inertia/cg-{a}-in" for a in "xyz"),
    *(f"inertia/i{a}-slugs_ft2" for a in ("xx", "yy", "zz", "xy", "xz", "yz")),
    *(f"metrics/aero-rp-{a}-in" for a in "xyz"),
    "metrics/Sw-sqft",
    "metrics/bw-ft",
    "metrics/cbarw-ft",
]
SETTLE = [
    "aero/alphadot-rad_sec",
    "aero/betadot-rad_sec",
    "aero/cl-squared",
    *(f"accelerations/{a}dot-ft_sec2" for a in "uvw"),
    *(f"accelerations/{a}dot-rad_sec2" for a in "pqr"),
]
MAX_FRAMES = 60
#: settled: no quantity of SETTLE moves by more than this times max(1, |value|) between two
#: frames (ft/s², rad/s², rad/s; cl-squared 1): 16 ulp, as JSBSim's fixed-point iteration
#: can end in a last-bit limit cycle (over 200 wide random states of each of the 22 aircraft
#: ≤ 6 of 200 reach MAX_FRAMES, cycling by ≤ 1.1e-14; 200 frames give the same to 1e-14)
SETTLED = 2.0**-48


# ------------------------------------------------------------------ the XML
def _parse(path: Path) -> ET.Element:
    """The root of a shipped XML file: no external entities; internal ones (global5000's
    DOCTYPE) expanded, as JSBSim's own parser does."""
    try:
        return SafeET.parse(path, forbid_entities=False).getroot()
    except TypeError:  # xml.etree without defusedxml
        return SafeET.parse(path).getroot()


def _xml_file(base: Path, name: str) -> Path:
    return base / (name if name.endswith(".xml") else name + ".xml")


def _included(el: ET.Element, dirs: list[Path]) -> ET.Element:
    """The element, or the root of the file its ``file=`` names (looked up in ``dirs``)."""
    name = el.get("file")
    if not name:
        return el
    for d in dirs:
        path = _xml_file(d, name)
        if path.is_file():
            return _parse(path)
    raise FileNotFoundError(f"{name}: not found in {[str(d) for d in dirs]}")


def _property_name(text: str) -> str:
    return text.strip().lstrip("-").strip()


def aero_reads(aero: ET.Element) -> tuple[list[str], list[str]]:
    """(the aero functions' names in document order, the other properties the aero reads)."""
    names = [f.get("name") for f in aero.iter("function") if f.get("name")]
    reads: list[str] = []
    for el in aero.iter():
        if el.tag in ("property", "independentVar") and el.text and el.text.strip():
            p = _property_name(el.text)
            if p not in names and p not in reads:
                reads.append(p)
    return names, reads


def _component_outputs(comp: ET.Element) -> list[str]:
    outs = [o.text.strip() for o in comp.findall("output") if o.text]
    name = comp.get("name", "")
    if "/" in name:
        outs.append(name)
    elif name:
        outs.append("fcs/" + name.lower().replace(" ", "-"))
    return outs


def fcs_writers(fdm: ET.Element, dirs: list[Path]) -> dict[str, ET.Element]:
    """{property: the FCS/system component writing it} over every FCS and system element."""
    writers: dict[str, ET.Element] = {}
    for top in fdm:
        if top.tag not in FCS_ELEMENTS:
            continue
        for channel in _included(top, dirs).iter("channel"):
            for comp in channel:
                for out in _component_outputs(comp):
                    writers.setdefault(out, comp)
    return writers


def _static_map(comp: ET.Element | None) -> str | None:
    """The surface position a kept static map reads, or None if ``comp`` is not one."""
    if comp is None or comp.tag not in STATIC_MAPS:
        return None
    inputs = comp.findall("input")
    if len(inputs) != 1 or not inputs[0].text:
        return None
    source = _property_name(inputs[0].text)
    return source if POSITION.search(source) else None


def plan_controls(reads: list[str], writers: dict[str, ET.Element]) -> tuple[list[str], list]:
    """(the properties given a summer, the static-map components kept after them)."""
    summed: list[str] = []
    kept: list[ET.Element] = []

    def add(p: str) -> None:
        if p not in summed:
            summed.append(p)

    for p in reads:
        if p.startswith(CORE) or p.startswith("fcs/throttle-pos-norm"):
            continue
        if p in MAG_OF:
            add(MAG_OF[p])
            continue
        source = _static_map(writers.get(p))
        if source is not None:
            add(source)
            kept.append(writers[p])
        else:
            add(p)
    return summed, kept


def reference_input(prop: str) -> str:
    """The harness's input property of the summer writing ``prop``."""
    return "reference/" + re.sub(r"[^A-Za-z0-9_-]", "_", prop)


def _summer(prop: str) -> ET.Element:
    comp = ET.Element("summer", name="reference-" + re.sub(r"[^A-Za-z0-9_-]", "-", prop))
    ET.SubElement(comp, "input").text = reference_input(prop)
    ET.SubElement(comp, "output").text = prop
    return comp


def _planet(gm: float) -> ET.Element:
    planet = ET.Element("planet", name="non-rotating sphere")
    for tag, value in (
        ("equatorial_radius", RADIUS_FT),
        ("polar_radius", RADIUS_FT),
        ("rotation_rate", 0.0),
        ("GM", gm),
        ("J2", 0.0),
    ):
        ET.SubElement(planet, tag).text = repr(value)
    return planet


def _link_aircraft_dir(src: Path, dst: Path, skip: str) -> None:
    dst.mkdir(parents=True)
    for entry in src.iterdir():
        if entry.name != skip:
            (dst / entry.name).symlink_to(entry)


def build_reference(root: str, aircraft: str, workdir: str, gm: float = GM_FT3_S2) -> dict:
    """Write the reference model of ``aircraft`` (a folder of ``root/aircraft``) under
    ``workdir`` (a root linking ``root``'s engine/ and systems/); return what it did."""
    src_dir = Path(root) / "aircraft" / aircraft
    xml_path = _xml_file(src_dir, aircraft)
    fdm = _parse(xml_path)
    dirs = [src_dir / "Systems", src_dir / "systems", Path(root) / "systems", src_dir]
    aero_el = fdm.find("aerodynamics")
    aero = _included(aero_el, [src_dir]) if aero_el is not None else ET.Element("aerodynamics")
    functions, reads = aero_reads(aero)
    summed, kept = plan_controls(reads, fcs_writers(fdm, dirs))
    removed = [el for el in fdm if el.tag in (*FCS_ELEMENTS, "input", "output", "planet")]
    for el in removed:
        fdm.remove(el)
    fcs = ET.SubElement(fdm, "flight_control", name="symflight reference: plain summers")
    channel = ET.SubElement(fcs, "channel", name="reference")
    channel.extend([_summer(p) for p in summed] + [copy.deepcopy(c) for c in kept])
    fdm.insert(0, _planet(gm))
    work = Path(workdir)
    for sub in ("engine", "systems"):
        if (Path(root) / sub).exists():
            (work / sub).symlink_to(Path(root) / sub)
    out_dir = work / "aircraft" / aircraft
    _link_aircraft_dir(src_dir, out_dir, xml_path.name)
    ET.ElementTree(fdm).write(out_dir / xml_path.name, encoding="utf-8", xml_declaration=True)
    return {
        "aircraft": aircraft,
        "xml": str(xml_path),
        "functions": functions,
        "axes": {
            ax.get("name"): [f.get("name") for f in ax.findall("function")]
            for ax in aero.findall("axis")
        },
        "reads": reads,
        "summed": summed,
        "inputs": {p: reference_input(p) for p in summed},
        "kept_maps": [f"{c.tag} {c.get('name')}" for c in kept],
        "removed": [f"{el.tag} {el.get('name') or el.get('file') or ''}".strip() for el in removed],
        "GM": gm,
        "radius_ft": RADIUS_FT,
    }


def engine_idle_n2(root: str, aircraft: str, fdm: ET.Element) -> list[tuple[float, float]]:
    """(IdleN2, MaxN2) of every engine (JSBSim's defaults 60, 100 where a file has none)."""
    src_dir = Path(root) / "aircraft" / aircraft
    prop = fdm.find("propulsion")
    out = []
    for eng in [] if prop is None else prop.findall("engine"):
        path = None
        for d in (src_dir / "Engines", src_dir / "engines", Path(root) / "engine"):
            if _xml_file(d, eng.get("file", "")).is_file():
                path = _xml_file(d, eng.get("file", ""))
                break
        el = _parse(path) if path else ET.Element("none")
        idle = el.findtext("idlen2")
        top = el.findtext("maxn2")
        out.append((float(idle) if idle else 60.0, float(top) if top else 100.0))
    return out


# ------------------------------------------------------------------ the evaluation
def ned_velocity(s: dict[str, Any]) -> tuple[float, float, float]:
    """The velocity (north, east, down; ft/s) of V, α, β at the attitude φ, θ, ψ (3-2-1):
    (u, v, w) = V (cos α cos β, sin β, sin α cos β), rotated by the transpose of T_l2b."""
    V, a, b = s["V"], s.get("alpha", 0.0), s.get("beta", 0.0)
    u, v, w = V * math.cos(a) * math.cos(b), V * math.sin(b), V * math.sin(a) * math.cos(b)
    sf, cf = math.sin(s.get("phi", 0.0)), math.cos(s.get("phi", 0.0))
    st, ct = math.sin(s.get("theta", 0.0)), math.cos(s.get("theta", 0.0))
    sp, cp = math.sin(s.get("psi", 0.0)), math.cos(s.get("psi", 0.0))
    return (
        u * ct * cp + v * (sf * st * cp - cf * sp) + w * (cf * st * cp + sf * sp),
        u * ct * sp + v * (sf * st * sp + cf * cp) + w * (cf * st * sp - sf * cp),
        -u * st + v * sf * ct + w * cf * ct,
    )


class Evaluator:
    """One loaded reference model; :meth:`evaluate` answers a state (see the module text)."""

    def __init__(self, root: str, aircraft: str, gm: float = GM_FT3_S2) -> None:
        import jsbsim

        self.work = tempfile.mkdtemp(prefix="jsbsim-reference-")
        _WORKDIRS.append(self.work)
        self.info = build_reference(root, aircraft, self.work, gm)
        original = _parse(Path(self.info["xml"]))
        self.n2 = engine_idle_n2(root, aircraft, original)
        self.fdm = jsbsim.FGFDMExec(self.work, None)
        self.fdm.set_debug_level(0)
        if not self.fdm.load_model(aircraft):
            raise RuntimeError(f"JSBSim could not load the reference model of {aircraft}")
        self.fdm["simulation/gravity-model"] = 0
        catalog = [p.split(" ")[0] for p in self.fdm.query_property_catalog("aero/").split("\n")]
        self.aero_props = sorted(
            {p for p in catalog if p.startswith(("aero/function/", "aero/coefficient/"))}
            | {f for f in self.info["functions"] if self.fdm.get_property_manager().hasNode(f)}
        )
        manager = self.fdm.get_property_manager()
        self.read = [p for p in READ if manager.hasNode(p)]
        self.read += [p for p in self.info["reads"] if manager.hasNode(p) and p not in self.read]
        #: what an aircraft without engines lacks, answered as 0 (no propulsive load)
        self.zero = [p for p in READ if p not in self.read and "-prop-" in p]
        self.engines = len(self.n2)
        self.info.update(engines=self.engines, idle_max_n2=self.n2, aero_properties=self.aero_props)

    def _set_ic(self, s: dict[str, Any]) -> None:
        f = self.fdm
        f["ic/lat-geod-deg"] = 0.0
        f["ic/long-gc-deg"] = 0.0
        f["ic/terrain-elevation-ft"] = 0.0
        f["ic/h-sl-ft"] = s["h"]
        f["ic/phi-rad"] = s.get("phi", 0.0)
        f["ic/theta-rad"] = s.get("theta", 0.0)
        f["ic/psi-true-rad"] = s.get("psi", 0.0)
        for key, value in zip(
            ("ic/vn-fps", "ic/ve-fps", "ic/vd-fps"), ned_velocity(s), strict=True
        ):
            f[key] = value
        f["ic/p-rad_sec"] = s.get("p", 0.0)
        f["ic/q-rad_sec"] = s.get("q", 0.0)
        f["ic/r-rad_sec"] = s.get("r", 0.0)

    def _zero_wind(self) -> None:
        """No wind: the IC makes one of (vt, α, β) − v_NED, ~1e-13 ft/s of rounding."""
        for axis in ("north", "east", "down"):
            self.fdm[f"atmosphere/wind-{axis}-fps"] = 0.0
            self.fdm[f"atmosphere/gust-{axis}-fps"] = 0.0

    def _set_controls(self, values: dict[str, float]) -> list[float]:
        """Set the controls and held properties; return each engine's throttle."""
        f = self.fdm
        throttle = [0.0] * self.engines
        for prop in self.info["summed"]:
            f[reference_input(prop)] = 0.0
        f["gear/gear-cmd-norm"] = 0.0
        f["gear/gear-pos-norm"] = 0.0
        for key, value in values.items():
            m = re.fullmatch(r"fcs/throttle-(?:pos|cmd)-norm(?:\[(\d+)\])?", key)
            if key == "throttle":
                throttle = [value] * self.engines
            elif m:
                throttle[int(m.group(1) or 0)] = value
            elif key in self.info["inputs"]:
                f[self.info["inputs"][key]] = value
            elif f.get_property_manager().hasNode(key):
                f[key] = value
            else:
                raise KeyError(f"{key}: not a property of the reference model")
        for i, t in enumerate(throttle):
            f[f"fcs/throttle-cmd-norm[{i}]"] = t
            f[f"fcs/throttle-pos-norm[{i}]"] = t
        return throttle

    def _engines_steady(self, throttle: list[float]) -> None:
        f = self.fdm
        f["propulsion/set-running"] = -1
        for i, (t, (idle, top)) in enumerate(zip(throttle, self.n2, strict=True)):
            if f.get_property_manager().hasNode(f"propulsion/engine[{i}]/n2"):
                f[f"propulsion/engine[{i}]/n2"] = idle + min(t, 1.0) * (top - idle)

    def _settle(self, min_frames: int = 1) -> tuple[int, float]:
        """``run()`` with integration suspended until the previous-frame inputs settle (and
        at least ``min_frames`` times)."""
        f = self.fdm
        f.suspend_integration()
        last = [f[p] for p in SETTLE]
        change = math.inf
        for frame in range(1, max(MAX_FRAMES, min_frames) + 1):
            f.run()
            now = [f[p] for p in SETTLE]
            change = max(abs(a - b) / max(1.0, abs(a)) for a, b in zip(now, last, strict=True))
            if change <= SETTLED and frame >= min_frames:
                return frame, change
            last = now
        return frame, change

    def evaluate(self, s: dict[str, Any]) -> dict[str, Any]:
        """The reference's answer at one state (JSBSim units: ft, s, rad, lbf, slug)."""
        self._set_ic(s)
        values = {**s.get("held", {}), **s.get("controls", {})}
        throttle = self._set_controls(values)
        self.fdm.run_ic()
        self._zero_wind()
        self._engines_steady(throttle)
        frames, change = self._settle(int(s.get("frames", 1)))
        f = self.fdm
        out = {p: f[p] for p in self.read}
        out.update(dict.fromkeys(self.zero, 0.0))
        out.update({p: f[p] for p in self.aero_props})
        for i in range(self.engines):
            for k in ("thrust-lbs", "n2"):
                name = f"propulsion/engine[{i}]/{k}"
                if f.get_property_manager().hasNode(name):
                    out[name] = f[name]
            out[f"fcs/throttle-pos-norm[{i}]"] = f[f"fcs/throttle-pos-norm[{i}]"]
        out.update({p: f[p] for p in self.info["summed"]})
        out["settle_frames"] = frames
        out["settle_change"] = change
        return out


def _serve(reader, writer) -> None:
    evaluator = None
    try:
        _answer(reader, writer, evaluator)
    finally:  # the reference model's temporary root (links only, and one XML file)
        for work in _WORKDIRS:
            shutil.rmtree(work, ignore_errors=True)


_WORKDIRS: list[str] = []


def _answer(reader, writer, evaluator) -> None:
    for line in reader:
        req = json.loads(line)
        try:
            if req["cmd"] == "init":
                evaluator = Evaluator(req["root"], req["aircraft"], req.get("GM") or GM_FT3_S2)
                answer: Any = evaluator.info
            elif req["cmd"] == "evaluate":
                answer = [evaluator.evaluate(s) for s in req["states"]]
            else:
                break
            reply = {"ok": answer}
        except Exception as exc:  # noqa: BLE001 - reported to the API side, one line
            reply = {"error": f"{type(exc).__name__}: {exc}"}
        writer.write(json.dumps(reply) + "\n")
        writer.flush()


def main() -> None:
    """Answer requests on stdin; JSBSim's console output goes to stderr."""
    answers = os.fdopen(os.dup(1), "w")
    os.dup2(2, 1)
    sys.stdout = sys.stderr
    os.environ.setdefault("JSBSIM_DEBUG", "0")
    _serve(sys.stdin, answers)


if __name__ == "__main__":
    main()
