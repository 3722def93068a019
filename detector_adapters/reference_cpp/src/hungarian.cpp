#include "hungarian.hpp"

#include <limits>

namespace refdet {
namespace {

// Rows <= columns. a is 1-based inside (row 0 / column 0 are the virtual start).
std::vector<int> assign_rows_to_columns(const std::vector<std::vector<double>>& a, int n, int m) {
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> u(n + 1, 0), v(m + 1, 0);
    std::vector<int> row_of_col(m + 1, 0), way(m + 1, 0);
    for (int i = 1; i <= n; ++i) {
        row_of_col[0] = i;
        int j0 = 0;
        std::vector<double> minv(m + 1, inf);
        std::vector<char> used(m + 1, 0);
        do {
            used[j0] = 1;
            const int i0 = row_of_col[j0];
            double delta = inf;
            int j1 = 0;
            for (int j = 1; j <= m; ++j) {
                if (used[j]) continue;
                const double cur = a[i0 - 1][j - 1] - u[i0] - v[j];
                if (cur < minv[j]) {
                    minv[j] = cur;
                    way[j] = j0;
                }
                if (minv[j] < delta) {
                    delta = minv[j];
                    j1 = j;
                }
            }
            for (int j = 0; j <= m; ++j) {
                if (used[j]) {
                    u[row_of_col[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
        } while (row_of_col[j0] != 0);
        do {
            const int j1 = way[j0];
            row_of_col[j0] = row_of_col[j1];
            j0 = j1;
        } while (j0 != 0);
    }
    std::vector<int> col_of_row(n, -1);
    for (int j = 1; j <= m; ++j)
        if (row_of_col[j] != 0) col_of_row[row_of_col[j] - 1] = j - 1;
    return col_of_row;
}

}  // namespace

std::vector<int> hungarian(const std::vector<std::vector<double>>& cost) {
    const int rows = static_cast<int>(cost.size());
    if (rows == 0) return {};
    const int cols = static_cast<int>(cost[0].size());
    if (cols == 0) return std::vector<int>(rows, -1);
    if (rows <= cols) return assign_rows_to_columns(cost, rows, cols);
    std::vector<std::vector<double>> transposed(cols, std::vector<double>(rows));
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) transposed[c][r] = cost[r][c];
    const std::vector<int> row_of_col = assign_rows_to_columns(transposed, cols, rows);
    std::vector<int> col_of_row(rows, -1);
    for (int c = 0; c < cols; ++c) col_of_row[row_of_col[c]] = c;
    return col_of_row;
}

}  // namespace refdet
