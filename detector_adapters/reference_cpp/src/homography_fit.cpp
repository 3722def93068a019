#include "homography_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace refdet {
namespace {

// splitmix64: a small, fast generator with a fixed seed, so every call samples alike.
class Sampler {
public:
    explicit Sampler(std::uint64_t seed) : state_(seed) {}
    std::uint64_t next() {
        std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        return z ^ (z >> 31);
    }
    int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }

private:
    std::uint64_t state_;
};

constexpr std::uint64_t kSamplerSeed = 0x5EED0F4A11A7E5ULL;

double cross(const cv::Point2d& a, const cv::Point2d& b, const cv::Point2d& c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// A sample a homography can map: every triple turns the same way in both point sets (a
// homography that keeps the points in front of the camera keeps their orientation) and
// none is on a line.
bool orientation_kept(const cv::Point2d from[4], const cv::Point2d to[4]) {
    static const int triples[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
    for (const auto& t : triples) {
        const double a = cross(from[t[0]], from[t[1]], from[t[2]]);
        const double b = cross(to[t[0]], to[t[1]], to[t[2]]);
        if (std::abs(a) < 1e-9 || std::abs(b) < 1e-9 || (a > 0) != (b > 0)) return false;
    }
    return true;
}

// Solves the n x n system a x = b in place by elimination with partial pivoting; false
// when a pivot vanishes.
template <int N>
bool solve_in_place(double a[N][N], double b[N]) {
    for (int col = 0; col < N; ++col) {
        int pivot = col;
        for (int r = col + 1; r < N; ++r)
            if (std::abs(a[r][col]) > std::abs(a[pivot][col])) pivot = r;
        if (std::abs(a[pivot][col]) < 1e-12) return false;
        if (pivot != col) {
            for (int c = 0; c < N; ++c) std::swap(a[col][c], a[pivot][c]);
            std::swap(b[col], b[pivot]);
        }
        for (int r = col + 1; r < N; ++r) {
            const double f = a[r][col] / a[col][col];
            for (int c = col; c < N; ++c) a[r][c] -= f * a[col][c];
            b[r] -= f * b[col];
        }
    }
    for (int r = N - 1; r >= 0; --r) {
        double s = b[r];
        for (int c = r + 1; c < N; ++c) s -= a[r][c] * b[c];
        b[r] = s / a[r][r];
    }
    return true;
}

bool maps_within(const cv::Matx33d& h, const cv::Point2f& from, const cv::Point2f& to, double threshold_sq) {
    const double w = h(2, 0) * from.x + h(2, 1) * from.y + h(2, 2);
    if (std::abs(w) < 1e-12) return false;
    const double dx = (h(0, 0) * from.x + h(0, 1) * from.y + h(0, 2)) / w - to.x;
    const double dy = (h(1, 0) * from.x + h(1, 1) * from.y + h(1, 2)) / w - to.y;
    return dx * dx + dy * dy < threshold_sq;
}

int mark_inliers(const cv::Matx33d& h, const std::vector<cv::Point2f>& from, const std::vector<cv::Point2f>& to,
                 double threshold_sq, std::vector<unsigned char>& inlier) {
    int count = 0;
    inlier.resize(from.size());
    for (std::size_t i = 0; i < from.size(); ++i) {
        inlier[i] = maps_within(h, from[i], to[i], threshold_sq) ? 1 : 0;
        count += inlier[i];
    }
    return count;
}

// Samples still needed for `confidence` that an all-inlier sample was drawn, given the
// inlier ratio found so far.
int samples_needed(double inlier_ratio, double confidence, int max_iters) {
    const double all_in = std::pow(inlier_ratio, 4);
    if (all_in >= 1.0) return 1;
    if (all_in <= 0.0) return max_iters;
    const double needed = std::log(1.0 - confidence) / std::log(1.0 - all_in);
    return static_cast<int>(std::min<double>(max_iters, std::ceil(needed)));
}

// Hartley's normalisation of the used points: p -> s (p - centre), mean distance sqrt(2).
cv::Matx33d normaliser(const std::vector<cv::Point2f>& points, const std::vector<unsigned char>& use) {
    double cx = 0, cy = 0;
    int n = 0;
    for (std::size_t i = 0; i < points.size(); ++i)
        if (use[i]) cx += points[i].x, cy += points[i].y, ++n;
    cx /= n;
    cy /= n;
    double spread = 0;
    for (std::size_t i = 0; i < points.size(); ++i)
        if (use[i]) spread += std::hypot(points[i].x - cx, points[i].y - cy);
    const double s = spread > 0 ? std::sqrt(2.0) * n / spread : 1.0;
    return {s, 0, -s * cx, 0, s, -s * cy, 0, 0, 1};
}

}  // namespace

std::optional<cv::Matx33d> homography_from_4(const cv::Point2d from[4], const cv::Point2d to[4]) {
    if (!orientation_kept(from, to)) return std::nullopt;
    double a[8][8] = {};
    double b[8];
    for (int i = 0; i < 4; ++i) {
        const double x = from[i].x, y = from[i].y, u = to[i].x, v = to[i].y;
        double* ru = a[2 * i];
        double* rv = a[2 * i + 1];
        ru[0] = x, ru[1] = y, ru[2] = 1, ru[6] = -x * u, ru[7] = -y * u;
        rv[3] = x, rv[4] = y, rv[5] = 1, rv[6] = -x * v, rv[7] = -y * v;
        b[2 * i] = u;
        b[2 * i + 1] = v;
    }
    if (!solve_in_place<8>(a, b)) return std::nullopt;
    return cv::Matx33d(b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7], 1.0);
}

std::optional<cv::Matx33d> homography_least_squares(const std::vector<cv::Point2f>& from,
                                                    const std::vector<cv::Point2f>& to,
                                                    const std::vector<unsigned char>& use) {
    if (std::count(use.begin(), use.end(), 1) < 4) return std::nullopt;
    const cv::Matx33d nf = normaliser(from, use), nt = normaliser(to, use);
    cv::Matx<double, 9, 9> ata = cv::Matx<double, 9, 9>::zeros();
    for (std::size_t i = 0; i < from.size(); ++i) {
        if (!use[i]) continue;
        const double x = nf(0, 0) * from[i].x + nf(0, 2), y = nf(1, 1) * from[i].y + nf(1, 2);
        const double u = nt(0, 0) * to[i].x + nt(0, 2), v = nt(1, 1) * to[i].y + nt(1, 2);
        const double ru[9] = {x, y, 1, 0, 0, 0, -x * u, -y * u, -u};
        const double rv[9] = {0, 0, 0, x, y, 1, -x * v, -y * v, -v};
        for (int r = 0; r < 9; ++r)
            for (int c = r; c < 9; ++c) ata(r, c) += ru[r] * ru[c] + rv[r] * rv[c];
    }
    for (int r = 0; r < 9; ++r)
        for (int c = 0; c < r; ++c) ata(r, c) = ata(c, r);
    cv::Matx<double, 9, 1> values;
    cv::Matx<double, 9, 9> vectors;
    if (!cv::eigen(ata, values, vectors)) return std::nullopt;
    const cv::Matx33d normalised(vectors(8, 0), vectors(8, 1), vectors(8, 2), vectors(8, 3), vectors(8, 4),
                                 vectors(8, 5), vectors(8, 6), vectors(8, 7), vectors(8, 8));
    cv::Matx33d h = nt.inv() * normalised * nf;
    if (std::abs(h(2, 2)) < 1e-12) return std::nullopt;
    return h * (1.0 / h(2, 2));
}

std::optional<HomographyFit> fit_homography_ransac_dlt(const std::vector<cv::Point2f>& from,
                                                       const std::vector<cv::Point2f>& to,
                                                       const RansacDltOptions& options) {
    const int n = static_cast<int>(from.size());
    if (n < 4 || to.size() != from.size()) return std::nullopt;
    const double threshold_sq = options.threshold_px * options.threshold_px;
    Sampler sampler(kSamplerSeed);
    std::vector<unsigned char> scratch, best_inlier;
    std::optional<cv::Matx33d> best;
    int best_count = 0, needed = options.max_iters;
    for (int drawn = 0; drawn < needed; ++drawn) {
        int pick[4];
        for (int k = 0; k < 4; ++k) {
            do pick[k] = sampler.below(n);
            while (std::find(pick, pick + k, pick[k]) != pick + k);
        }
        const cv::Point2d f[4] = {from[pick[0]], from[pick[1]], from[pick[2]], from[pick[3]]};
        const cv::Point2d t[4] = {to[pick[0]], to[pick[1]], to[pick[2]], to[pick[3]]};
        const std::optional<cv::Matx33d> h = homography_from_4(f, t);
        if (!h) continue;
        const int count = mark_inliers(*h, from, to, threshold_sq, scratch);
        if (count <= best_count) continue;
        best = h;
        best_count = count;
        best_inlier.swap(scratch);
        needed = std::min(needed, samples_needed(static_cast<double>(count) / n, options.confidence, options.max_iters));
    }
    if (!best || best_count < 4) return std::nullopt;
    // Refit on the consensus while the refit's own inliers grow (at most twice).
    HomographyFit fit{*best, best_inlier};
    for (int round = 0; round < 2; ++round) {
        const std::optional<cv::Matx33d> refit = homography_least_squares(from, to, fit.inlier);
        if (!refit) break;
        const int count = mark_inliers(*refit, from, to, threshold_sq, scratch);
        if (count < best_count) break;
        const bool grew = count > best_count;
        fit.h = *refit;
        fit.inlier.swap(scratch);
        best_count = count;
        if (!grew) break;
    }
    return fit;
}

}  // namespace refdet
