#!/usr/bin/env python3
"""docs/scenario-reference.md (and the [soil] keys in docs/soil.md) against the reader.

usage: scenario_reference_test.py BEAMTIRE_EXE SOURCE_DIR

What the scenario reader accepts is what `beamtire run FILE --print-scenario` resolves:
every key it read, with the value a run would use (the default where the file sets none).
The test resolves every run example and a set of small scenarios that between them take
every branch of the readers (each tyre model, stiffness input, ground type, scene shape,
motion law, friction law), then checks both ways:
  - every resolved key is documented, in a table under its section's heading;
  - every documented key was resolved by at least one scenario (so it is accepted);
  - where the documentation gives a plain default (a number, a quoted string, true or
    false, a list of numbers), the resolved value of a scenario that does not set the key
    equals it;
  - where the key's name carries a unit (`_m`, `_s`, `_N`, ...), the unit column says it.
Defaults that depend on other keys ("by kind", "preset", "= `mu`") are not compared.
"""
import math
import re
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

EXE, TOP = sys.argv[1], Path(sys.argv[2]).resolve()
EX = TOP / "examples"

# Small scenarios for the branches the examples do not take. Each sets only what selects
# the branch, so the keys it does not set show their defaults.
SCENARIOS = {
    "empty": "",
    "pull": '[scenario]\nkind = "pull"\n',
    "spin_up": '[scenario]\nkind = "spin_up"\n',
    "ramp_x": '[rig.x]\nmotion = "ramp"\n',
    "table_x": '[rig.x]\nmotion = "table"\ntimes_s = [0.0, 1.0]\nvelocities_mps = [0.0, 1.0]\n',
    "table_phi": '[rig.phi]\nmotion = "table"\ntimes_s = [0.0, 1.0]\nrates_radps = [0.0, 1.0]\n',
    "table_y": '[rig.y]\nmotion = "table"\ntimes_s = [0.0, 1.0]\nvelocities_mps = [0.0, 0.1]\n',
    "table_z": '[rig.z]\nmotion = "table"\ntimes_s = [0.0, 1.0]\nvelocities_mps = [0.0, 0.1]\n',
    "yaw_table": "[rig.yaw]\ntimes_s = [0.0, 1.0]\nangles_deg = [0.0, 1.0]\n",
    "beam": '[tyre]\nmodel = "beam"\n',
    "beam_distributed": '[tyre]\nmodel = "beam"\nstiffness = "distributed"\n',
    "beam_sections": '[tyre]\nmodel = "beam"\nstiffness = "beam"\n'
    + "".join(f"[tyre.beam_{b}]\nE_Pa = 1e7\nA_m2 = 1e-4\nI_m4 = 1e-9\nL_m = 0.1\n"
              for b in ("circ", "lat", "radial")),
    "stick_slip_fixed_radius": '[tyre]\nmodel = "beam"\n[friction]\nlaw = "stick_slip"\n'
    'rolling_radius = "fixed"\n',
    "magic_formula": f'[tyre]\nmodel = "magic_formula"\n'
    f'property_file = "{EX}/tir/MagicFormula61_Parameters.tir"\n',
    "plane_fcl": '[ground]\ncontact_backend = "fcl"\n',
    "heightfield_asc": f'[ground]\ntype = "heightfield"\nfile = "{EX}/rough_track.asc"\n',
    "heightfield_csv": '[ground]\ntype = "heightfield"\nfile = "GRID"\norigin_m = [-1.0, -1.0]\n'
    "cell_size_m = 0.5\n",
    "mesh": f'[ground]\ntype = "mesh"\nfile = "{EX}/geometry/ramp.stl"\n',
    "scene": '[ground]\ntype = "scene"\n'
    '[[ground.shape]]\ntype = "halfspace"\n'
    '[[ground.shape]]\ntype = "box"\nsize_m = [0.1, 0.1, 0.1]\n'
    '[[ground.shape]]\ntype = "cylinder"\nradius_m = 0.05\nlength_m = 0.5\n'
    '[[ground.shape]]\ntype = "sphere"\nradius_m = 0.05\n'
    f'[[ground.shape]]\ntype = "convex"\nfile = "{EX}/geometry/rock.obj"\n'
    f'[[ground.shape]]\ntype = "mesh"\nfile = "{EX}/geometry/ramp.stl"\n'
    f'[[ground.shape]]\ntype = "heightfield"\nfile = "{EX}/rough_track.asc"\n'
    '[[ground.shape]]\ntype = "heightfield"\nfile = "GRID"\norigin_m = [-1.0, -1.0]\n'
    "cell_size_m = 0.5\n"
    f'[[ground.shape]]\ntype = "heightfield"\nfile = "{EX}/rough_track.tif"\n',
    "soil": '[tyre]\nmodel = "beam"\n[ground]\ntype = "soil"\n',
    "soil_geotiff": '[tyre]\nmodel = "beam"\n[ground]\ntype = "soil"\n'
    f'[soil]\nsurface = "{EX}/rough_track.tif"\n',
}

# Unit a key's name promises, by suffix (longest first), as the unit column writes it.
UNITS = [("_Pa_s_per_m", "Pa s/m"), ("_Pa_per_m", "Pa/m"), ("_kgm2", "kg m²"), ("_mps2", "m/s²"),
         ("_radps", "rad/s"), ("_Nspm", "N s/m"),
         ("_Npm", "N/m"), ("_mps", "m/s"), ("_deg", "deg"), ("_rad", "rad"), ("_kg", "kg"),
         ("_Nm", "N m"), ("_Pa", "Pa"), ("_N", "N"), ("_m", "m"), ("_s", "s")]

errors = []


def flatten(tbl, prefix=""):
    """Dotted section -> {key: value}; arrays of tables merge into one section."""
    out = {}
    for k, v in tbl.items():
        path = f"{prefix}.{k}" if prefix else k
        if isinstance(v, dict):
            for s, kv in flatten(v, path).items():
                out.setdefault(s, {}).update(kv)
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            for x in v:
                for s, kv in flatten(x, path).items():
                    out.setdefault(s, {}).update(kv)
        else:
            out.setdefault(prefix, {})[k] = v
    return out


def resolve(name, path):
    r = subprocess.run([EXE, "run", str(path), "--print-scenario"], capture_output=True,
                       text=True, check=False)
    if r.returncode != 0:
        errors.append(f"scenario {name}: --print-scenario failed: {r.stderr.strip()}")
        return None
    return tomllib.loads(r.stdout)


def literal(cell):
    """The default a cell states plainly, or None when it depends on something."""
    c = cell.strip()
    m = re.fullmatch(r"`([^`]*)`", c)
    if m:
        c = m.group(1)
    if re.fullmatch(r'"[^"]*"', c):
        return c[1:-1]
    if c in ("true", "false"):
        return c == "true"
    if re.fullmatch(r"\[[-+0-9.eE, ]*\]", c):
        return [float(x) for x in c[1:-1].split(",") if x.strip()]
    try:
        return float(c)
    except ValueError:
        return None


def same(doc, got):
    if isinstance(doc, bool) or isinstance(got, bool):
        return doc == got
    if isinstance(doc, float) and isinstance(got, (int, float)):
        return math.isclose(doc, float(got), rel_tol=1e-12, abs_tol=0.0)
    if isinstance(doc, list) and isinstance(got, list):
        return len(doc) == len(got) and all(same(a, b) for a, b in zip(doc, got))
    return doc == got


def cells(line):
    """The cells of a table row; an escaped \\| stays inside its cell."""
    return [c.strip().replace("\\|", "|")
            for c in re.split(r"(?<!\\)\|", line.strip().strip("|"))]


def code_names(cell):
    """Identifiers in code spans (keys), not quoted values or [section] names."""
    return [m for m in re.findall(r"`([A-Za-z_]\w*)`", cell)]


def documented(page, only_heading=None, section_of_heading=None):
    """[(section, key, default cell, unit cell, where)] from the tables of a page."""
    rows, sections, header, active = [], [], None, only_heading is None
    lines = page.read_text(encoding="utf-8").splitlines()
    for n, line in enumerate(lines, 1):
        h = re.match(r"^(#+)\s+(.*)", line)
        if h:
            header = None
            if only_heading is not None:
                if h.group(2).strip() == only_heading:
                    active = True
                elif active and len(h.group(1)) <= 2:
                    active = False
            sections = re.findall(r"`\[\[?([\w.]+)\]\]?`", h.group(2)) or (
                [section_of_heading] if section_of_heading else [])
            continue
        if not active or not line.startswith("|") or not sections:
            if not line.startswith("|"):
                header = None
            continue
        c = cells(line)
        if header is None:
            header = c
            continue
        if all(re.fullmatch(r":?-+:?", x) for x in c):
            if header:
                for x in header:  # the key a table is by: `type` of ground or shape
                    for k in [k for k in code_names(x) if k == "type"]:
                        rows.append((sections[0], k, "", "", f"{page.name}:{n - 1}"))
            continue
        where = f"{page.name}:{n}"
        hdr = [x.lower() for x in header]
        dcol = next((i for i, x in enumerate(hdr) if x.startswith("default")), None)
        ucol = next((i for i, x in enumerate(hdr) if x == "unit"), None)
        kcols = [i for i, x in enumerate(hdr) if x.startswith("key")]
        for i in kcols:
            secs = sections
            cm = re.search(r"\(([^)]*)\)", hdr[i])
            if cm and hdr[i].startswith("key ("):  # "key (x, y, z)": those sections only
                want = {x.strip() for x in cm.group(1).split(",")}
                secs = [s for s in sections if s.split(".")[-1] in want]
            sub = re.findall(r"`\[([\w.]+)\]`", c[i])
            if sub:  # "`[tyre.beam_circ]`, ... with `E_Pa`, ...": keys of sub-tables
                keys = code_names(c[i].split(" with ", 1)[-1])
                for s in sub:
                    rows += [(s, k, "", "", where) for k in keys]
                continue
            keys = code_names(c[i])
            dcell = c[dcol] if dcol is not None else ""
            parts = [p for p in dcell.split(", ")] if len(keys) > 1 else [dcell]
            if len(parts) != len(keys):
                parts = [dcell] * len(keys)
            unit = c[ucol] if ucol is not None and len(kcols) == 1 else ""
            for s in secs:
                rows += [(s, k, d, unit, where) for k, d in zip(keys, parts)]
        if not kcols and header and "keys" in " ".join(hdr):  # ground types, shapes
            kc = next(i for i, x in enumerate(hdr) if x.startswith("keys"))
            rows += [(sections[-1], k, "", "", where) for k in code_names(c[kc])]
    return rows


def main():
    resolved = {}  # name -> (flattened resolved, flattened keys the file set)
    with tempfile.TemporaryDirectory() as tmp:
        grid = Path(tmp) / "grid.csv"
        grid.write_text("0,0,0,0,0\n" * 5)
        for name, text in SCENARIOS.items():
            f = Path(tmp) / f"{name}.toml"
            f.write_text(text.replace('"GRID"', f'"{grid}"'))
            r = resolve(name, f)
            if r is not None:
                resolved[name] = (flatten(r), flatten(tomllib.loads(f.read_text())))
    examples = [p for p in sorted(EX.glob("*.toml"))
                if not p.name.startswith("sweep_") and "slip_sweep" not in p.name]
    for p in examples:
        r = resolve(p.name, p)
        if r is not None:
            resolved[p.name] = (flatten(r), flatten(tomllib.loads(p.read_text())))

    docs = documented(TOP / "docs" / "scenario-reference.md")
    docs += documented(TOP / "docs" / "soil.md", only_heading="Scenario keys",
                       section_of_heading="soil")
    doc_keys = {(s, k) for s, k, *_ in docs}

    accepted = {}
    for name, (res, _) in resolved.items():
        for s, kv in res.items():
            for k in kv:
                accepted.setdefault((s, k), name)
    for (s, k), name in sorted(accepted.items()):
        if (s, k) not in doc_keys:
            errors.append(f"[{s}] {k} (resolved in scenario {name}) is not documented")
    for s, k, dcell, unit, where in docs:
        if (s, k) not in accepted:
            errors.append(f"{where}: [{s}] {k} is documented but no scenario resolves it")
            continue
        want = literal(dcell) if dcell else None
        if want is not None:
            for name, (res, given) in resolved.items():
                if k in res.get(s, {}) and k not in given.get(s, {}):
                    got = res[s][k]
                    if not same(want, got):
                        errors.append(f"{where}: [{s}] {k}: documented default {dcell}, "
                                      f"the reader's is {got!r} (scenario {name})")
                    break
        suffix = next((u for suf, u in UNITS if k.endswith(suf)), None)
        if unit and suffix and unit not in ("–", "-") and not unit.startswith(suffix):
            errors.append(f"{where}: [{s}] {k}: unit column says {unit!r}, the name {suffix!r}")
    compared = sum(1 for *_, d, _u, _w in docs if d and literal(d) is not None)
    for e in errors:
        print(e)
    print(f"scenario_reference_test: {len(resolved)} scenarios, {len(accepted)} keys resolved, "
          f"{len(doc_keys)} documented, {compared} plain defaults, {len(errors)} problems")
    if len(accepted) < 100 or compared < 40:
        print("scenario_reference_test: suspiciously few keys: a parse or resolve failure")
        return 1
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
