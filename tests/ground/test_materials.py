"""Steel constants: one source, and the derived moduli follow the elasticity relations."""

import pathlib
import re

import pytest

from tramwear_cli import materials as m

PACKAGE = pathlib.Path(__file__).resolve().parents[2] / "tramwear_cli"


def test_derived_moduli_of_isotropic_steel():
    # G = E / (2 (1 + ν)) for an isotropic solid; 80.8 GPa is the handbook shear modulus of steel.
    assert m.STEEL_SHEAR_MODULUS_PA == pytest.approx(210e9 / 2.6, rel=1e-15)
    assert m.STEEL_SHEAR_MODULUS_PA == pytest.approx(80.8e9, rel=1e-3)
    # Hertz: 1/E* = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂ for two equal bodies.
    assert 1.0 / m.STEEL_CONTACT_MODULUS_PA == pytest.approx(2 * (1 - 0.09) / 210e9, rel=1e-15)


def test_no_other_module_writes_the_steel_constants():
    literal = re.compile(r"\b(210(\.0)?e9|2\.1e11|80\.77e9|/ 1\.3\b)")
    offenders = [str(p.relative_to(PACKAGE)) for p in PACKAGE.rglob("*.py")
                 if p.name != "materials.py" and literal.search(p.read_text(encoding="utf-8"))]
    assert offenders == []
