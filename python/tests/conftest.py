"""What the package's tests share: the paper preset's eigenvalues (model.md)
from tests/fixtures/paper.json, the one copy every suite of the repository
reads."""

import json
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
PAPER = json.loads((REPO / "tests" / "fixtures" / "paper.json").read_text())["eigenvalues"]
