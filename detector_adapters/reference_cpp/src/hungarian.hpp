// Minimum-cost assignment (Hungarian / Kuhn-Munkres with potentials, O(n^2 m)).
#pragma once
#include <vector>

namespace refdet {

// cost[r][c] for R rows and C columns (any shape; all rows the same length).
// Returns, per row, the column assigned to it or -1; minimises the total cost of a
// maximum matching (min(R, C) pairs). Deterministic for a given matrix.
std::vector<int> hungarian(const std::vector<std::vector<double>>& cost);

}  // namespace refdet
