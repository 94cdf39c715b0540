"""Puts the built front end and core of the repository (dist/beam-observer.js,
dist/beam-observer-core.wasm) into the package before hatchling builds it;
refuses to build without them."""

import shutil
from pathlib import Path

from hatchling.builders.hooks.plugin.interface import BuildHookInterface

#: (built in the repository's dist/, placed in the package)
FILES = [
    ("beam-observer.js", Path("src/beam_observer/static/beam-observer.js")),
    ("beam-observer-core.wasm", Path("src/beam_observer/static/core.wasm")),
]


class CustomBuildHook(BuildHookInterface):
    def initialize(self, version, build_data):
        root = Path(self.root)
        for built_name, placed in FILES:
            target = root / placed
            built = root.parent / "dist" / built_name
            if built.is_file():
                target.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(built, target)
            if not target.is_file():
                raise RuntimeError(
                    f"{placed} is missing: build the front end and the core first "
                    f"(scripts/build.sh in the repository writes dist/{built_name})"
                )
