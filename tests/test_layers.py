"""No module of pfdem or analysis imports a name from the package's face (``pfdem/__init__``,
which loads ``pfdem.api``): ``from pfdem import X`` names a submodule, so no import points up
the layers that ``lint-imports`` checks."""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_from_pfdem_imports_only_submodules():
    upward = []
    for path in sorted([*ROOT.glob("pfdem/**/*.py"), *ROOT.glob("analysis/**/*.py")]):
        if path == ROOT / "pfdem" / "__init__.py":
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module == "pfdem" and not node.level:
                for alias in node.names:
                    package = ROOT / "pfdem" / alias.name
                    if not (package.with_suffix(".py").is_file() or package.is_dir()):
                        upward.append(f"{path.relative_to(ROOT)}: {alias.name}")
            if isinstance(node, ast.Import) and any(a.name == "pfdem" for a in node.names):
                upward.append(f"{path.relative_to(ROOT)}: import pfdem")
    assert upward == []
