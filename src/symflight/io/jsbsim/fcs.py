"""The ``controls:`` of an imported JSBSim aircraft: the FCS bypassed, the surfaces the aero reads.

The deck's ``elevator``, ``aileron`` and ``rudder`` are the surface positions in rad that
the aerodynamics read (``fcs/elevator-pos-rad``, ``fcs/rudder-pos-rad``, and
``fcs/left-aileron-pos-rad`` -- ``fcs/aileron-pos-rad`` on the f16), with the limits
the FCS component writing each gives (an ``aerosurface_scale``'s ``range`` times its
gain, a ``clipto``, a ``kinematic``'s detents; followed through unit-gain components).
JSBSim's ``fcs/mag-*`` are the absolute values (``abs(elevator)``).  A normalised position
the FCS derives statically from a surface position (an ``aerosurface_scale`` or
``pure_gain`` of it, linear through 0) is that multiple of the surface; one that is not
linear through 0 is refused, and an aero that reads a primary surface only through a
position the FCS does not derive statically (the T38) is refused.  Every other ``fcs/*``,
``gear/*``, ``systems/*`` property the aero reads becomes a held control at 0 (gear up,
flaps, brakes and spoilers retracted), named after the property -- or, where no component
writes it, at the value JSBSim keeps it at (0; ``gear/gear-pos-norm`` 1: a fixed gear).
Where a surface the aero reads is fed, through the FCS, by a state (``velocities/*``,
``aero/*``, ``attitude/*``, ``accelerations/*``: a yaw damper, an SAS), one warning names
the chain: JSBSim's own modes include that feedback, the imported deck's do not.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from xml.etree.ElementTree import Element

from symflight.io.jsbsim.xmlunits import aircraft_name
from symflight.io.yamlio import suggest
from symflight.physics.variables import PRIMARY_CONTROLS

__all__ = ["ControlResult", "control_map", "PRIMARY", "STATE_PREFIXES"]

#: the deck's primary surfaces and the JSBSim properties (in rad) each may be read as
PRIMARY = {
    "elevator": ("fcs/elevator-pos-rad",),
    "aileron": ("fcs/left-aileron-pos-rad", "fcs/aileron-pos-rad"),
    "rudder": ("fcs/rudder-pos-rad",),
}
#: properties that are states of the aircraft (a feedback through the FCS is warned of)
STATE_PREFIXES = ("velocities/", "aero/", "attitude/", "accelerations/")
#: the FCS component elements (FGFCS::Load)
_COMPONENTS = frozenset(
    "actuator aerosurface_scale pure_gain scheduled_gain summer switch fcs_function kinematic "
    "lag_filter lead_lag_filter washout_filter second_order_filter integrator pid deadband "
    "sensor accelerometer gyro magnetometer distributor linear_actuator angle "
    "waypoint_heading waypoint_distance".split()
)
#: components whose output follows their one input with unit static gain
_FOLLOWERS = frozenset(
    "actuator lag_filter lead_lag_filter second_order_filter sensor deadband "
    "linear_actuator".split()
)
_MAX_DEPTH = 40
#: the value JSBSim gives a property no component writes (FGFCS: the gear starts down)
_UNWRITTEN = {"gear/gear-pos-norm": 1.0}
#: properties no component writes that JSBSim's core does: FGFCS ties
#: ``fcs/throttle-pos-norm`` (index 0) to engine 0's throttle position
_CORE_WRITTEN = {
    "fcs/throttle-pos-norm": "engine 0's throttle position (FGFCS)",
    "fcs/throttle-pos-norm[0]": "engine 0's throttle position (FGFCS)",
}


@dataclass(frozen=True)
class ControlResult:
    """The control map of an imported aircraft.

    Attributes
    ----------
    substitutions : dict
        JSBSim property → (deck variable, factor), property = factor × variable.
    controls : dict
        The deck's ``controls:`` block.
    warnings : list of str
        One line per surface fed by a state through the FCS, and per limit guessed.
    refusals : list of str
        One line per reason the controls cannot be imported.
    """

    substitutions: dict[str, tuple[str, float]] = field(default_factory=dict)
    controls: dict[str, dict] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)
    refusals: list[str] = field(default_factory=list)


def _property_name(name: str) -> str:
    """A component's own property (FGFCSComponent::bind, mkPropertyName(name, true))."""
    name = name.strip()
    if "/" in name:
        return name
    return "fcs/" + "".join("-" if c.isspace() else c.lower() for c in name)


def _inputs(comp: Element) -> list[tuple[str, float]]:
    """The properties a component reads as signals, with their sign (``-fcs/x``)."""
    out = []
    for el in comp.findall("input"):
        text = (el.text or "").strip()
        if text:
            out.append((text[1:], -1.0) if text.startswith("-") else (text, 1.0))
    if comp.tag in ("fcs_function", "switch"):
        for el in comp.iter():
            if el.tag == "property" or (
                el.tag in ("default", "test") and "/" in el.get("value", "")
            ):
                text = (el.text or "").strip() if el.tag == "property" else el.get("value", "")
                text = text.lstrip("-")
                if text:
                    out.append((text, 1.0))
    return out


def _conditions(comp: Element) -> list[str]:
    """The properties a switch's tests compare (``aero/alpha-rad gt 0.2618``): what it
    switches on, not a signal it passes on."""
    if comp.tag != "switch":
        return []
    words = (w for test in comp.iter("test") for w in (test.text or "").split())
    return [w.lstrip("-") for w in words if "/" in w]


def _blocks(root: Element, load_system: Callable[[str], Element]) -> Iterator[Element]:
    for el in root:
        if el.tag not in ("flight_control", "system", "autopilot"):
            continue
        if el.get("file") and el.find("channel") is None:  # not spliced in already: its
            yield load_system(el.get("file"))  # children, if any, are property values
        yield el


def _writers(root: Element, load_system: Callable[[str], Element]) -> dict[str, Element]:
    """Property → the FCS or system component writing it (the last one, as JSBSim runs)."""
    writers: dict[str, Element] = {}
    for block in _blocks(root, load_system):
        for comp in block.iter():
            if comp.tag not in _COMPONENTS or not comp.get("name"):
                continue
            writers[_property_name(comp.get("name", ""))] = comp
            for out in comp.findall("output"):
                if (out.text or "").strip():
                    writers[(out.text or "").strip()] = comp
    return writers


def _num(el: Element | None, tag: str) -> float | None:
    if el is None or el.find(tag) is None:
        return None
    try:
        return float((el.find(tag).text or "").strip())
    except ValueError:
        return None  # a property: not a static value


def _clip(comp: Element) -> tuple[float, float] | None:
    clip = comp.find("clipto")
    lo, hi = _num(clip, "min"), _num(clip, "max")
    if clip is None or clip.get("type") == "cyclic" or lo is None or hi is None:
        return None
    return lo, hi


def _scale(comp: Element) -> tuple[float, float, float, float, float, bool] | None:
    """An aerosurface_scale's domain, range, gain and zero_centered (FGGain's defaults)."""
    domain, rng = comp.find("domain"), comp.find("range")
    in_lo, in_hi = _num(domain, "min"), _num(domain, "max")
    if in_lo is None or in_hi is None:
        in_lo, in_hi = -1.0, 1.0
    out_lo, out_hi = _num(rng, "min"), _num(rng, "max")
    gain = 1.0 if comp.find("gain") is None else _num(comp, "gain")
    if out_lo is None or out_hi is None or gain is None:
        return None
    zc = (comp.findtext("zero_centered") or "").strip() not in ("0", "false")
    return in_lo, in_hi, out_lo, out_hi, gain, zc


def _detents(comp: Element) -> tuple[float, float] | None:
    values = [_num(s, "position") for s in comp.iter("setting")]
    if not values or None in values:
        return None
    return min(values), max(values)  # the output is in the detents' unit (noscale or not)


def _own_limits(comp: Element) -> tuple[float, float] | None:
    """The output range a component gives by itself (before its inputs'), if it does."""
    clip = _clip(comp)
    if clip is not None:
        return clip
    if comp.tag == "aerosurface_scale":
        s = _scale(comp)
        if s is not None:
            lo, hi = sorted((s[2] * s[4], s[3] * s[4]))
            return lo, hi
    if comp.tag == "kinematic":
        return _detents(comp)
    return None


def _limits(prop: str, writers: dict[str, Element], depth: int = 0) -> tuple[float, float] | None:
    """The range of ``prop`` the FCS gives (None where it cannot be read statically)."""
    comp = writers.get(prop)
    if comp is None or depth > _MAX_DEPTH:
        return None
    own = _own_limits(comp)
    if own is not None:
        return own
    ins = _inputs(comp)
    gain = _num(comp, "gain") if comp.find("gain") is not None else 1.0
    if len(ins) == 1 and gain is not None and (comp.tag in _FOLLOWERS or comp.tag == "pure_gain"):
        sub = _limits(ins[0][0], writers, depth + 1)
        if sub is not None:
            k = ins[0][1] * gain
            lo, hi = sorted((k * sub[0], k * sub[1]))
            return lo, hi
    return None


def _linear_map(comp: Element) -> float | None | str:
    """The factor k of a component's static output = k × its one input, or why not."""
    if comp.tag == "pure_gain":
        return 1.0 if comp.find("gain") is None else _num(comp, "gain")
    if comp.tag != "aerosurface_scale":
        return None
    s = _scale(comp)
    if s is None:
        return "its domain, range or gain is not a number"
    in_lo, in_hi, out_lo, out_hi, gain, zc = s
    if zc:
        up, down = out_hi / in_hi, out_lo / in_lo
        if up != down:
            return f"it scales by {up * gain!r} above 0 and {down * gain!r} below"
        return up * gain
    at0 = out_lo + ((0.0 - in_lo) / (in_hi - in_lo)) * (out_hi - out_lo)
    if at0 != 0.0:
        return f"it is {at0 * gain!r} at 0 (not zero-centred)"
    return (out_hi - out_lo) / (in_hi - in_lo) * gain


def _state_chain(
    prop: str, writers: dict[str, Element], sources: tuple[str, ...] = STATE_PREFIXES
) -> list[str] | None:
    """The first chain of components from ``prop`` back to a state (or other ``sources``);
    a switch on the way is marked (it may be off: the global5000's altitude hold)."""
    seen: set[str] = set()

    def walk(p: str, depth: int) -> list[str] | None:
        comp = writers.get(p)
        if comp is None or p in seen or depth > _MAX_DEPTH:
            return None
        seen.add(p)
        label = repr(comp.get("name")) + (" (a switch)" if comp.tag == "switch" else "")
        for inp, _ in _inputs(comp):
            if inp.startswith(sources):
                return [label, inp]
            rest = walk(inp, depth + 1)
            if rest is not None:
                return [label, *rest]
        for inp in _conditions(comp):  # (a state it switches on, after its signals)
            if inp.startswith(sources):
                return [f"{label[:-1] if label.endswith(')') else label} on {inp})", inp]
        return None

    return walk(prop, 0)


def _near_primary(name: str) -> bool:
    """A primary control's name, or one the deck loader takes for its typo."""
    return name in PRIMARY_CONTROLS or "did you mean" in suggest(name, list(PRIMARY_CONTROLS))


def _held(prop: str) -> tuple[str, float, str]:
    """A held control's name, factor (property = factor × control) and unit."""
    head, _, rest = prop.partition("/")
    rest = rest.lower()
    unit, factor = "", 1.0
    if rest.endswith("-deg"):
        rest, unit, factor = rest[:-4], "deg", 180.0 / math.pi
    elif rest.endswith("-rad"):
        rest, unit = rest[:-4], "rad"
    name = "".join(c if c.isalnum() else "_" for c in rest).strip("_")
    while "__" in name:
        name = name.replace("__", "_")
    if not name or name[0].isdigit() or _near_primary(name):
        name = f"{head}_{name}"
    return name, factor, unit


def _held_block(prop: str, unit: str, writers: dict[str, Element]) -> dict:
    lim = _limits(prop, writers)
    lo, hi = lim if lim is not None else ((0.0, 1.0) if not unit else (0.0, math.pi / 2))
    if lim is None and unit == "deg":
        hi = 90.0
    lo, hi = min(lo, 0.0), max(hi, 0.0)
    if not lo < hi:
        hi = lo + 1.0
    if not unit:
        return {"min": lo, "max": hi, "value": 0.0}
    return {"min": f"{lo!r} {unit}", "max": f"{hi!r} {unit}", "value": f"0.0 {unit}"}


@dataclass
class _Map:
    """The control map while it is built."""

    root: Element
    writers: dict[str, Element]
    aero: set[str]
    primary: dict[str, str]  # deck variable -> its rad property
    out: ControlResult = field(default_factory=ControlResult)

    def refuse(self, message: str) -> None:
        self.out.refusals.append(f"{aircraft_name(self.root)}: {message}")


def _primaries(aero: set[str], writers: dict[str, Element]) -> dict[str, str]:
    found = {}
    for var, props in PRIMARY.items():
        read = [p for p in props if p in aero] or [p for p in props if p in writers]
        if read:
            found[var] = read[0]
    return found


def _alias(m: _Map, prop: str) -> bool:
    """``prop`` as a static function of a primary surface; False if it is none."""
    by_rad = {p: v for v, p in m.primary.items()}
    for var, rad in m.primary.items():
        if prop == rad.replace("-rad", "-deg"):
            m.out.substitutions[prop] = (var, 180.0 / math.pi)  # FGFCS links rad and deg
            return True
    comp = m.writers.get(prop)
    ins = [] if comp is None else _inputs(comp)
    if len(ins) == 1 and ins[0][0] in by_rad:
        k = _linear_map(comp)
        if isinstance(k, float):
            m.out.substitutions[prop] = (by_rad[ins[0][0]], ins[0][1] * k)
            return True
        if isinstance(k, str):
            m.refuse(f"the aero reads {prop}, written from {ins[0][0]} by <{comp.tag}> "
                     f"{comp.get('name')!r}, which is not linear through 0: {k}")  # fmt: skip
            return True
    surfaces = ("elevator-pos", "aileron-pos", "rudder-pos")
    if comp is None and any(s in prop for s in surfaces):
        return False  # never written: 0 in JSBSim, a held control (warned of there)
    if any(s in prop for s in surfaces) and not prop.startswith("fcs/mag-"):
        source = ", ".join(p for p, _ in ins) or "nothing the FCS reads"
        m.refuse(
            f"the aero reads {prop}, which the FCS does not derive statically from a "
            f"surface position (written from {source}): the surfaces cannot be bypassed"
        )
        return True
    return False


def _magnitudes(m: _Map, props: Iterable[str]) -> None:
    for prop in props:
        base = "fcs/" + prop[len("fcs/mag-") :]
        sub = m.out.substitutions.get(base)
        if sub is None:
            var = next((v for v, p in m.primary.items() if p == base), None)
            if var is None:
                m.refuse(f"the aero reads {prop}, the magnitude of {base}, which is not a surface")
                continue
            sub = (var, 1.0)
        m.out.substitutions[prop] = (f"abs({sub[0]})", abs(sub[1]))


def _primary_controls(m: _Map) -> None:
    for var, rad in m.primary.items():
        if not any(v in (var, f"abs({var})") for v, _ in m.out.substitutions.values()):
            continue
        lim = _limits(rad, m.writers)
        if lim is None:
            lim = (-math.radians(30.0), math.radians(30.0))
            m.out.warnings.append(
                f"{aircraft_name(m.root)}: no static limits of {rad} in the FCS: "
                f"controls.{var} set to ±30 deg"
            )
        m.out.controls[var] = {"min": f"{lim[0]!r} rad", "max": f"{lim[1]!r} rad"}
        chain = _state_chain(rad, m.writers)
        if chain is not None:
            m.out.warnings.append(
                f"{aircraft_name(m.root)}: {var} ({rad}) is fed a state through the FCS: "
                f"{rad} ← {' ← '.join(chain)}; JSBSim's own modes include this feedback, "
                "the imported deck's (FCS bypassed) do not"
            )


def _held_controls(m: _Map, props: Iterable[str]) -> None:
    for prop in props:
        name, factor, unit = _held(prop)
        if name in m.out.controls:  # e.g. both fcs/x-pos-deg and fcs/x-pos-rad
            name = f"{name}_{unit or 'value'}"
        m.out.substitutions[prop] = (name, factor)
        m.out.controls[name] = block = _held_block(prop, unit, m.writers)
        if prop in _CORE_WRITTEN and prop not in m.writers:
            m.out.warnings.append(
                f"{aircraft_name(m.root)}: the aero reads {prop}, {_CORE_WRITTEN[prop]} in "
                f"JSBSim: held control {name} at 0, not the throttle (set -c {name}=…)"
            )
        elif prop not in m.writers:
            value = _UNWRITTEN.get(prop, 0.0)
            block["max"] = max(block["max"], value) if not unit else block["max"]
            block["value"] = value if not unit else block["value"]
            m.out.warnings.append(
                f"{aircraft_name(m.root)}: the aero reads {prop}, which no FCS or system "
                f"component writes ({value!r} in JSBSim): held control {name} at {value!r}"
            )
        chain = _state_chain(prop, m.writers, (*STATE_PREFIXES, "propulsion/"))
        if chain is not None:
            what = "the engines" if chain[-1].startswith("propulsion/") else "a state"
            m.out.warnings.append(
                f"{aircraft_name(m.root)}: {prop} (held control {name}) is fed {what} through "
                f"the FCS: {prop} ← {' ← '.join(chain)}; the deck holds it at its value"
            )


def control_map(
    root: Element,
    load_system: Callable[[str], Element],
    aero_properties: Iterable[str],
    *,
    engines: bool = False,
    throttle_max: float = 1.0,
) -> ControlResult:
    """The map from the JSBSim properties the aerodynamics read to the deck's controls.

    Parameters
    ----------
    root : Element
        The aircraft's ``<fdm_config>`` (includes spliced in).
    load_system : callable
        ``load_system(name)`` -> the Element of the system file ``name``.
    aero_properties : iterable of str
        Every property the aerodynamics read; only ``fcs/*``, ``gear/*`` and
        ``systems/*`` are mapped here.
    engines : bool
        The aircraft has engines: ``controls.throttle`` is declared, and
        ``fcs/throttle-pos-norm`` read by the aero is the throttle.
    throttle_max : float
        The throttle's upper limit (``EngineResult.throttle_max``).

    Returns
    -------
    ControlResult
        ``substitutions`` (property → (variable, factor), property = factor × variable),
        the ``controls:`` block, ``warnings`` and ``refusals`` (one line each).
    """
    aero = {p for p in aero_properties if p.split("/", 1)[0] in ("fcs", "gear", "systems")}
    writers = _writers(root, load_system)
    m = _Map(root, writers, aero, _primaries(aero, writers))
    if engines:
        m.out.controls["throttle"] = {"min": 0.0, "max": throttle_max}
    for var, rad in m.primary.items():
        if rad in aero:
            m.out.substitutions[rad] = (var, 1.0)
    rest = sorted(aero - set(m.out.substitutions))
    mags = [p for p in rest if p.startswith("fcs/mag-")]
    held = []
    for prop in rest:
        if prop in mags:
            continue
        if engines and prop in ("fcs/throttle-pos-norm", "fcs/throttle-pos-norm[0]"):
            m.out.substitutions[prop] = ("throttle", 1.0)
        elif not _alias(m, prop):
            held.append(prop)
    _held_controls(m, held)
    _magnitudes(m, mags)
    _primary_controls(m)
    return m.out
