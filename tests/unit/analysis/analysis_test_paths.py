"""Puts tools/analysis on sys.path so that the tests import cohelm_analysis without
installing it (CTest also sets PYTHONPATH; running unittest by hand works too)."""

import sys
from pathlib import Path

SOURCE_DIR = Path(__file__).resolve().parents[3]
TOOLS_DIR = SOURCE_DIR / "tools"
FIXTURES_DIR = Path(__file__).resolve().parent / "fixtures"
PYTHON = "/usr/bin/python3"

if str(TOOLS_DIR / "analysis") not in sys.path:
    sys.path.insert(0, str(TOOLS_DIR / "analysis"))
