"""Build hook: the top-level rules/, data/, robots/ and sweeps/ travel inside the wheel.

They stay at the top of the repository as the one source of truth; building
copies every file in them (except Python caches) to lnhd_cli/_shipped/, where
lnhd_cli.shipped finds them with importlib.resources. Everything else is in
pyproject.toml.
"""

from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

SHIPPED = ("rules", "data", "robots", "sweeps")


class BuildWithShippedFiles(build_py):
    def run(self):
        super().run()
        if getattr(self, "editable_mode", False):
            return  # an editable install reads the folders in place
        root = Path(__file__).resolve().parent
        for folder in SHIPPED:
            for path in sorted((root / folder).rglob("*")):
                if path.is_file() and "__pycache__" not in path.parts and path.suffix != ".pyc":
                    target = Path(self.build_lib) / "lnhd_cli" / "_shipped" / path.relative_to(root)
                    self.mkpath(str(target.parent))
                    self.copy_file(str(path), str(target))


setup(cmdclass={"build_py": BuildWithShippedFiles})
