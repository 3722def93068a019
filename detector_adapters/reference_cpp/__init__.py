"""The reference detector (the paper's pipeline) in C++: sources, presets, synthetic clips and the benchmark."""
