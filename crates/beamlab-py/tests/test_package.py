"""The package as a whole: its stubs say what the module does (every
function and class, each keyword and default), mypy accepts the guide's
examples and these tests, and a long call lets other threads run."""

import ast
import inspect
import subprocess
import sys
import threading
import time
from pathlib import Path

import beamlab
from beamlab import _beamlab
from conftest import REPO

STUB = Path(beamlab.__file__).with_name("_beamlab.pyi")
CACHE = REPO / "target" / "mypy-cache"


def stub_tree() -> ast.Module:
    return ast.parse(STUB.read_text())


def test_every_function_and_class_has_a_stub_with_its_signature() -> None:
    tree = stub_tree()
    funcs = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    public = [n for n in dir(_beamlab) if not n.startswith("_")]
    for name in public:
        obj = getattr(_beamlab, name)
        if inspect.isclass(obj):
            assert name in classes, f"class {name} has no stub"
            members = {n.name for n in classes[name].body if isinstance(n, ast.FunctionDef)}
            for attr in vars(obj):
                if not attr.startswith("_"):
                    assert attr in members, f"{name}.{attr} has no stub"
        else:
            assert name in funcs, f"function {name} has no stub"
            real = inspect.signature(obj)
            stub = funcs[name].args
            names = [a.arg for a in stub.posonlyargs + stub.args + stub.kwonlyargs]
            assert names == list(real.parameters), f"{name}: {names} against {list(real.parameters)}"
            defaults = stub.defaults + [d for d in stub.kw_defaults if d is not None]
            stub_defaults = [ast.literal_eval(d) for d in defaults]
            real_defaults = [p.default for p in real.parameters.values() if p.default is not p.empty]
            assert len(stub_defaults) == len(real_defaults), name
            # a default the module takes from the core's constants shows as
            # `...`; the tests that hold each call to the program check those
            for s, r in zip(stub_defaults, real_defaults):
                assert r is Ellipsis or s == r, f"{name}: default {s!r} against {r!r}"
            assert obj.__doc__ and len(obj.__doc__) > 40, f"{name} has no docstring"


def test_mypy_accepts_the_tests_the_benchmark_and_the_package() -> None:
    here = Path(__file__).parent
    for target in (["-p", "beamlab"], [str(here), str(here.parent / "bench")]):
        done = subprocess.run(
            [sys.executable, "-m", "mypy", "--strict", "--no-error-summary", "--cache-dir", str(CACHE), *target],
            capture_output=True,
            text=True,
            cwd=here,
        )
        assert done.returncode == 0, done.stdout + done.stderr


def test_a_long_call_lets_other_threads_run() -> None:
    counted = [0]
    stop = threading.Event()

    def count() -> None:
        while not stop.is_set():
            counted[0] += 1

    scene = REPO / "scenes" / "seed-zv-shaped.toml"
    th = threading.Thread(target=count)
    th.start()
    time.sleep(0.2)
    alone = counted[0] / 0.2  # counts a second with the interpreter to itself
    before = counted[0]
    start = time.perf_counter()
    beamlab.simulate(scene, set=["sim.duration=2400", "sim.output_dt=0.1"])
    took = time.perf_counter() - start
    during = counted[0] - before
    stop.set()
    th.join()
    # held, the interpreter would let the counter run one switch interval
    # (5 ms) at most while the run is computed; let go, it runs throughout
    assert took > 0.1, f"the call took {took:.3f} s: too short to tell"
    assert during > 0.2 * alone * took, f"{during} counts in {took:.3f} s, {alone:.0f}/s alone"
