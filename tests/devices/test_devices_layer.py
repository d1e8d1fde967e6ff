"""The devices layer sits above contact: contact never imports workbench.devices, devices reach only lower layers."""

import ast
from pathlib import Path

WORKBENCH = Path(__file__).resolve().parents[2] / "workbench"


def _imported_packages(path: Path) -> set:
    """First package under ``workbench`` of every import in ``path`` (relative imports resolved)."""
    parts = path.relative_to(WORKBENCH.parent).with_suffix("").parts   # ('workbench', 'contact', ...)
    out = set()
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.ImportFrom) and node.level > 0:
            base = parts[:len(parts) - node.level]
            target = base + tuple((node.module or "").split(".")) if node.module else base
            if len(target) > 1:
                out.add(target[1])
            else:   # "from .. import devices" from a top-level package of workbench
                out |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("workbench."):
            out.add(node.module.split(".")[1])
        elif isinstance(node, ast.Import):
            out |= {a.name.split(".")[1] for a in node.names if a.name.startswith("workbench.")}
    return out


def test_contact_never_imports_devices():
    offenders = [str(p.relative_to(WORKBENCH)) for p in (WORKBENCH / "contact").rglob("*.py")
                 if "devices" in _imported_packages(p)]
    assert not offenders, offenders


def test_devices_import_only_track_contact_fem_params_and_kernels():
    allowed = {"devices", "track", "contact", "fem", "params", "kernels"}
    for p in (WORKBENCH / "devices").rglob("*.py"):
        assert _imported_packages(p) <= allowed, (p.name, _imported_packages(p) - allowed)
