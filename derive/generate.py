"""`ancf generate`: derive → spec → render → stamp → check, and rebuild the kernels in generated/.

The pipeline's driver. Importing it needs neither SymPy nor Jinja2 (nor the compiled
kernels): they are imported when called, so a plain install can say what is missing. The
derived spec is plain data, cached on disk under a key of the derive/ sources, the options
and the SymPy version, so a re-render after a template change costs no derivation.
"""
import difflib
import functools
import hashlib
import json
import os
import subprocess
import sys
import time
from pathlib import Path

from ancf.abi import SIGNATURES

# Output file: (template, the spec's group of kernels it renders; None: all of them).
TEMPLATES = {"plate_kernels.pyx": ("plate_kernels.pyx.jinja", "kernels"),
             "multibody_kernels.pyx": ("multibody_kernels.pyx.jinja", "multibody"),
             "__init__.py": ("init.py.jinja", None)}
OPTIONS_FILE = "formulation.json"


class GenerateError(RuntimeError):
    pass


def source_root(start=None):
    """The ancf checkout to regenerate: from `start` (or the cwd) upwards, else the editable install."""
    candidates = [Path(start or os.getcwd()).resolve()]
    candidates += list(candidates[0].parents)
    import ancf.generated
    candidates.append(Path(ancf.generated.__file__).resolve().parent.parent)
    for c in candidates:
        if (c / "derive" / "kernels.py").is_file() and (c / "templates").is_dir() \
                and (c / "generated").is_dir():
            return c
    raise GenerateError("ancf generate works on a source checkout: run it inside the ancf repository "
                        "(the folder with derive/, templates/ and generated/) or pass --root")


def read_options(root):
    path = Path(root) / "generated" / OPTIONS_FILE
    if path.is_file():
        return json.loads(path.read_text())["options"]
    from ancf.derive.kernels import DEFAULT_OPTIONS
    return dict(DEFAULT_OPTIONS)


def _cache_key(root, options):
    try:
        import sympy
    except ImportError:
        raise GenerateError("deriving the kernels needs SymPy: pip install 'ancf[derive]'") from None
    h = hashlib.sha256(sympy.__version__.encode())
    for f in sorted((Path(root) / "derive").glob("*.py")):
        h.update(f.name.encode() + f.read_bytes())
    h.update(json.dumps(options, sort_keys=True).encode())
    return h.hexdigest()[:20]


def derive_spec(root, options, log=print):
    """The plate spec for these options, from the cache when derive/ has not changed."""
    cache = Path(root) / ".ancf-cache" / f"spec-{_cache_key(root, options)}.json"
    if cache.is_file():
        return json.loads(cache.read_text())
    try:
        from ancf.derive.kernels import plate_spec
    except ImportError as err:
        raise GenerateError(f"deriving the kernels needs SymPy and Jinja2 ({err}): "
                            "pip install 'ancf[derive]'") from None
    t0 = time.perf_counter()
    spec = plate_spec(options, workers=min(2, os.cpu_count() or 1))
    log(f"derived the plate kernels in {time.perf_counter() - t0:.1f} s")
    cache.parent.mkdir(exist_ok=True)
    cache.write_text(json.dumps(spec))
    return spec


@functools.lru_cache(maxsize=None)
def _environment(template_dir):
    try:
        import jinja2
    except ImportError:
        raise GenerateError("rendering the kernels needs Jinja2: pip install 'ancf[derive]'") from None
    return jinja2.Environment(loader=jinja2.FileSystemLoader(template_dir),
                              undefined=jinja2.StrictUndefined, trim_blocks=True,
                              lstrip_blocks=True, keep_trailing_newline=True)


def render(root, options=None, log=print):
    """{file name in generated/: text} for these options (default: those in generated/)."""
    root = Path(root)
    options = dict(read_options(root) if options is None else options)
    spec = derive_spec(root, options, log)
    env = _environment(str(root / "templates"))
    groups = ("kernels", "multibody")
    ops_of = {g: {name: k["ops"] for name, k in spec[g].items()} for g in groups}
    ops = {name: n for g in groups for name, n in ops_of[g].items()}
    files = {}
    for out, (template, group) in TEMPLATES.items():
        sources = [(root / "templates" / n).read_bytes() for n in (template, "macros.jinja")]
        digest = hashlib.sha256(b"".join(sources) + json.dumps([spec, SIGNATURES], sort_keys=True).encode()
                                ).hexdigest()
        files[out] = env.get_template(template).render(
            template=template, digest=digest, ops=ops_of[group] if group else ops, **SIGNATURES, **spec)
    files[OPTIONS_FILE] = json.dumps({"options": options, "operations": ops}, indent=2, sort_keys=True) + "\n"
    return files


def stale(root, files):
    """Unified diffs of generated/ against freshly rendered files ({} when fresh)."""
    diffs = {}
    for name, text in files.items():
        path = Path(root) / "generated" / name
        old = path.read_text() if path.is_file() else ""
        if old != text:
            diffs[name] = "".join(difflib.unified_diff(
                old.splitlines(True), text.splitlines(True), f"generated/{name}", f"fresh/{name}"))
    return diffs


def write(root, files):
    for name, text in files.items():
        (Path(root) / "generated" / name).write_text(text)


def build(root, log=print):
    """Compile so that the next import uses the new kernels: in place for an editable
    install (the compiled module lives in the checkout), else reinstall the checkout."""
    import ancf.generated
    root = Path(root).resolve()
    inplace = Path(ancf.generated.__file__).resolve().parent == root / "generated"
    cmd = ([sys.executable, "setup.py", "-q", "build_ext", "--inplace"] if inplace else
           [sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--no-build-isolation", str(root)])
    log("building: " + " ".join(cmd))
    done = subprocess.run(cmd, cwd=root, capture_output=True, text=True)
    if done.returncode:
        raise GenerateError(f"building the kernels failed:\n{done.stdout[-4000:]}{done.stderr[-4000:]}")


def generate(root=None, options=None, check=False, rebuild=True, log=print):
    """Regenerate generated/ (and rebuild); with check, only report staleness. Returns 0/1."""
    root = source_root(root) if root is None else Path(root)
    t0 = time.perf_counter()
    base = read_options(root)
    files = render(root, {**base, **(options or {})}, log)
    diffs = stale(root, files)
    if check:
        if not diffs:
            log(f"generated/ is fresh ({time.perf_counter() - t0:.1f} s)")
            return 0
        for name, diff in diffs.items():
            lines = diff.splitlines()
            log(f"generated/{name} is stale: {sum(l[:1] in '+-' for l in lines[2:])} lines differ")
            log("\n".join(lines[:40]))
        log("generated/ is stale: run `ancf generate` and commit the result")
        return 1
    write(root, files)
    log(f"wrote {', '.join(sorted(files))} in {time.perf_counter() - t0:.1f} s"
        + ("" if diffs else " (unchanged)"))
    if rebuild:
        t1 = time.perf_counter()
        build(root, log)
        log(f"rebuilt the kernels in {time.perf_counter() - t1:.1f} s")
    return 0
