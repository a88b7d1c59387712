"""Sphinx directives that render pfdem's own definitions as tables, so the pages cannot drift.

Parameter tables (of a dataclass whose fields are made with :func:`pfdem.config.param`) give
key, default, unit, meaning and bounds; a nested section (:func:`pfdem.config.section`) is
expanded in place as ``section.key`` rows with the defaults the holding case gives it.

* ``.. pfdem-sections::`` — one table per shared section of :data:`pfdem.config.SECTIONS`.
* ``.. pfdem-cases::`` — one section per built-in case: its module docstring, its notes
  (``docs/case_notes/<case>.rst``, if any), its ``Params``, and its ``DEFAULTS`` and
  ``PROFILES`` overrides.
* ``.. pfdem-schema::`` — every run-file variable of :data:`pfdem.io.schema.VARIABLES`.
* ``.. pfdem-campaigns::`` — every ``campaigns/<name>/campaign.yaml``: case, description,
  run-sheet columns and profiles.
"""

from __future__ import annotations

import dataclasses
import re
import typing
from pathlib import Path
from types import ModuleType
from typing import Literal, get_args, get_origin

import yaml
from docutils import nodes
from docutils.statemachine import StringList
from sphinx.util.docutils import SphinxDirective
from sphinx.util.nodes import nested_parse_with_titles

from pfdem import cases, config
from pfdem.config import SECTIONS
from pfdem.io import schema

BOUNDS = {"gt": ">", "ge": "≥", "lt": "<", "le": "≤"}
CAMPAIGNS = Path(__file__).resolve().parents[2] / "campaigns"
CASE_NOTES = Path(__file__).resolve().parents[1] / "case_notes"  # a case's longer notes


def plain_bars(line: str) -> str:
    """``line`` with the bars of |x| (absolute values, in docstrings and parameter docs) escaped,
    so that reST does not read them as substitutions; inline literals are left as they are."""
    parts = re.split(r"(``.*?``)", line)
    return "".join(p if p.startswith("``") else p.replace("|", "\\|") for p in parts)


def _cell(text: object) -> str:
    """A list-table cell: one line, never empty."""
    return plain_bars(" ".join(str(text).split())) or "\\-"


def _value(value: object) -> str:
    """A default as ``pfdem defaults`` writes it in YAML (null, true, [a, b], 7.0e+10)."""
    return f"``{config._yaml_value(value)}``"


def _table(header: list[str], rows: list[list[str]], widths: str) -> list[str]:
    lines = [".. list-table::", "   :header-rows: 1", f"   :widths: {widths}", ""]
    for row in [header, *rows]:
        lines.append(f"   * - {_cell(row[0])}")
        lines += [f"     - {_cell(c)}" for c in row[1:]]
    return lines + [""]


def param_rows(cls: type, default: object = None, prefix: str = "") -> list[list[str]]:
    """key, default, unit, meaning, bounds of every field of ``cls``; a nested section's
    fields follow its own row with its defaults (``default``: the instance holding them)."""
    hints = typing.get_type_hints(cls)
    rows = []
    for f in dataclasses.fields(cls):
        value = getattr(default, f.name) if default is not None else f.default
        key = f"``{prefix}{f.name}``"
        if dataclasses.is_dataclass(hints[f.name]):
            rows.append([key, "(section)", "", f.metadata["doc"], ""])
            rows += param_rows(hints[f.name], value, f"{prefix}{f.name}.")
            continue
        meaning = f.metadata["doc"]
        if get_origin(hints[f.name]) is Literal:
            meaning += "; one of " + ", ".join(f"``{c}``" for c in get_args(hints[f.name]))
        bounds = [
            f"{sign} {f.metadata[op]}"
            for op, sign in BOUNDS.items()
            if f.metadata.get(op) is not None
        ]
        unit = f.metadata["unit"]
        rows.append([key, _value(value), "" if unit == "-" else unit, meaning, ", ".join(bounds)])
    return rows


def params_table(cls: type, prefix: str = "") -> list[str]:
    header = ["key", "default", "unit", "meaning", "bounds"]
    return _table(header, param_rows(cls, None, prefix), "22 16 8 44 10")


def overrides_table(title: str, overrides: dict) -> list[str]:
    if not overrides:
        return [f"{title}: none.", ""]
    rows = [[f"``{k}``", _value(v)] for k, v in overrides.items()]
    return [f"{title}:", "", *_table(["key", "value"], rows, "50 50")]


class _Rst(SphinxDirective):
    """A directive whose output is reST text parsed in place (titles allowed)."""

    def lines(self) -> list[str]:
        raise NotImplementedError

    def depends(self, *sources: ModuleType | Path) -> None:
        """Rebuild the page when these modules' (or files') sources change."""
        for source in sources:
            self.env.note_dependency(str(getattr(source, "__file__", source)))

    def run(self) -> list[nodes.Node]:
        box = nodes.container()
        nested_parse_with_titles(self.state, StringList(self.lines(), "<pfdem-docs>"), box)
        return box.children


class Sections(_Rst):
    def lines(self) -> list[str]:
        self.depends(config)
        out = []
        for name, cls in SECTIONS.items():
            out += [f"``{name}``", "~" * (len(name) + 4), "", cls.__doc__.strip(), ""]
            out += params_table(cls, f"{name}.")
        return out


class Cases(_Rst):
    def lines(self) -> list[str]:
        out = []
        for name, module_name in cases.BUILT_IN.items():
            module = cases.get(name)
            self.depends(config, module)
            out += [f".. _case-{name}:", "", f"``{name}``", "~" * (len(name) + 4), ""]
            out += [f".. automodule:: {module_name}", "   :no-members:", ""]
            notes = CASE_NOTES / f"{name}.rst"
            if notes.exists():
                self.depends(notes)
                out += [*notes.read_text().splitlines(), ""]
            out += ["Parameters (``case_params``)", "^" * 28, ""]
            out += params_table(module.Params, "case_params.")
            out += ["Overrides", "^" * 9, ""]
            out += overrides_table(
                "Defaults of the case (``pfdem defaults " + name + "``)",
                getattr(module, "DEFAULTS", {}),
            )
            for profile, overrides in getattr(module, "PROFILES", {}).items():
                out += overrides_table(f"Profile ``{profile}`` (on top of them)", overrides)
        return out


class Schema(_Rst):
    def lines(self) -> list[str]:
        self.depends(schema)
        rows = [
            [f"``{n}``", ", ".join(v.dims), v.dtype, v.units, v.long_name]
            for n, v in schema.VARIABLES.items()
        ]
        return _table(["name", "dimensions", "dtype", "units", "long name"], rows, "26 20 6 8 40")


class Campaigns(_Rst):
    def lines(self) -> list[str]:
        out = []
        for path in sorted(CAMPAIGNS.glob("*/campaign.yaml")):
            self.depends(path)
            c = yaml.safe_load(path.read_text())
            name = path.parent.name
            out += [f"``{name}``", "~" * (len(name) + 4), "", _cell(c["description"]), ""]
            case = c["case"]
            link = f":ref:`{case} <case-{case}>`" if case in cases.BUILT_IN else f"``{case}``"
            out += [
                f"Case {link}; profiles: "
                + ", ".join(f"``{p}``" for p in c.get("profiles", {}))
                + ".",
                "",
            ]
            rows = [[f"``{col}``", f"``{key}``"] for col, key in c.get("columns", {}).items()]
            out += _table(["run-sheet column", "config key"], rows, "30 70")
        return out


def _docstring(app, what, name, obj, options, lines: list[str]) -> None:
    lines[:] = [plain_bars(line) for line in lines]


def setup(app):
    app.connect("autodoc-process-docstring", _docstring)
    for name, directive in [
        ("pfdem-sections", Sections),
        ("pfdem-cases", Cases),
        ("pfdem-schema", Schema),
        ("pfdem-campaigns", Campaigns),
    ]:
        app.add_directive(name, directive)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
