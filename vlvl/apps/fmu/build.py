"""Generate the FMU sources (CasADi C code, model data header), compile the binary, zip the FMU."""
from __future__ import annotations

import platform
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

import casadi as ca
import numpy as np

from ...core.errors import VlvlError

C_DIR = Path(__file__).parent / "c"
STATIC_SOURCES = ("vlvl_fmu.c", "fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h")
COMPILED_SOURCES = ("vlvl_fmu.c", "vlvl_model.c")


class FmuExportError(VlvlError):
    """The model cannot be exported as an FMU, or the FMU binary could not be built."""


def platform_dir() -> str:
    bits = "64" if sys.maxsize > 2**32 else "32"
    sysname = platform.system()
    if sysname == "Linux":
        return "linux" + bits
    if sysname == "Darwin":
        return "darwin" + bits
    if sysname == "Windows":
        return "win" + bits
    raise FmuExportError(f"unsupported platform {sysname}")


def _c_array(ctype, name, values, fmt=None):
    vals = list(values)
    if not vals:
        vals = [0]
    if fmt is None:
        fmt = (lambda v: repr(float(v))) if ctype == "double" else (lambda v: str(int(v)))
    body = ", ".join(fmt(v) for v in vals)
    return f"static const {ctype} {name}[{len(vals)}] = {{{body}}};\n"


def _c_string(s):
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def model_data_header(*, guid, model_identifier, kind, sizes, arrays, tol):
    out = ["/* Model data of a vlvl FMU (generated). */\n", "#ifndef VLVL_MODEL_DATA_H\n#define VLVL_MODEL_DATA_H\n"]
    out.append(f"#define VLVL_GUID {_c_string(guid)}\n")
    out.append(f"#define VLVL_MODEL_IDENTIFIER {_c_string(model_identifier)}\n")
    out.append(f"#define VLVL_HAS_ME {1 if kind in ('me', 'both') else 0}\n"
               f"#define VLVL_HAS_CS {1 if kind in ('cs', 'both') else 0}\n")
    out.append(f"#define VLVL_DEFAULT_TOL {tol!r}\n")
    for k, v in sizes.items():
        out.append(f"#define {k} {int(v)}\n")
    for ctype, name, values in arrays:
        if ctype == "str":
            vals = list(values) or [""]
            out.append(f"static const char *{name}[{len(vals)}] = {{" + ", ".join(_c_string(v) for v in vals) + "};\n")
        else:
            out.append(_c_array(ctype, name, values))
    out.append("#endif\n")
    return "".join(out)


def generate_casadi(functions, directory: Path):
    cg = ca.CodeGenerator("vlvl_model.c", {"with_header": True})
    for f in functions:
        cg.add(f)
    cg.generate(str(directory) + "/")


def compile_binary(src: Path, out: Path, cc=None):
    from ...core.codegen import find_compiler
    cmd = cc or find_compiler()
    if cmd is None:
        raise FmuExportError("no C compiler found (set VLVL_CC or CC); the FMU needs a binary")
    out.parent.mkdir(parents=True, exist_ok=True)
    args = [*cmd, "-shared", "-fPIC", "-O2", "-std=c99", "-fvisibility=hidden", "-DCASADI_SYMBOL_EXPORT=",
            f"-I{src}", *[str(src / f) for f in COMPILED_SOURCES], "-o", str(out), "-lm"]
    proc = subprocess.run(args, capture_output=True, text=True, timeout=900)
    if proc.returncode != 0:
        raise FmuExportError("compiling the FMU binary failed:\n" + " ".join(args) + "\n" + proc.stderr[-4000:])
    return proc.stderr


#: cross compilers tried for extra platforms (binary name suffix, command)
CROSS = {"win64": (".dll", "x86_64-w64-mingw32-gcc")}


def compile_cross(src: Path, work: Path, ident: str, platform_name: str):
    """Build the binary for another platform with a cross compiler if one is installed; None if not."""
    suffix, cc = CROSS[platform_name]
    exe = shutil.which(cc)
    if exe is None:
        return None
    out = work / platform_name / (ident + suffix)
    out.parent.mkdir(parents=True, exist_ok=True)
    args = [exe, "-shared", "-O2", "-s", "-std=c99", "-static-libgcc", "-DCASADI_SYMBOL_EXPORT=", f"-I{src}",
            *[str(src / f) for f in COMPILED_SOURCES], "-o", str(out), "-lm"]
    proc = subprocess.run(args, capture_output=True, text=True, timeout=900)
    if proc.returncode != 0:
        import warnings
        warnings.warn(f"cross-compiling the {platform_name} binary failed; the FMU has no {platform_name} binary:\n"
                      + proc.stderr[-2000:], RuntimeWarning, stacklevel=3)
        return None
    return out


def write_fmu(path: Path, md_text: str, src_dir: Path, binary: Path | None, model_identifier: str,
              extra_docs: dict, extra_binaries: dict | None = None):
    path.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as zf:
        zf.writestr("modelDescription.xml", md_text)
        for f in sorted(src_dir.iterdir()):
            zf.write(f, f"sources/{f.name}")
        if binary is not None:
            zf.write(binary, f"binaries/{platform_dir()}/{binary.name}")
        for plat, b in (extra_binaries or {}).items():
            zf.write(b, f"binaries/{plat}/{b.name}")
        for name, text in extra_docs.items():
            zf.writestr(name, text)


def tmpdir():
    return Path(tempfile.mkdtemp(prefix="vlvl_fmu_"))


def cleanup(d: Path):
    shutil.rmtree(d, ignore_errors=True)


def copy_static(src_dir: Path):
    for f in STATIC_SOURCES:
        shutil.copy(C_DIR / f, src_dir / f)


def as_array(x):
    return np.asarray(x, dtype=float).ravel()
