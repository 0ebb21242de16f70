"""Where the executables are: `sph` (app/sph) and `sph-theory` (validation/theory/sph-theory)
under a CMake build directory (default: build/ of the repository, the `default` preset's), or
given explicitly (ctest passes $<TARGET_FILE:sph> and $<TARGET_FILE:sph_theory_cli>)."""

import dataclasses
import os

from . import REPO_ROOT

SPH_REL = os.path.join("app", "sph")
SPH_THEORY_REL = os.path.join("validation", "theory", "sph-theory")


@dataclasses.dataclass
class Tools:
    sph: str            # path or None when not found
    sph_theory: str     # path or None when not found
    build_dir: str

    def require_sph(self):
        if not self.sph:
            raise FileNotFoundError(
                f"sph executable not found (looked for {os.path.join(self.build_dir, SPH_REL)}); "
                "build it (cmake --build --preset default --target sph) or pass --sph PATH")
        return self.sph

    def require_theory(self):
        if not self.sph_theory:
            raise FileNotFoundError(
                "sph-theory executable not found (looked for "
                f"{os.path.join(self.build_dir, SPH_THEORY_REL)}); build it (cmake --build "
                "--preset default --target sph_theory_cli) or pass --sph-theory PATH")
        return self.sph_theory


def _exe(path):
    return path if path and os.path.isfile(path) and os.access(path, os.X_OK) else None


def find_tools(build_dir=None, sph=None, sph_theory=None):
    """Tools from explicit paths (which must exist) or the build directory."""
    build_dir = os.path.abspath(build_dir or os.path.join(REPO_ROOT, "build"))
    for given, what in ((sph, "--sph"), (sph_theory, "--sph-theory")):
        if given and not _exe(given):
            raise FileNotFoundError(f"{what} {given}: not an executable file")
    return Tools(sph=_exe(sph) or _exe(os.path.join(build_dir, SPH_REL)),
                 sph_theory=_exe(sph_theory) or _exe(os.path.join(build_dir, SPH_THEORY_REL)),
                 build_dir=build_dir)
