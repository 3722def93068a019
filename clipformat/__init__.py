"""The clip folder format shared by the generator, suite production and scoring
(docs/dataset-format.md): names that are safe path components, atomic file writes, and the
checks a folder passes before it is reused or scored. It imports nothing of the project."""
