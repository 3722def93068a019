"""Suite production: suites expanded into clips (loader, model), rendered into the clip cache
by a local pool or Ray (cache, executors), real footage converted into clip folders
(real_footage), and datasets exported (export). It imports the generator and the clip
format, never the scoring in benchmark/ (docs/architecture.md)."""
