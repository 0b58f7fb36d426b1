"""JSBSim ``<aerodynamics>`` as the deck's ``aero:`` block: coefficient terms.

Plain Python.  Each ``<axis>`` function is expanded into a sum of products (``<sum>`` and
``<difference>`` into several terms); from each product q̄·S (·b for ROLL and YAW, ·c̄ for
PITCH) is factored out, each exactly once, else the function is refused.  What remains
is a number (the ``<value>``s multiplied, and a factor such as 180/π where the aero
reads a property in degrees), variables with powers (``times``), at most one table
inline (a second becomes a function of its own) and ``abs`` of a variable.  The rate
factors pair with their rates: ``aero/bi2vel``·p is p̂, ``bi2vel``·r is r̂,
``aero/ci2vel``·q is q̂ and ``ci2vel``·α̇ is α̂̇ (the deck's ``rates: {length: c, factor:
2, speed: airspeed}``).  The top-level ``<function>``s the axes read become
``aero.functions``, in the XML's order.  Anything else is refused with one line naming
the element (:class:`Refused`).
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from collections import Counter
from collections.abc import Mapping
from dataclasses import dataclass, field

from symflight.io.jsbsim.tables import TableRefused, parse_table

__all__ = [
    "AXES",
    "AeroResult",
    "GROUND_EFFECT",
    "Refused",
    "aero_block",
    "properties_read",
]

#: JSBSim axis -> the deck's coefficient (forces in wind axes, moments in body axes)
AXES = {"DRAG": "CD", "SIDE": "CY", "LIFT": "CL", "ROLL": "Cl", "PITCH": "Cm", "YAW": "Cn"}
#: the body-axis force axes (``aero.axes: body``)
BODY_AXES = {"X": "CX", "Y": "CY", "Z": "CZ"}
#: what each axis function must be a multiple of, each exactly once
_SCALE = {
    **dict.fromkeys(("CD", "CY", "CL", "CX", "CZ"), ("qbar", "S")),
    "Cl": ("qbar", "S", "b"),
    "Cn": ("qbar", "S", "b"),
    "Cm": ("qbar", "S", "c"),
}
_SCALE_PROPERTIES = {
    "aero/qbar-psf": "qbar",
    "metrics/Sw-sqft": "S",
    "metrics/bw-ft": "b",
    "metrics/cbarw-ft": "c",
}
_RATE_FACTORS = {"aero/bi2vel": "bi2vel", "aero/ci2vel": "ci2vel"}
#: rate property -> (its factor, the deck variable)
_RATES = {
    "velocities/p-aero-rad_sec": ("bi2vel", "p_hat"),
    "velocities/p-rad_sec": ("bi2vel", "p_hat"),
    "velocities/r-aero-rad_sec": ("bi2vel", "r_hat"),
    "velocities/r-rad_sec": ("bi2vel", "r_hat"),
    "velocities/q-aero-rad_sec": ("ci2vel", "q_hat"),
    "velocities/q-rad_sec": ("ci2vel", "q_hat"),
    "aero/alphadot-rad_sec": ("ci2vel", "alphadot_hat"),
}
_DEG = 180.0 / math.pi
#: property -> (deck variable, its unit as a table breakpoint, property / variable)
_VARIABLES: dict[str, tuple[str, str | None, float]] = {
    "aero/alpha-rad": ("alpha", "rad", 1.0),
    "aero/alpha-deg": ("alpha", "deg", _DEG),
    "aero/beta-rad": ("beta", "rad", 1.0),
    "aero/beta-deg": ("beta", "deg", _DEG),
    "aero/mag-beta-rad": ("abs(beta)", "rad", 1.0),
    "aero/mag-beta-deg": ("abs(beta)", "deg", _DEG),
    "velocities/mach": ("Mach", None, 1.0),
    "position/h-sl-ft": ("H", "ft", 1.0 / 0.3048),
}
#: ground-effect heights: property -> the held control (``kind: number``: a plain ratio)
GROUND_EFFECT = {"aero/h_b-mac-ft": "h_b_mac", "aero/h_b-cg-ft": "h_b_cg"}
_CL_SQUARED = "aero/cl-squared"
#: the properties the control map (fcs.py) resolves
CONTROL_PREFIXES = ("fcs/", "gear/", "systems/")
_LEAVES = {"property": "property", "p": "property", "value": "value", "v": "value"}
_TABLES = {"table", "t"}
_SKIP = {"description", "documentation"}
#: most products one function may expand into
MAX_TERMS = 256


class Refused(ValueError):
    """What the importer cannot take: the ``element`` and why (one line)."""

    def __init__(self, element: ET.Element | None, message: str) -> None:
        super().__init__(message)
        self.element = element
        self.message = message


@dataclass
class AeroResult:
    """The ``aero:`` block and what went into it.

    ``deck`` the block (``axes``, ``rates``, ``functions``, the coefficients' ``terms``);
    ``comments`` deck path (tuple) -> the source element it came from; ``held`` the held
    controls it needs beyond the control map's (ground-effect heights: name -> block);
    ``notes`` what was left out; ``counts`` coefficient -> number of terms.
    """

    deck: dict
    comments: dict[tuple, str] = field(default_factory=dict)
    held: dict[str, dict] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    counts: dict[str, int] = field(default_factory=dict)


@dataclass
class _Monomial:
    value: float
    leaves: list[ET.Element]


def _body(function: ET.Element) -> ET.Element:
    ops = [child for child in function if child.tag not in _SKIP]
    if len(ops) != 1:
        raise Refused(function, f"expected one operation in the function, found {len(ops)}")
    return ops[0]


def _number(element: ET.Element) -> float:
    try:
        return float((element.text or "").strip())
    except ValueError:
        raise Refused(
            element, f"expected a number, found {(element.text or '').strip()[:40]!r}"
        ) from None


def expand(element: ET.Element) -> list[_Monomial]:
    """``element`` as a sum of products of leaves (properties, tables, ``abs``)."""
    tag = element.tag
    if _LEAVES.get(tag) == "value":
        return [_Monomial(_number(element), [])]
    if _LEAVES.get(tag) == "property" or tag in _TABLES or tag == "abs":
        return [_Monomial(1.0, [element])]
    children = [child for child in element if child.tag not in _SKIP]
    if tag == "product":
        out = [_Monomial(1.0, [])]
        for child in children:
            out = [
                _Monomial(a.value * b.value, a.leaves + b.leaves)
                for a in out
                for b in expand(child)
            ]
            _bound(element, out)
        return out
    if tag in ("sum", "difference") and children:
        out = list(expand(children[0]))
        sign = -1.0 if tag == "difference" else 1.0
        for child in children[1:]:
            out += [_Monomial(sign * m.value, m.leaves) for m in expand(child)]
            _bound(element, out)
        return out
    raise Refused(
        element,
        f"expected product, sum, difference, value, property, table or abs, found <{tag}>",
    )


def _bound(element: ET.Element, out: list) -> None:
    if len(out) > MAX_TERMS:
        raise Refused(element, f"expected at most {MAX_TERMS} terms after expansion, found more")


def _property_name(element: ET.Element) -> tuple[str, float]:
    text = (element.text or "").strip()
    if text.startswith("-"):
        return text[1:].strip(), -1.0
    return text, 1.0


def properties_read(aerodynamics: ET.Element) -> list[str]:
    """Every property the ``<aerodynamics>`` element reads (in order, once each)."""
    found: dict[str, None] = {}
    for element in aerodynamics.iter():
        if _LEAVES.get(element.tag) == "property" or element.tag == "independentVar":
            found.setdefault(_property_name(element)[0], None)
    return list(found)


def identifier(name: str) -> str:
    """The last part of a JSBSim function name as an identifier (``aero/coefficient/CL0``
    -> ``CL0``)."""
    last = name.strip().rsplit("/", 1)[-1]
    word = re.sub(r"\W", "_", last).strip("_") or "term"
    return word if word[0].isalpha() else "t_" + word


def _unique(name: str, taken: Mapping[str, object]) -> str:
    if name not in taken:
        return name
    k = 2
    while f"{name}_{k}" in taken:
        k += 1
    return f"{name}_{k}"


@dataclass
class _Context:
    """What the terms of one aircraft are read against."""

    aircraft: str
    functions: dict[str, str]  # property -> deck function name
    substitutions: Mapping[str, tuple[str, float]]
    kinds: Mapping[str, str]  # deck variable -> angle | fraction | dimensionless
    held: dict[str, dict] = field(default_factory=dict)
    ground: dict[str, float] = field(default_factory=dict)  # held name -> largest breakpoint
    extra: dict[str, dict] = field(default_factory=dict)  # extra functions (second tables)
    metrics: Mapping[str, float] = field(default_factory=dict)  # S ft², b, c ft
    notes: list[str] = field(default_factory=list)

    def function_names(self) -> dict[str, str]:
        """Deck function name -> its JSBSim property."""
        return {v: k for k, v in self.functions.items()}


def _variable(ctx: _Context, element: ET.Element, name: str) -> tuple[str, float]:
    """(deck variable, property / variable) of the property ``name`` read as a factor."""
    if name in _VARIABLES:
        var, _, factor = _VARIABLES[name]
        return var, factor
    if name == _CL_SQUARED:
        return "CL_squared", 1.0
    if name in GROUND_EFFECT:
        ctx.ground.setdefault(GROUND_EFFECT[name], 0.0)
        return GROUND_EFFECT[name], 1.0
    if name in ctx.functions:
        return ctx.functions[name], 1.0
    if name in ctx.substitutions:
        var, factor = ctx.substitutions[name]
        return var, float(factor)
    raise Refused(element, f"expected a property the import knows, found {name!r}")


def _breakpoint(ctx: _Context, element: ET.Element) -> tuple[str, str | None, float]:
    name, sign = _property_name(element)
    if sign < 0:
        raise Refused(element, f"expected a table variable, found a negated one ({name!r})")
    if name in _VARIABLES:
        var, unit, _ = _VARIABLES[name]
        return var, unit, 1.0  # (the unit says it all)
    var, factor = _variable(ctx, element, name)
    if var == "CL_squared":
        raise Refused(element, "expected a table variable, found aero/cl-squared")
    kind = ctx.kinds.get(var.removeprefix("abs(").removesuffix(")"), "dimensionless")
    if kind == "angle":
        if factor == _DEG:
            return var, "deg", 1.0
        return var, "rad", factor
    return var, None, factor


def _table(ctx: _Context, element: ET.Element) -> dict:
    try:
        table = parse_table(element, lambda var: _breakpoint(ctx, var))
    except TableRefused as exc:
        raise Refused(exc.element, exc.message) from None
    for name in ctx.ground:
        if name in table["breakpoints"]:
            ctx.ground[name] = max(ctx.ground[name], table["breakpoints"][name][-1])
    return table


@dataclass
class _Term:
    value: float = 1.0
    times: Counter = field(default_factory=Counter)
    tables: list[dict] = field(default_factory=list)
    scale: Counter = field(default_factory=Counter)
    rates: Counter = field(default_factory=Counter)  # bi2vel, ci2vel and the rates


def _leaf(ctx: _Context, term: _Term, leaf: ET.Element) -> None:
    if leaf.tag in _TABLES:
        term.tables.append(_table(ctx, leaf))
        return
    if leaf.tag == "abs":
        inner = [c for c in leaf if c.tag not in _SKIP]
        if len(inner) != 1 or _LEAVES.get(inner[0].tag) != "property":
            raise Refused(leaf, "expected abs of one property")
        name = _property_name(inner[0])[0]
        var, factor = _variable(ctx, inner[0], name)
        if var.startswith("abs(") or var == "CL_squared" or var in ctx.extra:
            raise Refused(leaf, f"expected abs of a variable, found abs of {name!r}")
        term.value *= abs(factor)
        term.times[f"abs({var})"] += 1
        return
    name, sign = _property_name(leaf)
    term.value *= sign
    if name in _SCALE_PROPERTIES:
        term.scale[_SCALE_PROPERTIES[name]] += 1
    elif name in _RATE_FACTORS:
        term.rates[_RATE_FACTORS[name]] += 1
    elif name in _RATES:
        factor, var = _RATES[name]
        term.rates[factor + ":" + var] += 1
    else:
        var, factor = _variable(ctx, leaf, name)
        term.value *= factor
        term.times[var] += 1


def _pair_rates(element: ET.Element, term: _Term) -> None:
    """bi2vel·p -> p̂ and so on: each rate with its factor, each factor with a rate."""
    for factor in ("bi2vel", "ci2vel"):
        rates = {k: n for k, n in term.rates.items() if k.startswith(factor + ":")}
        if sum(rates.values()) != term.rates[factor]:
            raise Refused(
                element,
                f"expected each rate with its factor aero/{factor} (p̂ = p·b/(2V), q̂ = q·c̄/(2V)),"
                f" found {term.rates[factor]} aero/{factor} and {sum(rates.values())} rates",
            )
        for key, n in rates.items():
            term.times[key.split(":", 1)[1]] += n


def _check_scale(
    ctx: _Context, element: ET.Element, coefficient: str, term: _Term, name: str
) -> None:
    """q̄ exactly once; S, b, c̄ at most once each.  A missing S or reference length
    divides the value by it, the other length of a moment multiplies it by their ratio
    (a note says so); anything else is refused."""
    wanted = _SCALE[coefficient]
    names = {"qbar": "aero/qbar-psf", "S": "metrics/Sw-sqft", "b": "metrics/bw-ft",
             "c": "metrics/cbarw-ft"}  # fmt: skip
    lengths = term.scale["b"] + term.scale["c"]
    if (
        term.scale["qbar"] != 1
        or term.scale["S"] > 1
        or lengths > 1
        or (lengths and len(wanted) == 2)
    ):
        want = "·".join(names[k] for k in wanted)
        found = "·".join(
            f"{names[k]}^{n}" if n > 1 else names[k] for k, n in term.scale.items() if n
        )
        raise Refused(
            element, f"expected a product with {want} exactly once each, found {found or 'none'}"
        )
    missing = [k for k in wanted if not term.scale[k]]
    for key in missing:
        if key in ("b", "c") and lengths:
            other = "c" if key == "b" else "b"
            term.value *= ctx.metrics[other] / ctx.metrics[key]
            ctx.notes.append(
                f"{name}: reads {names[other]} for {names[key]}: its value x {other}/{key}"
            )
        else:
            term.value /= ctx.metrics[key]
            ctx.notes.append(f"{name}: lacks {names[key]}: its value / {key}")


def _term_block(ctx: _Context, name: str, term: _Term) -> dict:
    """The deck term; a second table becomes an extra function ``<name>_table<k>``."""
    times = dict(term.times)
    for k, table in enumerate(term.tables[1:], start=2):
        fname = _unique(f"{name}_table{k}", {**ctx.function_names(), **ctx.extra})
        ctx.extra[fname] = {"terms": {"table": {"table": table}}}
        times[fname] = 1
    out: dict = {}
    if term.tables:
        table = dict(term.tables[0])
        if term.value != 1.0:
            table["scale"] = term.value
        out["table"] = table
    else:
        out["value"] = term.value
    if times:
        out["times"] = times
    return out


def _function_terms(
    ctx: _Context, function: ET.Element, coefficient: str | None, base: str, taken: dict
) -> dict[str, dict]:
    """The terms of one function (``coefficient`` None: a top-level function, unscaled)."""
    monomials = expand(_body(function))
    out: dict[str, dict] = {}
    for k, monomial in enumerate(monomials, start=1):
        term = _Term(value=monomial.value)
        for leaf in monomial.leaves:
            _leaf(ctx, term, leaf)
        _pair_rates(function, term)
        if coefficient is not None:
            _check_scale(ctx, function, coefficient, term, function.get("name") or base)
        elif term.scale:
            raise Refused(function, "expected a dimensionless function, found q̄, S, b or c̄ in it")
        name = _unique(base if len(monomials) == 1 else f"{base}_{k}", {**taken, **out})
        out[name] = _term_block(ctx, name, term)
    return out


def _top_functions(
    ctx: _Context, aerodynamics: ET.Element, used: set[str], comments: dict
) -> dict[str, dict]:
    """``aero.functions``: the top-level functions the axes read (directly or through
    another function), in the XML's order."""
    declared = {f.get("name", "").strip(): f for f in aerodynamics.findall("function")}
    for name in declared:
        ctx.functions[name] = _unique(identifier(name), ctx.function_names())
    needed = _needed(declared, used)
    out: dict[str, dict] = {}
    for name, function in declared.items():
        if name not in needed:
            ctx.functions.pop(name)
            continue
        deck_name = ctx.functions[name]
        early = {n for n in _reads(function) if n in declared and ctx.functions.get(n) not in out}
        if early:
            raise Refused(
                function,
                f"expected functions declared before use, found {sorted(early)[0]!r} after it",
            )
        out[deck_name] = {"terms": _function_terms(ctx, function, None, "table", {})}
        comments[("aero", "functions", deck_name)] = f'<function name="{name}">'
    return out


def _reads(element: ET.Element) -> set[str]:
    return {
        _property_name(e)[0]
        for e in element.iter()
        if _LEAVES.get(e.tag) == "property" or e.tag == "independentVar"
    }


def _needed(declared: Mapping[str, ET.Element], used: set[str]) -> set[str]:
    needed: set[str] = set()
    todo = [n for n in used if n in declared]
    while todo:
        name = todo.pop()
        if name not in needed:
            needed.add(name)
            todo += [n for n in _reads(declared[name]) if n in declared]
    return needed


def _axis_names(aerodynamics: ET.Element) -> tuple[str, dict[str, str]]:
    axes = [a for a in aerodynamics.findall("axis")]
    names = {a.get("name", "").strip().upper() for a in axes}
    for axis in axes:
        frame = (axis.get("frame") or "BODY").strip().upper()
        if frame != "BODY":
            raise Refused(axis, f"expected an axis in the default frame, found frame {frame!r}")
    if names & {"AXIAL", "NORMAL"}:
        raise Refused(aerodynamics, "expected DRAG/SIDE/LIFT or X/Y/Z axes, found AXIAL/NORMAL")
    if names & {"X", "Z"} or ("Y" in names):
        return "body", {**BODY_AXES, **{k: AXES[k] for k in ("ROLL", "PITCH", "YAW")}}
    return "wind", AXES


def _refuse_extras(aerodynamics: ET.Element) -> None:
    for tag in ("hysteresis_limits", "aero_ref_pt_shift_x"):
        element = aerodynamics.find(tag)
        if element is not None:
            raise Refused(element, f"expected no <{tag}> (the import has no such model)")
    for axis in aerodynamics.findall("axis"):
        for function in axis.findall("function"):
            if (function.get("apply_at_cg") or "").strip() == "true":
                raise Refused(function, "expected forces at the reference point, found apply_at_cg")
    known = {"axis", "function", "alphalimits", "hysteresis_limits", "aero_ref_pt_shift_x", *_SKIP}
    for child in aerodynamics:
        if child.tag not in known:
            what = f"<{child.tag}>"
            if child.tag == "property":
                what = f"the declared property {(child.text or '').strip()!r} (not imported)"
            raise Refused(child, f"expected axis or function, found {what}")


def aero_block(
    aerodynamics: ET.Element,
    aircraft: str,
    substitutions: Mapping[str, tuple[str, float]],
    kinds: Mapping[str, str],
    metrics: Mapping[str, float],
) -> AeroResult:
    """The deck's ``aero:`` block of the ``<aerodynamics>`` element.

    Parameters
    ----------
    aerodynamics : Element
        ``<aerodynamics>`` with its includes spliced in.
    aircraft : str
        The aircraft's name (for the notes).
    substitutions : mapping
        The control map's ``fcs/*``, ``gear/*``, ``systems/*`` property -> (deck variable,
        factor): property = factor × variable.
    kinds : mapping
        Deck variable -> ``angle``, ``fraction`` or ``dimensionless`` (for a table's
        breakpoint unit).
    metrics : mapping
        ``S`` (ft²), ``b`` and ``c`` (ft), as JSBSim's ``metrics/*`` properties read them.

    Raises
    ------
    Refused
        The first element the import cannot take.
    """
    _refuse_extras(aerodynamics)
    axes, names = _axis_names(aerodynamics)
    ctx = _Context(aircraft, {}, substitutions, kinds, metrics=metrics)
    comments: dict[tuple, str] = {}
    used = set().union(*(_reads(a) for a in aerodynamics.findall("axis")))
    functions = _top_functions(ctx, aerodynamics, used, comments)
    deck: dict = {"axes": axes, "rates": {"length": "c", "factor": 2, "speed": "airspeed"}}
    comments[("aero", "rates")] = "aero/bi2vel = b/(2V), aero/ci2vel = c̄/(2V)"
    coefficients = _coefficients(ctx, aerodynamics, names, comments)
    functions.update(ctx.extra)
    if functions:
        deck["functions"] = functions
    for coefficient, terms in coefficients.items():
        deck[coefficient] = {"terms": terms}
    for label, coefficient in names.items():
        if coefficient not in coefficients:  # (JSBSim: an axis not given is zero)
            deck[coefficient] = {"terms": {"none": {"value": 0.0}}}
            comments[("aero", coefficient)] = f'no <axis name="{label}">: zero'
            ctx.notes.append(f'no <axis name="{label}">: {coefficient} = 0')
    notes = _notes(aerodynamics, ctx)
    return AeroResult(
        deck, comments, _ground_controls(ctx), notes, {c: len(t) for c, t in coefficients.items()}
    )


def _coefficients(
    ctx: _Context, aerodynamics: ET.Element, names: Mapping[str, str], comments: dict
) -> dict[str, dict]:
    """Coefficient -> its terms, from every ``<axis>`` (each function's terms named after
    it)."""
    coefficients: dict[str, dict] = {}
    for axis in aerodynamics.findall("axis"):
        label = axis.get("name", "").strip().upper()
        if label not in names:
            raise Refused(axis, f"expected an axis of {', '.join(names)}, found {label!r}")
        coefficient = names[label]
        terms = coefficients.setdefault(coefficient, {})
        comments[("aero", coefficient)] = f'<axis name="{label}">'
        for k, function in enumerate(axis.findall("function"), start=1):
            fname = function.get("name") or f"{coefficient}_{k}"
            new = _function_terms(ctx, function, coefficient, identifier(fname), terms)
            for term in new:
                comments[("aero", coefficient, "terms", term)] = fname.strip()
            terms.update(new)
    return coefficients


def _ground_controls(ctx: _Context) -> dict[str, dict]:
    """Each ground-effect height as a held control, out of ground effect: above every
    table's last breakpoint."""
    out = {}
    for name, last in ctx.ground.items():
        value = 10.0 if last < 5.0 else float(math.ceil(2.0 * last))
        out[name] = {"min": 0, "max": max(100.0, 10.0 * value), "value": value, "kind": "number"}
    return out


def _notes(aerodynamics: ET.Element, ctx: _Context) -> list[str]:
    notes = list(ctx.notes)
    limits = aerodynamics.find("alphalimits")
    if limits is not None:
        notes.append("<alphalimits> left out (JSBSim's stall hysteresis bounds; no such model)")
    unused = [
        f.get("name", "")
        for f in aerodynamics.findall("function")
        if f.get("name", "").strip() not in ctx.functions
    ]
    if unused:
        notes.append(
            f"{len(unused)} top-level function(s) no axis reads left out: {', '.join(unused)}"
        )
    for name in ctx.ground:
        notes.append(f"ground effect: {name} held out of ground effect (set it with -c {name}=…)")
    return notes
