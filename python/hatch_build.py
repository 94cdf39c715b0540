"""Puts the built front end (dist/beam-observer.js of the repository) into
the package before hatchling builds it; refuses to build without it."""

import shutil
from pathlib import Path

from hatchling.builders.hooks.plugin.interface import BuildHookInterface

BUNDLE = Path("src/beam_observer/static/beam-observer.js")


class CustomBuildHook(BuildHookInterface):
    def initialize(self, version, build_data):
        root = Path(self.root)
        target = root / BUNDLE
        built = root.parent / "dist" / "beam-observer.js"
        if built.is_file():
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(built, target)
        if not target.is_file():
            raise RuntimeError(
                f"{BUNDLE} is missing: build the front end first "
                "(scripts/build.sh in the repository writes dist/beam-observer.js)"
            )
