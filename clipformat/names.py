"""Names that become path components: clip ids, suite ids, adapter names."""
from __future__ import annotations

import re

SAFE_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]{0,127}$")  # a path component: never "." or ".."
