"""Every scene the shipped convergence studies derive is valid for the real scene loader
(`sph validate`, given as $SPH_EXECUTABLE by ctest); nothing is run."""
import glob
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

from . import _paths

CONVERGE = os.path.join(_paths.PACKAGE_DIR, "converge.py")


@unittest.skipUnless(os.environ.get("SPH_EXECUTABLE") and
                     os.path.isfile(os.environ.get("SPH_EXECUTABLE", "")),
                     "SPH_EXECUTABLE (the sph program) not given")
class ShippedStudiesValidate(unittest.TestCase):
    def test_dry_run_validates_every_derived_scene(self):
        files = sorted(glob.glob(os.path.join(_paths.REPO_ROOT, "data", "studies",
                                              "convergence-*.yaml")))
        self.assertGreaterEqual(len(files), 5)
        for f in files:
            tmp = tempfile.mkdtemp(prefix="conv-shipped-")
            try:
                r = subprocess.run([sys.executable, CONVERGE, "run", f, "--dry-run",
                                    "--output-root", tmp, "--sph",
                                    os.environ["SPH_EXECUTABLE"]],
                                   capture_output=True, text=True, cwd=_paths.REPO_ROOT)
                self.assertEqual(r.returncode, 0, f"{f}:\n{r.stdout}\n{r.stderr}")
                scenes = glob.glob(os.path.join(tmp, "runs", "*.yaml"))
                self.assertGreaterEqual(len(scenes), 3, f)
                self.assertEqual(r.stdout.count("would run"), len(scenes), f)
            finally:
                shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
