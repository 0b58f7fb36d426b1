"""The ``mass:`` block of an imported JSBSim aircraft: mass, CG and inertia as JSBSim totals them.

JSBSim's ``FGMassBalance`` adds, about the total CG: the empty aircraft's inertia
(``<mass_balance>``'s ``ixx`` … ``iyz``, read with ``negated_crossproduct_inertia``: any
value but ``"false"`` negates the products) moved from the empty CG by the parallel-axis
theorem, each ``<pointmass>`` (a point at its location, plus its ``<form>``'s own inertia
-- tube, cylinder, sphere, ball -- or its own ``ixx`` … elements), and each fuel
``<tank>`` of ``<propulsion>`` at its default ``<contents>`` (a point at the contents'
location between ``drain_location`` and ``location``, plus a liquid's "shrinking
snowball" 0.4·m·r²·``inertia_factor`` when it gives a ``radius``).  The weights are in
lb (mass = weight / 32.174049, JSBSim's slugtolb), locations in inches in the structural
frame (x aft, y right, z up), inertias in slug·ft² in body axes.

``inertia/ixz-slugs_ft2`` is the matrix element J(1,3) itself; symflight's
J = [[Ixx, 0, −Ixz], …], so the deck's Ixz is **minus** it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from xml.etree.ElementTree import Element

from symflight.io.jsbsim.xmlunits import INCH_TO_FT, SLUG_TO_LB, number, refuse, triplet

__all__ = ["MassResult", "mass_properties", "TINY_PRODUCT"]

#: an Ixy or Iyz of the total inertia at most this fraction of its largest moment is
#: dropped with a note (symflight's six_dof has the xz product only); a larger one refused
TINY_PRODUCT = 1e-6

Vector = tuple[float, float, float]
Matrix = list[list[float]]


@dataclass(frozen=True)
class MassResult:
    """The imported mass properties.

    Attributes
    ----------
    deck : dict
        The deck's ``mass:`` block: ``m`` (slug), ``Ixx``, ``Iyy``, ``Izz``, ``Ixz``
        (slug ft^2), strings with units, the numbers exact (``repr``).
    cg : tuple of float
        The total CG (x, y, z) in the structural frame, inches.
    notes : list of str
        What was read, what was dropped, and an inertia no rigid body can have (JSBSim's
        787-8, MD11, global5000, A4 and f22 violate a triangle inequality).
    inertia : list of list of float
        JSBSim's total inertia matrix J (slug·ft², body axes; J[0][2] is
        ``inertia/ixz-slugs_ft2``).
    """

    deck: dict[str, str]
    cg: Vector
    notes: list[str] = field(default_factory=list)
    inertia: Matrix = field(default_factory=list)


def _inertia_matrix(root: Element, el: Element, where: str) -> Matrix:
    """``ReadInertiaMatrix``: the six elements, products negated unless the attribute is false."""
    i = {k: number(root, el, k, "SLUG*FT2", where) or 0.0 for k in
         ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")}  # fmt: skip
    xy, xz, yz = i["ixy"], i["ixz"], i["iyz"]
    if el.get("negated_crossproduct_inertia") != "false":
        xy, yz = -xy, -yz
    else:
        xz = -xz
    return [[i["ixx"], xy, xz], [xy, i["iyy"], yz], [xz, yz, i["izz"]]]


def _point_inertia(mass_slug: float, r: Vector, cg: Vector) -> Matrix:
    """``GetPointmassInertia``: a point mass at ``r`` (structural, in) about ``cg``."""
    v = (INCH_TO_FT * (cg[0] - r[0]), INCH_TO_FT * (r[1] - cg[1]), INCH_TO_FT * (cg[2] - r[2]))
    sv = (mass_slug * v[0], mass_slug * v[1], mass_slug * v[2])
    xx, yy, zz = sv[0] * v[0], sv[1] * v[1], sv[2] * v[2]
    xy, xz, yz = -sv[0] * v[1], -sv[0] * v[2], -sv[1] * v[2]
    return [[yy + zz, xy, xz], [xy, xx + zz, yz], [xz, yz, xx + yy]]


def _add(a: Matrix, b: Matrix) -> None:
    for i in range(3):
        for j in range(3):
            a[i][j] += b[i][j]


@dataclass
class _Body:
    """One weight of the total: a point (lb, structural in) and its own inertia (slug·ft²)."""

    weight: float
    location: Vector
    own: Matrix


def _shape_inertia(root: Element, form: Element, weight: float, where: str) -> Matrix:
    """``PointMass::CalculateShapeInertia`` (radius and length in ft)."""
    shape = form.get("shape", "")
    radius = number(root, form, "radius", "FT", where) or 0.0
    length = number(root, form, "length", "FT", where) or 0.0
    r2 = radius * radius
    if shape == "tube":
        d = [(weight / SLUG_TO_LB) * r2, (weight / (SLUG_TO_LB * 12)) * (6 * r2 + length * length)]
    elif shape == "cylinder":
        d = [(weight / (SLUG_TO_LB * 2)) * r2]
        d.append((weight / (SLUG_TO_LB * 12)) * (3 * r2 + length * length))
    elif shape in ("sphere", "ball"):
        k = 3 if shape == "sphere" else 5
        d = [(weight / (SLUG_TO_LB * k)) * radius * radius * 2] * 2
    else:
        d = [0.0, 0.0]  # JSBSim ignores an unknown shape
    return [[d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[1]]]


def _point_masses(root: Element, mb: Element) -> list[_Body]:
    out = []
    for n, pm in enumerate(mb.findall("pointmass")):
        where = f"mass_balance/pointmass[{n + 1}]"
        loc = pm.find("location")
        if loc is None:
            raise refuse(root, where, "a pointmass needs a <location>, found none")
        weight = number(root, pm, "weight", "LBS", where) or 0.0
        form = pm.find("form")
        own = (
            _shape_inertia(root, form, weight, f"{where}/form")
            if form is not None
            else _inertia_matrix(root, pm, where)
        )
        out.append(_Body(weight, triplet(root, loc, "IN", f"{where}/location"), own))
    return out


def _tank(root: Element, tank: Element, where: str) -> _Body:
    """A tank at its default contents (``FGTank``: location, contents, snowball inertia)."""
    if tank.find("grain_config") is not None:
        raise refuse(root, f"{where}/grain_config", "solid-propellant tanks are not imported")
    loc = tank.find("location")
    if loc is None:
        raise refuse(root, where, "a tank needs a <location>, found none")
    full = triplet(root, loc, "IN", f"{where}/location")
    drain_el = tank.find("drain_location")
    drain = full if drain_el is None else triplet(root, drain_el, "IN", f"{where}/drain_location")
    capacity = number(root, tank, "capacity", "LBS", where)
    contents = number(root, tank, "contents", "LBS", where) or 0.0
    if capacity is None or capacity == 0.0:
        capacity, contents = 0.00001, 0.0  # as FGTank resets a missing/zero capacity
    if contents > capacity:
        raise refuse(
            root, f"{where}/contents", f"contents {contents} lb exceed capacity {capacity} lb"
        )
    frac = contents / capacity
    at = (
        drain[0] + frac * (full[0] - drain[0]),
        drain[1] + frac * (full[1] - drain[1]),
        drain[2] + frac * (full[2] - drain[2]),
    )
    radius = number(root, tank, "radius", "IN", where) or 0.0
    factor = number(root, tank, "inertia_factor", "", where)  # a plain number
    own = 0.0
    if radius > 0.0:
        f = 1.0 if factor is None else factor
        own = (contents / SLUG_TO_LB) * f * 0.4 * radius * radius / 144.0
    return _Body(contents, at, [[own, 0.0, 0.0], [0.0, own, 0.0], [0.0, 0.0, own]])


def _tanks(root: Element) -> list[_Body]:
    return [
        _tank(root, t, f"propulsion/tank[{n + 1}]")
        for n, t in enumerate(root.findall("propulsion/tank"))
    ]


def _empty(root: Element, mb: Element) -> tuple[float, Vector]:
    weight = number(root, mb, "emptywt", "LBS", "mass_balance") or 0.0
    cg: Vector = (0.0, 0.0, 0.0)
    for loc in mb.findall("location"):
        if loc.get("name") == "CG":
            cg = triplet(root, loc, "IN", "mass_balance/location")
    return weight, cg


def _totals(root: Element, mb: Element) -> tuple[float, Vector, Matrix]:
    """Weight (lb), CG (in) and J (slug·ft²) as ``FGMassBalance::Run`` adds them."""
    empty_w, empty_cg = _empty(root, mb)
    points, tanks = _point_masses(root, mb), _tanks(root)
    tank_w = sum(t.weight for t in tanks)  # GetTanksWeight, then the point masses
    weight = empty_w + tank_w + sum(p.weight for p in points)
    moment = [empty_w * c for c in empty_cg]
    pm_moment, tank_moment = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    for p in points:
        for i in range(3):
            pm_moment[i] += p.weight * p.location[i]
    for t in tanks:
        for i in range(3):
            tank_moment[i] += t.location[i] * t.weight
    cg = tuple((moment[i] + pm_moment[i] + tank_moment[i]) / weight for i in range(3))
    lbtoslug = 1.0 / SLUG_TO_LB
    j = _inertia_matrix(root, mb, "mass_balance")
    _add(j, _point_inertia(lbtoslug * empty_w, empty_cg, cg))
    for group in (points, tanks):
        part = [[0.0] * 3 for _ in range(3)]
        for b in group:
            _add(part, _point_inertia(lbtoslug * b.weight, b.location, cg))
            _add(part, b.own)
        _add(j, part)
    return weight, (cg[0], cg[1], cg[2]), j


def _products(root: Element, j: Matrix) -> list[str]:
    """The notes on Ixy and Iyz: dropped when tiny, refused when not."""
    notes = []
    scale = max(j[0][0], j[1][1], j[2][2])
    for name, value in (("Ixy", -j[0][1]), ("Iyz", -j[1][2])):
        if value == 0.0:
            continue
        if abs(value) > TINY_PRODUCT * scale:
            raise refuse(
                root,
                "mass_balance",
                f"the total {name} is {value!r} slug ft^2 ({abs(value) / scale:.3g} of the "
                f"largest moment); symflight's six_dof has the xz product only",
            )
        notes.append(f"mass: the total {name} of {value!r} slug ft^2 is dropped (tiny)")
    return notes


def _unphysical(j: Matrix) -> list[str]:
    """Notes on the inertia conditions no rigid body can violate (symflight's deck loader
    refuses them: io/plausibility.py's RELATIONS), which some JSBSim data do."""
    d = {"Ixx": j[0][0], "Iyy": j[1][1], "Izz": j[2][2]}
    notes = []
    for big, a, b in (("Izz", "Ixx", "Iyy"), ("Iyy", "Ixx", "Izz"), ("Ixx", "Iyy", "Izz")):
        if d[big] > d[a] + d[b]:
            notes.append(
                f"mass: JSBSim's inertia violates {big} <= {a} + {b} ({d[big]!r} > "
                f"{d[a] + d[b]!r} slug ft^2), which no rigid body can: kept as JSBSim has "
                "it (mass.nonphysical: true)"
            )
    if j[0][2] ** 2 > d["Ixx"] * d["Izz"]:
        notes.append("mass: JSBSim's inertia violates Ixz^2 <= Ixx Izz, which no rigid body can")
    return notes


def mass_properties(root: Element) -> MassResult:
    """The ``mass:`` block of the aircraft ``root`` (``<fdm_config>``, includes spliced in).

    Parameters
    ----------
    root : xml.etree.ElementTree.Element
        The aircraft's ``<fdm_config>``.

    Returns
    -------
    MassResult
        The deck block, the total CG (structural inches) and notes; the values equal
        JSBSim's ``inertia/mass-slugs``, ``inertia/cg-*-in``, ``inertia/i**-slugs_ft2``
        after ``run_ic`` (deck ``Ixz`` = −``inertia/ixz-slugs_ft2``).

    Raises
    ------
    DeckError
        Without ``<mass_balance>``, with an unreadable number or unit, a solid-propellant
        tank, or an Ixy/Iyz too large to drop.
    """
    mb = root.find("mass_balance")
    if mb is None:
        raise refuse(root, "mass_balance", "expected a <mass_balance> element, found none")
    weight, cg, j = _totals(root, mb)
    if not weight > 0.0:
        raise refuse(root, "mass_balance", f"expected a positive total weight, found {weight!r} lb")
    notes = _products(root, j) + _unphysical(j)
    n_points, n_tanks = len(mb.findall("pointmass")), len(root.findall("propulsion/tank"))
    notes.insert(
        0,
        f"mass: empty weight + {n_points} point masses + {n_tanks} "
        f"tank{'' if n_tanks == 1 else 's'} at their default contents = {weight!r} lb, "
        f"CG ({cg[0]!r}, {cg[1]!r}, {cg[2]!r}) in",
    )
    deck = {
        "m": f"{(1.0 / SLUG_TO_LB) * weight!r} slug",
        "Ixx": f"{j[0][0]!r} slug ft^2",
        "Iyy": f"{j[1][1]!r} slug ft^2",
        "Izz": f"{j[2][2]!r} slug ft^2",
        "Ixz": f"{-j[0][2] + 0.0!r} slug ft^2",
    }
    if any("mass.nonphysical" in n for n in notes):
        deck["nonphysical"] = True
    return MassResult(deck=deck, cg=cg, notes=notes, inertia=j)
