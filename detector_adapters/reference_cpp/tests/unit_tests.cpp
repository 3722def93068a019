// Unit tests of the pipeline's building blocks against known answers: DBSCAN (a
// hand-made layout, and grid index == brute force), the assignment (hand-made matrices,
// and == exhaustive search), the significance test (closed forms) and the homography
// chain (composition and LMedS estimation with outliers). Exit status 0 = all passed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numeric>
#include <opencv2/calib3d.hpp>
#include <string>
#include <vector>

#include "dbscan.hpp"
#include "ego_motion.hpp"
#include "geometry.hpp"
#include "hungarian.hpp"
#include "params.hpp"
#include "periodicity.hpp"

using namespace refdet;

namespace {

int failures = 0;
int checks = 0;

void check(bool ok, const std::string& what) {
    ++checks;
    if (!ok) {
        ++failures;
        std::printf("FAIL: %s\n", what.c_str());
    }
}

void test_dbscan_known_layout() {
    // Two tight groups of 5 and one far point; eps 1.5, minPts 4 (the point included).
    std::vector<cv::Point2d> pts;
    for (int i = 0; i < 5; ++i) pts.emplace_back(i, 0);    // cluster A: x = 0..4
    for (int i = 0; i < 5; ++i) pts.emplace_back(100 + i, 50);  // cluster B
    pts.emplace_back(50, 50);                              // noise
    for (bool grid : {true, false}) {
        DbscanOptions o;
        o.eps = 1.5;
        o.min_points = 3;
        o.use_grid = grid;
        const auto label = dbscan(pts, o);
        const std::vector<int> expected = {0, 0, 0, 0, 0, 1, 1, 1, 1, 1, kNoise};
        check(label == expected, std::string("dbscan known layout, grid=") + (grid ? "1" : "0"));
    }
    // A chain 0,1,2 with minPts 3: the end points are border points of the same cluster;
    // with minPts 4 nothing is core and all are noise.
    std::vector<cv::Point2d> chain = {{0, 0}, {1, 0}, {2, 0}};
    DbscanOptions o;
    o.eps = 1.0;
    o.min_points = 3;
    check(dbscan(chain, o) == std::vector<int>({0, 0, 0}), "dbscan border points join");
    o.min_points = 4;
    check(dbscan(chain, o) == std::vector<int>({kNoise, kNoise, kNoise}), "dbscan all noise");
    // L1 vs L2: (0,0)-(0.6,0.6) is 0.85 in L2 and 1.2 in L1.
    std::vector<cv::Point2d> pair = {{0, 0}, {0.6, 0.6}};
    o.eps = 1.0;
    o.min_points = 2;
    o.metric = Metric::L2;
    check(dbscan(pair, o) == std::vector<int>({0, 0}), "dbscan l2 neighbours");
    o.metric = Metric::L1;
    check(dbscan(pair, o) == std::vector<int>({kNoise, kNoise}), "dbscan l1 not neighbours");
}

void test_dbscan_grid_equals_brute_force() {
    cv::RNG rng(12345);
    for (int trial = 0; trial < 30; ++trial) {
        std::vector<cv::Point2d> pts;
        const int n = 50 + 30 * trial;
        for (int i = 0; i < n; ++i) {
            // Mixture of blobs and uniform background, coordinates in [0, 1).
            if (i % 3 == 0) pts.emplace_back(rng.uniform(0.0, 1.0), rng.uniform(0.0, 1.0));
            else pts.emplace_back(0.3 + 0.4 * (i % 2) + rng.gaussian(0.03), 0.5 + rng.gaussian(0.03));
        }
        for (Metric metric : {Metric::L2, Metric::L1}) {
            DbscanOptions o;
            o.eps = 0.01 + 0.01 * (trial % 7);
            o.min_points = 3 + trial % 8;
            o.metric = metric;
            o.use_grid = true;
            const auto fast = dbscan(pts, o);
            o.use_grid = false;
            check(fast == dbscan(pts, o), "dbscan grid == brute force, trial " + std::to_string(trial));
        }
    }
}

double total_cost(const std::vector<std::vector<double>>& c, const std::vector<int>& assign) {
    double t = 0;
    for (size_t r = 0; r < assign.size(); ++r)
        if (assign[r] >= 0) t += c[r][assign[r]];
    return t;
}

// Minimum total over all maximum matchings by exhaustive search (rows <= cols).
double exhaustive_min(const std::vector<std::vector<double>>& c) {
    const int rows = static_cast<int>(c.size()), cols = static_cast<int>(c[0].size());
    std::vector<int> perm(cols);
    std::iota(perm.begin(), perm.end(), 0);
    double best = 1e300;
    do {
        double t = 0;
        for (int r = 0; r < rows; ++r) t += c[r][perm[r]];
        best = std::min(best, t);
    } while (std::next_permutation(perm.begin(), perm.end()));
    return best;
}

void test_hungarian() {
    // The classic 3x3 example: optimum 0->1, 1->0, 2->2 with total 140 + 250... known:
    const std::vector<std::vector<double>> a = {{4, 1, 3}, {2, 0, 5}, {3, 2, 2}};
    const auto m = hungarian(a);  // optimum: 0->1 (1), 1->0 (2), 2->2 (2) = 5
    check(m == std::vector<int>({1, 0, 2}), "hungarian 3x3 known assignment");
    // More rows than columns: the expensive row is left out.
    const std::vector<std::vector<double>> tall = {{1, 9}, {9, 1}, {5, 5}};
    check(hungarian(tall) == std::vector<int>({0, 1, -1}), "hungarian 3x2 leaves a row free");
    const std::vector<std::vector<double>> wide = {{7, 2, 9}};
    check(hungarian(wide) == std::vector<int>({1}), "hungarian 1x3");
    cv::RNG rng(777);
    for (int trial = 0; trial < 200; ++trial) {
        const int rows = 1 + trial % 5, cols = rows + (trial / 5) % 3;
        std::vector<std::vector<double>> c(rows, std::vector<double>(cols));
        for (auto& row : c)
            for (auto& v : row) v = std::floor(rng.uniform(0.0, 50.0));
        const auto assign = hungarian(c);
        std::vector<int> used;
        for (int col : assign) used.push_back(col);
        std::sort(used.begin(), used.end());
        check(std::adjacent_find(used.begin(), used.end()) == used.end() && used.front() >= 0,
              "hungarian assigns every row a distinct column, trial " + std::to_string(trial));
        check(std::abs(total_cost(c, assign) - exhaustive_min(c)) < 1e-9,
              "hungarian optimal vs exhaustive, trial " + std::to_string(trial));
    }
}

void test_significance() {
    // Fisher first term m (1-g)^(m-1), m = N/2 - 1.
    const int n = 120, m = n / 2 - 1;
    const double g = 0.2;
    check(std::abs(significance_p_value(g, n, SignificanceTest::Fisher) - m * std::pow(0.8, m - 1)) < 1e-15,
          "fisher closed form");
    check(significance_p_value(0.01, n, SignificanceTest::Fisher) == 1.0, "fisher capped at 1");
    check(significance_p_value(1.0, n, SignificanceTest::Fisher) == 0.0, "fisher g = 1");
    const double expected = 1.0 - std::pow(1.0 - std::exp(-(n - 1) * g / 2.0), n / 2);
    check(std::abs(significance_p_value(g, n, SignificanceTest::ExpApprox) - expected) < 1e-15,
          "exp approximation closed form");
    // The 99.5 % critical g for m = 59 solves 59 (1-g)^58 = 0.005: g* = 1 - (0.005/59)^(1/58).
    const double g_star = 1.0 - std::pow(0.005 / m, 1.0 / (m - 1));
    check(std::abs(significance_p_value(g_star, n, SignificanceTest::Fisher) - 0.005) < 1e-12,
          "fisher critical value");

    PeriodicityAnalyser analyser(PeriodicityOptions{});
    // A pure sinusoid on bin k = 8 of N = 120 at 30 fps is 2.0 Hz and highly significant.
    std::vector<double> sine(n);
    for (int i = 0; i < n; ++i) sine[i] = 5.0 + 0.01 * i + std::sin(2 * M_PI * 8 * i / n);
    const PeriodicityResult r = analyser.analyse(sine, 30.0);
    check(r.k == 8 && std::abs(r.frequency_hz - 2.0) < 1e-12, "sinusoid frequency bin");
    check(r.p_value < 1e-6, "sinusoid significant");
    // White noise (fixed seed) is, for this seed, far from significant at 99.5 %.
    cv::RNG rng(4242);
    int significant = 0;
    for (int trial = 0; trial < 200; ++trial) {
        std::vector<double> noise(n);
        for (auto& v : noise) v = rng.gaussian(1.0);
        if (analyser.analyse(noise, 30.0).p_value < 0.005) ++significant;
    }
    check(significant <= 5, "white noise rarely significant (" + std::to_string(significant) + "/200)");
    // Cached and uncached twiddles agree bit for bit.
    PeriodicityOptions uncached;
    uncached.cache_twiddles = false;
    PeriodicityAnalyser slow(uncached);
    const PeriodicityResult s = slow.analyse(sine, 30.0);
    check(s.k == r.k && s.g == r.g && s.p_value == r.p_value, "cached == uncached DFT");
}

void test_homography_chain() {
    const cv::Matx33d a(1.01, 0.02, 3, -0.01, 0.99, -2, 1e-5, 2e-5, 1);  // T_1^0
    const cv::Matx33d b(0.98, -0.03, -1, 0.02, 1.02, 4, -2e-5, 1e-5, 1);  // T_2^1
    const cv::Matx33d c(1.0, 0.0, 5, 0.0, 1.0, 0, 0, 0, 1);               // T_3^2
    HomographyRing ring(3);
    ring.push(cv::Matx33d(2, 0, 0, 0, 2, 0, 0, 0, 1));  // pushed out by capacity 3
    ring.push(a);
    ring.push(b);
    ring.push(c);
    const cv::Point2d p3(40, 30);
    const cv::Point2d by_steps = apply_homography(a, apply_homography(b, apply_homography(c, p3)));
    const cv::Point2d by_chain = apply_homography(ring.chain(3), p3);
    check(cv::norm(by_steps - by_chain) < 1e-9, "chain of 3 == step by step (T_3^0)");
    check(cv::norm(apply_homography(ring.chain(1), p3) - cv::Point2d(45, 30)) < 1e-12, "chain of 1 is T_3^2");
    check(cv::norm(apply_homography(ring.chain(0), p3) - p3) < 1e-12, "chain of 0 is identity");

    // Estimation: matches from a known T with noise and 30 % gross outliers.
    Params params;
    EgoMotionEstimator estimator(params);
    cv::RNG rng(99);
    FeatureMatches m;
    for (int i = 0; i < 300; ++i) {
        const cv::Point2d cur(rng.uniform(0.0, 640.0), rng.uniform(0.0, 480.0));
        cv::Point2d prev = apply_homography(a, cur) + cv::Point2d(rng.gaussian(0.2), rng.gaussian(0.2));
        if (i % 10 < 3) prev += cv::Point2d(rng.uniform(-40.0, 40.0), rng.uniform(-40.0, 40.0));
        m.cur.emplace_back(cur);
        m.prev.emplace_back(prev);
    }
    std::string failure;
    const auto est = estimator.estimate(m, cv::Size(640, 480), failure);
    check(est.has_value(), "homography estimated");
    double worst = 0;
    for (double x = 0; x <= 640; x += 64)
        for (double y = 0; y <= 480; y += 48)
            worst = std::max(worst, cv::norm(apply_homography(est->t_to_prev, cv::Point2d(x, y)) -
                                             apply_homography(a, cv::Point2d(x, y))));
    check(worst < 0.5, "homography within 0.5 px over the frame (" + std::to_string(worst) + ")");
    int inliers = 0;
    for (auto v : est->inlier) inliers += v != 0;
    check(inliers >= 180 && inliers <= 215, "inlier count near 210 (" + std::to_string(inliers) + ")");

    // A consistent but implausible motion (the whole frame shifted by 300 px) is a failure.
    FeatureMatches jump;
    for (const auto& c : m.cur) {
        jump.cur.push_back(c);
        jump.prev.emplace_back(c.x + 300.0f, c.y);
    }
    check(!estimator.estimate(jump, cv::Size(640, 480), failure).has_value() &&
              failure.find("moves a frame corner by more than 0.25 of the diagonal") != std::string::npos,
          "implausible homography fails with a reason");

    FeatureMatches few;
    few.cur.assign(m.cur.begin(), m.cur.begin() + 9);
    few.prev.assign(m.prev.begin(), m.prev.begin() + 9);
    check(!estimator.estimate(few, cv::Size(640, 480), failure).has_value() && failure.find("9 feature matches") != std::string::npos,
          "too few matches fail with a reason");
}

void test_config_errors() {
    Params p;
    bool threw = false;
    try {
        apply_config_text(p, "dbscan_eps = 0.1\n\n  bogus_key = 3\n", "x.cfg");
    } catch (const ConfigError& e) {
        threw = std::string(e.what()).rfind("x.cfg:3: key 'bogus_key': unknown key", 0) == 0;
    }
    check(threw, "unknown key names file, line and key");
    threw = false;
    try {
        apply_config_text(p, "lk_window = wide\n", "y.cfg");
    } catch (const ConfigError& e) {
        threw = std::string(e.what()).rfind("y.cfg:1: key 'lk_window': expected an integer", 0) == 0;
    }
    check(threw, "bad value names file, line and key");
    Params q;
    apply_config_text(q, "# comment\ndbscan_eps = 0.03  # trailing\n", "z.cfg");
    check(q.dbscan_eps == 0.03, "value with trailing comment");
}

}  // namespace

int main() {
    test_dbscan_known_layout();
    test_dbscan_grid_equals_brute_force();
    test_hungarian();
    test_significance();
    test_homography_chain();
    test_config_errors();
    std::printf("%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
