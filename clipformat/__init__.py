"""The clip folder format shared by the generator, suite production and scoring
(docs/dataset-format.md): names that are safe path components, atomic file writes, the one
writer that finishes a clip folder, and the checks a folder passes before it is reused or
scored; and the project's YAML loader (yaml_loader: every file read with file:line:key
errors). It imports nothing of the project."""
