"""Small fakes of the importer's parts (mass, engines, control map) for tests/test_import_jsbsim.py:
the real ones are io/jsbsim/{mass,engines,fcs}.py."""

import re
from dataclasses import dataclass, field

PRIMARY = {
    "fcs/elevator-pos-rad": "elevator",
    "fcs/left-aileron-pos-rad": "aileron",
    "fcs/aileron-pos-rad": "aileron",
    "fcs/rudder-pos-rad": "rudder",
}


@dataclass
class R:
    deck: object = None
    cg: tuple = (0.0, 0.0, 0.0)
    notes: list = field(default_factory=list)
    refusals: list = field(default_factory=list)
    substitutions: dict = field(default_factory=dict)
    controls: dict = field(default_factory=dict)
    warnings: list = field(default_factory=list)
    throttle_max: object = 1


def mass(root):
    cg = root.find("mass_balance/location")
    xyz = tuple(float(cg.find(a).text) for a in "xyz") if cg is not None else (0.0, 0.0, 0.0)
    return R(
        deck={
            "m": "100.0 slug",
            "Ixx": "1.0 slug ft^2",
            "Iyy": "1.0 slug ft^2",
            "Izz": "1.5 slug ft^2",
            "Ixz": "0.0 slug ft^2",
        },
        cg=xyz,
    )


def engines(root, load_engine, cg):
    prop = root.find("propulsion")
    refusals = []
    if prop is not None:
        for e in prop.findall("engine"):
            doc = load_engine(e.get("file"))
            if doc.tag != "turbine_engine":
                refusals.append(
                    f"<engine file={e.get('file')!r}>: expected a turbine, found <{doc.tag}>"
                )
            for t in e.findall("thruster"):
                if load_engine(t.get("file")).tag != "direct":
                    refusals.append(
                        f"<thruster file={t.get('file')!r}>: expected direct, found <{load_engine(t.get('file')).tag}>"
                    )
    if prop is None or not prop.findall("engine"):
        return R(deck=None, refusals=refusals)
    return R(deck={"steady_turbine": {"milthrust": "1000.0 lbf", "count": 1}}, refusals=refusals)


def controls(root, load_system, props):
    subs, ctl = {}, {}
    for p in props:
        base = p.split("/")[-1]
        mag = base.startswith("mag-")
        base = base[4:] if mag else base
        full = p.split("/")[0] + "/" + base
        if full in PRIMARY:
            var = PRIMARY[full]
            ctl.setdefault(var, {"min": "-0.3 rad", "max": "0.3 rad"})
        else:
            var = re.sub(
                r"\W",
                "_",
                base.replace("-pos", "")
                .replace("-norm", "")
                .replace("-deg", "")
                .replace("-rad", ""),
            )
            ctl.setdefault(var, {"min": 0, "max": 1, "value": 0})
        subs[p] = (f"abs({var})" if mag else var, 1.0)
    return R(substitutions=subs, controls=ctl)
