# The installed package: `cmake --install` into a fresh prefix, then the consumer project
# (examples/consumer) configured with find_package(beamtire), built, and run; the
# installed Python module imports from the prefix and the installed program runs.
import os
import subprocess
import sys
from pathlib import Path

import pytest


def sh(*args, **kw):
    r = subprocess.run([str(a) for a in args], capture_output=True, text=True, **kw)
    assert r.returncode == 0, f"{' '.join(map(str, args))}: exit {r.returncode}\n{r.stdout}\n{r.stderr}"
    return r.stdout


@pytest.fixture(scope="module")
def prefix(tmp_path_factory):
    p = tmp_path_factory.mktemp("prefix")
    sh(os.environ["BT_CMAKE"], "--install", os.environ["BT_BUILD_DIR"], "--prefix", p)
    return p


def test_layout(prefix):
    assert (prefix / "lib/cmake/beamtire/beamtireConfig.cmake").exists()
    assert (prefix / "include/engine/simulation.h").exists()
    assert (prefix / "include/magicformula/mf_model.h").exists()
    assert not (prefix / "include/engine/python").exists()
    assert sh(prefix / "bin/beamtire", "--version").strip().count(".") == 2


def test_consumer_builds_and_runs(prefix, source_dir, tmp_path):
    build = tmp_path / "consumer"
    configure = [os.environ["BT_CMAKE"], "-S", source_dir / "examples/consumer", "-B", build,
                 f"-DCMAKE_PREFIX_PATH={prefix}", "-DCMAKE_BUILD_TYPE=Release"]
    if os.environ.get("BT_CXX_LAUNCHER"):
        configure.append(f"-DCMAKE_CXX_COMPILER_LAUNCHER={os.environ['BT_CXX_LAUNCHER']}")
    sh(*configure)
    sh(os.environ["BT_CMAKE"], "--build", build, "-j2")
    out = sh(build / "wheel_on_rig", source_dir / "examples/drop_damped.toml",
             source_dir / "examples/tir/MagicFormula61_Parameters.tir")
    values = {}
    for line in out.splitlines():
        words = line.split()
        values.update(zip(words[0::2], words[1::2]))
    # The damped drop comes to rest: the ground carries the weight, m g.
    assert values["tyre"] == "beam"
    weight = float(values["mass_kg"]) * float(values["gravity_mps2"]) + float(values["extra_load_N"])
    assert float(values["Fz_N"]) == pytest.approx(weight, rel=1e-3)
    assert abs(float(values["vz_mps"])) < 1e-3
    # The MF tyre: alpha > 0 gives a lateral force toward -y (ISO-W).
    assert float(values["mf_Fy_N"]) < -1000.0


def test_module_imports_from_the_prefix(prefix, tmp_path):
    site = next(prefix.glob("lib/python3*/site-packages"))
    config = (prefix / "lib/cmake/beamtire/beamtireConfig.cmake").read_text()
    assert str(site.relative_to(prefix)) in config  # beamtire_PYTHON_DIR
    env = dict(os.environ, PYTHONPATH=str(site))
    where = sh(sys.executable, "-c", "import beamtire; print(beamtire.__file__)", env=env,
               cwd=tmp_path)
    assert Path(where.strip()).is_relative_to(prefix)
