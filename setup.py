"""Ship the top-level models/ and tasks/ folders inside the wheel as hacob_mj/_data/."""
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

ROOT = Path(__file__).parent


class BuildPyWithData(build_py):
    def run(self):
        super().run()
        for folder in ("models", "tasks"):
            for src in sorted((ROOT / folder).rglob("*")):
                if src.is_file() and src.suffix in {".xml", ".toml", ".png", ".stl", ".obj"}:
                    dst = Path(self.build_lib) / "hacob_mj" / "_data" / src.relative_to(ROOT)
                    dst.parent.mkdir(parents=True, exist_ok=True)
                    self.copy_file(str(src), str(dst))


setup(cmdclass={"build_py": BuildPyWithData})
