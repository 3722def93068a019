// Unit tests of the pipeline's building blocks against known answers: DBSCAN (a
// hand-made layout, grid index == brute force, the library's per-frame eps), the
// assignment (hand-made matrices, and == exhaustive search), the significance test
// (closed forms), the homography chain (composition, LMedS, RANSAC and our RANSAC-DLT estimation with outliers, the 4-point and least-squares fits), the reduced motion image,
// the box tests before inflation, the motion sum's saturation, the FAST threshold, the LK levels by frame size, the
// window length, the Kalman step after skipped frames, the track timeout, the library's corner order, LK matches outside the
// frame, integer boxes, which observations start tracks, the symmetry test on level views, the presets,
// and the stage strategies each enumeration value picks at construction. Exit status 0 = all passed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numeric>
#include <opencv2/calib3d.hpp>
#include <string>
#include <vector>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "dbscan.hpp"
#include "ego_motion.hpp"
#include "feature_tracker.hpp"
#include "geometry.hpp"
#include "homography_fit.hpp"
#include "gesture_classifier.hpp"
#include "hungarian.hpp"
#include "motion_image.hpp"
#include "sparse_motion.hpp"
#include "params.hpp"
#include "periodicity.hpp"
#include "pipeline.hpp"
#include "salient_detector.hpp"
#include "track_bank.hpp"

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

// True when building (or validating) throws ConfigError.
bool throws_config_error(const std::function<void()>& build) {
    try {
        build();
    } catch (const ConfigError&) {
        return true;
    }
    return false;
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

// The largest distance, over a grid across a 640x480 frame, between where `estimated` and
// `truth` (both frame t -> frame t-1) map a point.
double worst_mapping_error(const cv::Matx33d& estimated, const cv::Matx33d& truth) {
    double worst = 0;
    for (double x = 0; x <= 640; x += 64)
        for (double y = 0; y <= 480; y += 48)
            worst = std::max(worst, cv::norm(apply_homography(estimated, cv::Point2d(x, y)) -
                                             apply_homography(truth, cv::Point2d(x, y))));
    return worst;
}

int count_inliers(const EgoMotion& motion) {
    return static_cast<int>(std::count_if(motion.inlier.begin(), motion.inlier.end(), [](unsigned char v) { return v != 0; }));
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
    params.homography_max_shift = 0.25;  // our plausibility check (wavebench); off in the paper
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
    const double worst = worst_mapping_error(est->t_to_prev, a);
    check(worst < 0.5, "homography within 0.5 px over the frame (" + std::to_string(worst) + ")");
    const int inliers = count_inliers(*est);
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
    const Params paper;
    check(EgoMotionEstimator(paper).estimate(jump, cv::Size(640, 480), failure).has_value(),
          "the paper has no plausibility check: the same motion is accepted");

    FeatureMatches few;
    few.cur.assign(m.cur.begin(), m.cur.begin() + 10);
    few.prev.assign(m.prev.begin(), m.prev.begin() + 10);
    check(!estimator.estimate(few, cv::Size(640, 480), failure).has_value() &&
              failure.find("10 feature matches, not more than min_matches 10") != std::string::npos,
          "matches must exceed min_matches (paper): 10 fail with a reason");
    few.cur.push_back(m.cur[10]);
    few.prev.push_back(m.prev[10]);
    check(estimator.estimate(few, cv::Size(640, 480), failure).has_value(), "11 matches exceed min_matches 10");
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


void test_rescaled_eps() {
    // L1 distances 1, 1, 2: eps_eff = (2 - 1) * 0.2 + 1 = 1.2. L2: 1, 1, sqrt(2).
    const std::vector<cv::Point2d> tri = {{0, 0}, {1, 0}, {0, 1}};
    check(std::abs(rescaled_eps(tri, 0.2, Metric::L1) - 1.2) < 1e-12, "rescaled eps, L1 known answer");
    check(std::abs(rescaled_eps(tri, 0.2, Metric::L2) - (1 + 0.2 * (std::sqrt(2.0) - 1))) < 1e-12,
          "rescaled eps, L2 known answer");
    check(rescaled_eps({{3, 4}}, 0.2, Metric::L1) == 0.2, "rescaled eps, one point: unchanged");
    // Relative to the spread: the same layout 10x larger gets a 10x larger eps, so the same
    // labels; a fixed eps would not.
    std::vector<cv::Point2d> pts, big;
    for (int i = 0; i < 5; ++i) pts.emplace_back(0.01 * i, 0);      // a tight group
    for (int i = 0; i < 5; ++i) pts.emplace_back(1 + 0.01 * i, 1);  // and another
    for (const auto& p : pts) big.emplace_back(10 * p.x, 10 * p.y);
    check(std::abs(rescaled_eps(big, 0.2, Metric::L1) - 10 * rescaled_eps(pts, 0.2, Metric::L1)) < 1e-9,
          "rescaled eps scales with the points");
    DbscanOptions o;
    o.metric = Metric::L1;
    o.min_points = 3;
    o.eps = rescaled_eps(pts, 0.2, Metric::L1);
    const auto small_labels = dbscan(pts, o);
    o.eps = rescaled_eps(big, 0.2, Metric::L1);
    check(dbscan(big, o) == small_labels && small_labels == std::vector<int>({0, 0, 0, 0, 0, 1, 1, 1, 1, 1}),
          "rescaled eps: two groups at either scale");
    o.eps = 0.05;  // fixed: clusters the small layout, not the same layout 10x larger
    check(dbscan(pts, o) == small_labels && dbscan(big, o) == std::vector<int>(10, kNoise),
          "fixed eps: two groups, then all noise at 10x");
}

// A 320x240 motion image D = 200 inside x in [40, 160), y in [30, 210), 0 elsewhere.
void make_block_motion(MotionImage& d) {
    const cv::Mat prev = cv::Mat::zeros(240, 320, CV_8U);
    cv::Mat cur = prev.clone();
    cur(cv::Rect(40, 30, 120, 180)).setTo(200);
    d.update(cur, prev, cv::Matx33d::eye());
}

void test_box_tests_before_inflation() {
    Params p;  // the library's ROI rules
    p.box_size_test = "sides";
    p.box_inflate_w = 0.75;
    p.box_inflate_h = 0.5;
    MotionImage d(p, true);
    make_block_motion(d);
    check(d.mean_in(Box{40, 30, 160, 210}) == 200.0, "block motion image");
    const SalientDetector salient(p, false);
    const EgoMotion still;
    const cv::Size frame(320, 240);
    // 4 px wide: rejected, although the inflated box (7 px) would pass.
    check(!salient.observe(Box{50, 40, 54, 60}, still, d, frame), "too narrow before inflation: rejected");
    // 95x150 passes; inflated it is 166 px wide (then clipped to the frame): still kept.
    const auto wide = salient.observe(Box{50, 40, 145, 190}, still, d, frame);
    check(wide.has_value() && wide->box.x1 - wide->box.x0 > 100, "fits before inflation: kept and inflated");
    // 30x50 inside the block: inflated by 75 % / 50 %, centred; D_avg of the box as fitted.
    p.box_min_mean_motion = 150;  // the inflated box's mean (76) would fail it
    const auto kept = salient.observe(Box{45, 35, 75, 85}, still, d, frame);
    check(kept.has_value() && kept->mean_motion == 200.0, "mean motion tested on the box before inflation");
    check(kept && std::abs(kept->box.x0 - 33.75) < 1e-9 && std::abs(kept->box.x1 - 86.25) < 1e-9 &&
              std::abs(kept->box.y0 - 22.5) < 1e-9 && std::abs(kept->box.y1 - 97.5) < 1e-9,
          "inflated 75 % in width, 50 % in height, centred");
    p.box_min_mean_motion = 0.01;
    p.box_size_test = "area";  // the paper's reading: 4x20 = 80 px >= 5x10; chosen when the stage is built
    const SalientDetector area(p, false);
    check(area.observe(Box{50, 40, 54, 60}, still, d, frame).has_value(), "area test keeps 4x20");
}

void test_motion_sum_saturation() {
    // Three diffs of 100: the mean is 100 with a 16-bit sum; the library's CV_8S sum
    // saturates at 127, so D = round(127 / 3) = 42.
    for (const char* mode : {"16bit", "8bit_signed"}) {
        Params p;
        p.motion_accumulation = mode;
        MotionImage d(p, true);
        const cv::Mat prev = cv::Mat::zeros(60, 80, CV_8U);
        cv::Mat cur = prev.clone();
        cur(cv::Rect(10, 10, 20, 20)).setTo(100);
        for (int i = 0; i < 3; ++i) d.update(cur, prev, cv::Matx33d::eye());
        const double expected = std::string(mode) == "16bit" ? 100.0 : 42.0;
        check(d.at(cv::Point2d(15, 15)) == expected, std::string("motion sum, ") + mode);
    }
}

void test_fast_threshold() {
    // Low-contrast texture: FAST at 30 finds few corners, far fewer than max_features / 2.
    cv::Mat img(240, 320, CV_8U);
    cv::RNG rng(7);
    rng.fill(img, cv::RNG::UNIFORM, 100, 156);
    cv::GaussianBlur(img, img, cv::Size(3, 3), 0);
    std::vector<cv::KeyPoint> at30;
    cv::FAST(img, at30, 30, true);
    const Params paper;
    check(paper.fast_threshold == 30 && paper.fast_min_threshold == 0, "paper defaults: FAST 30, not adapted");
    check(static_cast<int>(at30.size()) < paper.max_features / 4, "test image has few FAST-30 corners (" +
          std::to_string(at30.size()) + ")");
    auto corners_tracked = [&img](const Params& p) {
        FeatureTracker tracker(p, true);
        tracker.track(img);
        return static_cast<int>(tracker.track(img).cur.size());  // the same frame: all corners match
    };
    const int fixed = corners_tracked(paper);
    check(fixed <= static_cast<int>(at30.size()) && fixed >= 0.9 * at30.size(),
          "paper: one pass at 30 (" + std::to_string(fixed) + " of " + std::to_string(at30.size()) + ")");
    Params adaptive = paper;
    adaptive.fast_min_threshold = 5;
    const int more = corners_tracked(adaptive);
    check(more >= 0.9 * paper.max_features / 2, "adaptive: halved until max_features / 2 (" +
          std::to_string(more) + ")");
}

void test_corner_budget_by_frame_size() {
    Params p;
    check(corner_budget(p, cv::Size(160, 120)) == 500 && corner_budget(p, cv::Size(640, 480)) == 500,
          "corner budget: max_features at any size by default (paper)");
    p.max_features_per_kpx = 13;
    check(corner_budget(p, cv::Size(160, 120)) == 250 && corner_budget(p, cv::Size(640, 480)) == 500 &&
              corner_budget(p, cv::Size(16, 12)) == 4,
          "corner budget: 13 per 1000 px rounded, at most max_features, at least 4");
    cv::Mat img(120, 160, CV_8U);
    cv::RNG rng(3);
    rng.fill(img, cv::RNG::UNIFORM, 0, 256);
    p.fast_min_threshold = 5;
    FeatureTracker tracker(p, true);
    tracker.track(img);
    const int tracked = static_cast<int>(tracker.track(img).cur.size());
    check(tracked == 250, "corner budget: a noisy 160x120 frame keeps 250 corners (" + std::to_string(tracked) + ")");
}

void test_lk_levels_by_frame_size() {
    Params p;
    p.lk_levels = 2;
    check(lk_levels_for(p, cv::Size(160, 120)) == 2, "LK levels: lk_levels at any size by default (paper)");
    p.lk_min_top_width = 60;
    check(lk_levels_for(p, cv::Size(160, 120)) == 1 && lk_levels_for(p, cv::Size(640, 480)) == 2 &&
              lk_levels_for(p, cv::Size(240, 180)) == 2 && lk_levels_for(p, cv::Size(50, 40)) == 0,
          "LK levels: fewer only where the top level would be under 60 px wide");
    Params bad;
    bad.lk_min_top_width = -1;
    check(throws_config_error([&bad] { bad.validate("test"); }), "lk_min_top_width refuses -1");
}

void test_one_fast_pass_gives_the_halving_corners() {
    // Textures of falling contrast, so the halving stops at 30, 15, 7 and the floor 5 in turn
    // (250 corners wanted; FAST finds 525 at 30, 268 at 15, 327 at 7, 53 at 5);
    // the fast path (one FAST pass at the last frame's stop, then at the floor if the halving
    // goes lower) must keep the same corners in the same order.
    Params p;
    p.fast_min_threshold = 5;
    int stops = 0;
    for (int contrast : {200, 80, 40, 20}) {
        cv::Mat img(120, 160, CV_8U);
        cv::RNG rng(11 + contrast);
        rng.fill(img, cv::RNG::UNIFORM, 128 - contrast / 2, 128 + contrast / 2 + 1);
        cv::GaussianBlur(img, img, cv::Size(3, 3), 0);
        cv::Mat shifted;
        cv::warpAffine(img, shifted, cv::Matx23d(1, 0, 0.7, 0, 1, -0.4), img.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
        FeatureTracker fast(p, true), reference(p, false);
        fast.track(img);
        reference.track(img);
        const FeatureMatches a = fast.track(shifted), b = reference.track(shifted);
        bool same = a.prev == b.prev && a.cur == b.cur;
        // Starting from every other texture's stop (the fast path passes FAST at the last
        // frame's stop first), the corners are the same again.
        for (int before : {200, 80, 40, 20}) {
            cv::Mat other(120, 160, CV_8U);
            cv::RNG other_rng(11 + before);
            other_rng.fill(other, cv::RNG::UNIFORM, 128 - before / 2, 128 + before / 2 + 1);
            cv::GaussianBlur(other, other, cv::Size(3, 3), 0);
            FeatureTracker primed(p, true), primed_reference(p, false);
            primed.track(other);
            primed_reference.track(other);
            const FeatureMatches c = primed.track(img), d = primed_reference.track(img);
            const FeatureMatches e = primed.track(shifted), f = primed_reference.track(shifted);
            same = same && c.cur == d.cur && e.prev == f.prev && e.cur == f.cur;
        }
        check(same && !a.prev.empty(), "one FAST pass = the halving's passes, contrast " + std::to_string(contrast) +
              " (" + std::to_string(a.prev.size()) + " vs " + std::to_string(b.prev.size()) + " corners)");
        stops += same;
    }
    check(stops == 4, "one FAST pass: all four textures agree");
}

void test_window_length() {
    Params p;
    check(Pipeline(p, 30.0, {}).window() == 120 && Pipeline(p, 25.0, {}).window() == 100,
          "window: 4 s x fps (paper)");
    p.history_frames = 100;
    check(Pipeline(p, 30.0, {}).window() == 100 && Pipeline(p, 12.5, {}).window() == 100,
          "window: a fixed frame count whatever the fps (library)");
}

void test_kalman_step_after_skipped_frames() {
    Params p;
    check(kalman_step_seconds(p, 25.0, 1) == 1.0 / 25 && kalman_step_seconds(p, 25.0, 4) == 4 * (1.0 / 25),
          "kalman step: 1/fps per frame, skipped frames included (paper)");
    p.kalman_frame_seconds = 0.002;
    check(kalman_step_seconds(p, 25.0, 3) == 3 * 0.002, "kalman step: kalman_frame_seconds per frame");
    p.kalman_skipped_frame_seconds = 0.0003;
    check(std::abs(kalman_step_seconds(p, 25.0, 1) - 0.002) < 1e-15 &&
              std::abs(kalman_step_seconds(p, 25.0, 101) - (0.002 + 100 * 0.0003)) < 1e-15,
          "kalman step: a processed frame's step plus kalman_skipped_frame_seconds per skipped frame (library)");
    Params q;
    apply_preset(q, "original");
    Params r;
    apply_preset(r, "original_pelican");
    check(q.kalman_skipped_frame_seconds == 0.0003 && r.kalman_skipped_frame_seconds < 0,
          "original: 0.3 ms per failed frame; original_pelican (live camera): a whole step");
}

void test_timeout_on_frames_without_observations() {
    for (bool every_frame : {true, false}) {
        Params p;
        p.track_timeout_frames = 2;
        p.timeout_every_frame = every_frame;
        MotionImage d(p, true);
        make_block_motion(d);
        TrackBank bank(p, 100);
        const cv::Matx33d still = cv::Matx33d::eye();
        bank.update({{Box{50, 40, 80, 90}, 200}}, still, 0.04, d);
        for (int i = 0; i < 5; ++i) bank.update({}, still, 0.04, d);
        const size_t after_empty = bank.tracks().size();
        bank.update({{Box{250, 150, 280, 200}, 200}}, still, 0.04, d);  // too far to match
        const std::string tag = every_frame ? "every frame" : "library";
        check(after_empty == (every_frame ? 0u : 1u), "timeout (" + tag + ") over frames without observations");
        check(bank.tracks().size() == 1 && bank.tracks()[0].id == 2, "timeout (" + tag + ") on a frame with one");
    }
}

void test_corner_order_library() {
    // Textured noise: FAST finds far more corners than max_features, with tied responses.
    cv::Mat img(120, 160, CV_8U);
    cv::RNG rng(3);
    rng.fill(img, cv::RNG::UNIFORM, 0, 256);
    std::vector<cv::KeyPoint> fast;
    cv::FAST(img, fast, 30, true);
    Params p;
    p.max_features = 100;
    p.corner_order = "library";
    check(static_cast<int>(fast.size()) > p.max_features, "corner test image has > 100 FAST corners");
    // Tracking a frame into itself returns the previous frame's corners, in their order.
    const auto corners_of = [&img](const Params& q) {
        FeatureTracker tracker(q, true);
        tracker.track(img);
        return tracker.track(img).prev;
    };
    std::vector<cv::KeyPoint> sorted = fast;
    std::sort(sorted.begin(), sorted.end(),
              [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
    const std::vector<cv::Point2f> library = corners_of(p);
    bool same = library.size() == 100u;
    for (size_t i = 0; same && i < library.size(); ++i) same = library[i] == sorted[i].pt;
    check(same, "corner_order library: std::sort by response of FAST's output, first 100");
    p.max_features = static_cast<int>(fast.size()) + 1;
    const std::vector<cv::Point2f> all = corners_of(p);
    same = all.size() == fast.size();
    for (size_t i = 0; same && i < all.size(); ++i) same = all[i] == fast[i].pt;
    check(same, "corner_order library: FAST's own order when there are not too many");
    Params ours;
    ours.max_features = 100;
    const std::vector<cv::Point2f> strongest = corners_of(ours);
    check(strongest.size() == 100u && strongest != library, "corner_order strongest: ties ordered by position instead");
}

void test_lk_keep_outside() {
    // A textured frame, then the same shifted 6 px left: corners within 6 px of the left
    // edge move outside it, and LK still reports most of them found.
    cv::Mat img(120, 160, CV_8U);
    cv::RNG rng(5);
    rng.fill(img, cv::RNG::UNIFORM, 0, 256);
    cv::GaussianBlur(img, img, cv::Size(3, 3), 0);
    cv::Mat shifted;
    const cv::Matx23d left(1, 0, -6, 0, 1, 0);
    cv::warpAffine(img, shifted, left, img.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
    const auto matches_of = [&](bool keep) {
        Params p;
        p.max_features = 2000;
        p.lk_keep_outside = keep;
        FeatureTracker tracker(p, true);
        tracker.track(img);
        return tracker.track(shifted);
    };
    const FeatureMatches dropped = matches_of(false), kept = matches_of(true);
    const auto outside = [](const FeatureMatches& m) {
        return std::count_if(m.cur.begin(), m.cur.end(), [](const cv::Point2f& q) { return q.x < 0; });
    };
    check(outside(dropped) == 0, "lk_keep_outside false: no match outside the frame");
    check(outside(kept) > 0 && kept.cur.size() == dropped.cur.size() + outside(kept),
          "lk_keep_outside true: the same matches plus those outside the frame");
}

void test_integer_geometry() {
    Params p;
    p.box_size_test = "sides";
    p.box_inflate_w = 0.75;
    p.box_inflate_h = 0.5;
    p.integer_geometry = true;
    MotionImage d(p, true);
    make_block_motion(d);
    const SalientDetector salient(p, false);
    const EgoMotion still;
    const cv::Size frame(320, 240);
    // 30x50 at (45, 35): x = int(45 - 0.375 * 30) = 33, w = int(30 * 1.75) = 52, y = 22, h = 75.
    const auto kept = salient.observe(Box{45, 35, 75, 85}, still, d, frame);
    check(kept && kept->box.x0 == 33 && kept->box.y0 == 22 && kept->box.x1 == 85 && kept->box.y1 == 97,
          "integer_geometry: inflation truncated as cv::Rect's");
    // In a 70x80 frame: x = int(45 - 7.5) = 37, x + w = 37 + 35 = 72 -> 70; y = 25, y + h = 85 -> 80.
    const auto corner = salient.observe(Box{45, 35, 65, 75}, still, d, cv::Size(70, 80));
    check(corner && corner->box.x0 == 37 && corner->box.y0 == 25 && corner->box.x1 == 70 && corner->box.y1 == 80,
          "integer_geometry: inflated box clamped to the frame");
    // A track's box: the state's x, y, w, h truncated, then clamped to the frame.
    p.kalman_model = "velocity";
    p.kalman_anchor = "top_left";
    TrackBank bank(p, 100);
    bank.update({{Box{300.5, 200.7, 330.9, 250.2}, 200}}, cv::Matx33d::eye(), 0.002, d);
    const Box b = bank.box_of(bank.tracks()[0]);
    check(b.x0 == 300 && b.y0 == 200 && b.x1 == 320 && b.y1 == 240, "integer_geometry: track box truncated, clamped");
}

void test_new_tracks_outside_gate() {
    for (const char* policy : {"unmatched", "outside_gate"}) {
        Params p;
        p.new_tracks = policy;
        MotionImage d(p, true);
        make_block_motion(d);
        TrackBank bank(p, 100);
        const cv::Matx33d still = cv::Matx33d::eye();
        bank.update({{Box{50, 40, 80, 90}, 200}}, still, 0.04, d);
        // Two observations within the gate of the one track, one far outside it.
        bank.update({{Box{52, 40, 82, 90}, 200}, {Box{70, 40, 100, 90}, 200}, {Box{250, 150, 280, 200}, 200}},
                    still, 0.04, d);
        const bool library = std::string(policy) == "outside_gate";
        check(bank.tracks().size() == (library ? 2u : 3u),
              std::string("new_tracks ") + policy + ": " + std::to_string(bank.tracks().size()) + " tracks");
        check(bank.tracks()[0].misses == 0, std::string("new_tracks ") + policy + ": the track is matched");
    }
}

// The left/right symmetry test on a synthetic track: a 1 Hz mean-motion signal over a full
// 4 s window at 25 fps, still (identity homographies, constant centre). Halves in phase
// (both arms together): correlation 1, the signal. Halves in antiphase (boxing's alternation):
// -1, rejected with the reason, but only on a level view (no pitch, or <= 30 degrees down).
void test_symmetry_on_level_views() {
    Params p;
    apply_preset(p, "wavebench");
    p.signal_min_frames = 0;
    const double fps = 25;
    const int n = 100;
    HomographyRing ring(n);
    Track together, apart;
    for (int i = 0; i < n; ++i) {
        ring.push(cv::Matx33d::eye());
        const double s = 10 + 5 * std::sin(2 * CV_PI * 1.0 * i / fps);
        const double a = 10 - 5 * std::sin(2 * CV_PI * 1.0 * i / fps);
        for (Track* t : {&together, &apart}) {
            t->signal.push_back(s);
            t->centres.push_back({50, 50});
            t->left.push_back(s);
        }
        together.right.push_back(s);
        apart.right.push_back(a);
    }
    GestureClassifier c(p, fps, n, false);
    const Box box{40, 30, 60, 70};
    const TrackReport in_phase = c.classify(together, box, ring);
    check(in_phase.periodic && in_phase.symmetry && std::abs(*in_phase.symmetry - 1) < 1e-9 &&
              in_phase.rejected && in_phase.rejected->empty(),
          "symmetry: halves in phase -> correlation 1, the signal");
    const TrackReport ground = c.classify(apart, box, ring);
    check(!ground.periodic && ground.symmetry && std::abs(*ground.symmetry + 1) < 1e-9 && ground.rejected &&
              ground.rejected->find("left/right motion correlation -1.00 < 0.60") != std::string::npos,
          "symmetry: halves in antiphase, no facts -> rejected with the reason");
    FrameFacts level, steep;
    level.altitude_m = 3;
    level.pitch_deg = -12;
    steep.altitude_m = 10;
    steep.pitch_deg = -55;
    p.upper_motion_test = false;  // the synthetic track has no upper/lower series
    check(!c.classify(apart, box, ring, level).periodic, "symmetry: 12 degrees down is a level view, rejected");
    const TrackReport aerial = c.classify(apart, box, ring, steep);
    check(aerial.periodic && !aerial.symmetry && aerial.rejected && aerial.rejected->empty(),
          "symmetry: 55 degrees down, no test, no field");
    p.symmetry_max_depression_deg = 90;
    check(!c.classify(apart, box, ring, steep).periodic, "symmetry: max depression 90 -> tested on every view");
}

// The upper-motion test applies only from a camera looking down at least
// upper_motion_min_depression_deg (wavebench: 30): a periodic, still track whose motion is
// three quarters in its box's lower half is rejected from 55 degrees down, untested from 12.
void test_upper_motion_from_above_only() {
    Params p;
    apply_preset(p, "wavebench");
    p.signal_min_frames = 0;
    p.symmetry_test = false;
    const double fps = 25;
    const int n = 100;
    HomographyRing ring(n);
    Track legs;
    for (int i = 0; i < n; ++i) {
        ring.push(cv::Matx33d::eye());
        const double s = 10 + 5 * std::sin(2 * CV_PI * 1.0 * i / fps);
        legs.signal.push_back(s);
        legs.centres.push_back({50, 50});
        legs.upper.push_back(1);
        legs.lower.push_back(3);
    }
    GestureClassifier c(p, fps, n, false);
    const Box box{40, 30, 60, 70};
    FrameFacts level, steep;
    level.altitude_m = 3;
    level.pitch_deg = -12;
    steep.altitude_m = 10;
    steep.pitch_deg = -55;
    const TrackReport above = c.classify(legs, box, ring, steep);
    check(!above.periodic && above.upper_fraction && std::abs(*above.upper_fraction - 0.25) < 1e-9,
          "upper motion: 55 degrees down, 0.25 in the upper half -> rejected");
    const TrackReport ahead = c.classify(legs, box, ring, level);
    check(ahead.periodic && !ahead.upper_fraction, "upper motion: 12 degrees down, no test, no field");
    p.upper_motion_min_depression_deg = 0;
    check(!c.classify(legs, box, ring, level).periodic, "upper motion: min depression 0 -> tested at 12 degrees too");
}

void test_presets() {
    Params p;
    apply_preset(p, "original_pelican");
    check(p.max_features == 500 && p.history_frames == 120 && p.member_min_motion == 10 &&
              p.kalman_model == "velocity",
          "original_pelican = original + pelican.ini's features and history");
    Params q;
    apply_preset(q, "paper");
    check(q.dump() == Params().dump(), "paper preset = the defaults");
    bool threw = false;
    try {
        apply_config_text(q, "dbscan_eps = 0.1\npreset = nope\n", "w.cfg");
    } catch (const ConfigError& e) {
        threw = std::string(e.what()).rfind("w.cfg:2: key 'preset': unknown preset 'nope'", 0) == 0;
    }
    check(threw, "unknown included preset names file and line");
}


// Every value validate() accepts for `key` picks the strategy named after it; an unknown value
// is refused by the config, as before, and by the factory when Params are set in code.
void check_choice(const std::string& key, std::string Params::*field, std::initializer_list<const char*> values,
                  const std::function<std::string(const Params&)>& picked) {
    for (const char* value : values) {
        Params p;
        apply_setting(p, key + "=" + value);
        check(picked(p) == value, key + " = " + value + " picks the " + value + " strategy");
    }
    Params p;
    bool refused = false;
    try {
        apply_setting(p, key + "=nope");
    } catch (const ConfigError& e) {
        refused = std::string(e.what()).find("key '" + key + "': must be one of") != std::string::npos;
    }
    check(refused, key + " = nope: refused by the config");
    p.*field = "nope";
    refused = false;
    try {
        picked(p);
    } catch (const ConfigError& e) {
        refused = std::string(e.what()) == "key '" + key + "': unknown value 'nope'";
    }
    check(refused, key + " = nope set in code: refused by the factory");
}

void test_strategies_from_params() {
    check_choice("corner_order", &Params::corner_order, {"strongest", "library"},
                 [](const Params& p) { return make_corner_order(p)->name(); });
    check_choice("motion_accumulation", &Params::motion_accumulation, {"16bit", "8bit_signed"},
                 [](const Params& p) { return make_motion_accumulation(p)->name(); });
    check_choice("dbscan_normalise", &Params::dbscan_normalise, {"minmax", "image"},
                 [](const Params& p) { return make_point_normalisation(p)->name(); });
    check_choice("dbscan_metric", &Params::dbscan_metric, {"l1", "l2"},
                 [](const Params& p) { return dbscan_metric_of(p) == Metric::L1 ? "l1" : "l2"; });
    check_choice("box_size_test", &Params::box_size_test, {"area", "sides"},
                 [](const Params& p) { return make_box_size_test(p)->name(); });
    check_choice("kalman_model", &Params::kalman_model, {"acceleration", "velocity"},
                 [](const Params& p) { return make_kalman_model(p)->name(); });
    check_choice("kalman_anchor", &Params::kalman_anchor, {"centre", "top_left"},
                 [](const Params& p) { return make_kalman_anchor(p)->name(); });
    check_choice("assign_to", &Params::assign_to, {"prediction", "last_box"},
                 [](const Params& p) { return make_assignment_reference(p)->name(); });
    check_choice("new_tracks", &Params::new_tracks, {"unmatched", "outside_gate"},
                 [](const Params& p) { return make_assignment_policy(p)->name(); });
    // The defaults are the paper's strategies.
    const Params paper;
    check(std::string(make_corner_order(paper)->name()) == "strongest" &&
              std::string(make_kalman_model(paper)->name()) == "acceleration" &&
              std::string(make_assignment_policy(paper)->name()) == "unmatched",
          "defaults pick the paper's strategies");
}

// A stage built from an unknown value throws at construction, not on a frame.
void test_stages_refuse_unknown_values() {
    Params a, b, c, d;
    a.corner_order = "nope";
    b.motion_accumulation = "nope";
    c.box_size_test = "nope";
    d.new_tracks = "nope";
    check(throws_config_error([&a] { FeatureTracker(a, true); }), "FeatureTracker refuses corner_order nope");
    check(throws_config_error([&b] { MotionImage(b, true); }), "MotionImage refuses motion_accumulation nope");
    check(throws_config_error([&c] { SalientDetector(c, false); }), "SalientDetector refuses box_size_test nope");
    check(throws_config_error([&d] { TrackBank(d, 100); }), "TrackBank refuses new_tracks nope");
    check(throws_config_error([&d] { Pipeline(d, 25.0, {}); }), "Pipeline refuses new_tracks nope");
    check(!throws_config_error([] { Pipeline(Params(), 25.0, {}); }), "Pipeline builds from the defaults");
}

void test_kalman_strategies() {
    Params p;
    const auto acceleration = make_kalman_model(p);
    p.kalman_model = "velocity";
    const auto velocity = make_kalman_model(p);
    check(acceleration->state_size() == 8 && acceleration->size_index() == 6 && velocity->state_size() == 6 &&
              velocity->size_index() == 4,
          "kalman models: x y vx vy ax ay w h, x y vx vy w h");
    const cv::Mat fa = acceleration->transition(0.5), fv = velocity->transition(0.5);
    check(fa.rows == 8 && fa.at<double>(0, 2) == 0.5 && fa.at<double>(0, 4) == 0.125 && fa.at<double>(2, 4) == 0.5 &&
              fa.at<double>(7, 7) == 1,
          "acceleration transition over 0.5 s");
    check(fv.rows == 6 && fv.at<double>(1, 3) == 0.5 && cv::countNonZero(fv) == 8, "velocity transition over 0.5 s");
    const Box b{10, 20, 30, 60};
    const auto centre = make_kalman_anchor(Params());
    p.kalman_anchor = "top_left";
    const auto top_left = make_kalman_anchor(p);
    const Box from_centre = centre->box(20, 40, 20, 40), from_corner = top_left->box(10, 20, 20, 40);
    check(centre->position(b) == cv::Point2d(20, 40) && top_left->position(b) == cv::Point2d(10, 20),
          "anchors: the box's centre, its top-left corner");
    check(from_centre.x0 == 10 && from_centre.y1 == 60 && from_corner.x0 == 10 && from_corner.y1 == 60,
          "anchors: the box back from its anchor and size");
}

void test_assignment_reference() {
    Params p;
    MotionImage d(p, true);
    make_block_motion(d);
    TrackBank bank(p, 100);
    bank.update({{Box{50, 40, 80, 90}, 200}}, cv::Matx33d::eye(), 0.04, d);
    Track moved = bank.tracks()[0];
    moved.last_box = Box{1, 2, 3, 4};
    const Box predicted = make_assignment_reference(p)->box(bank, moved);
    p.assign_to = "last_box";
    const Box last = make_assignment_reference(p)->box(bank, moved);
    check(predicted.x0 == bank.box_of(moved).x0 && predicted.y1 == bank.box_of(moved).y1,
          "assign_to prediction: the state's box");
    check(last.x0 == 1 && last.y1 == 4, "assign_to last_box: the box after the previous frame");
}

// The assignment policies on hand-made costs (gate 100).
void test_assignment_policies() {
    Params p;
    const auto unmatched = make_assignment_policy(p);
    p.new_tracks = "outside_gate";
    const auto outside_gate = make_assignment_policy(p);
    const std::vector<Fate> all_start(2, Fate::StartsTrack);
    check(unmatched->match({}, 2, 100).fate == all_start && outside_gate->match({}, 2, 100).fate == all_start,
          "no tracks: every observation starts one");
    // One track; observations at 12 (matched), 30 (within the gate, unmatched), 250 (outside it).
    const CostMatrix one = {{12, 30, 250}};
    const Matching u = unmatched->match(one, 3, 100), g = outside_gate->match(one, 3, 100);
    check(u.observation_of_track == std::vector<int>({0}) && g.observation_of_track == std::vector<int>({0}),
          "both policies match the track to its nearest observation");
    check(u.fate == std::vector<Fate>({Fate::Used, Fate::StartsTrack, Fate::StartsTrack}),
          "unmatched: every other observation starts a track");
    check(g.fate == std::vector<Fate>({Fate::Used, Fate::Unused, Fate::StartsTrack}),
          "outside_gate: only the one outside the gate starts a track");
    // Tracks 0 and 1 reach only observation 0; track 2 reaches 1 and 2. The assignment pairs
    // track 1 above the gate (with observation 2): not matched, and the library starts a track.
    const CostMatrix forced = {{10, 200, 200}, {20, 200, 200}, {200, 30, 40}};
    const Matching f = outside_gate->match(forced, 3, 100);
    check(f.observation_of_track == std::vector<int>({0, -1, 1}) &&
              f.fate == std::vector<Fate>({Fate::Used, Fate::Used, Fate::StartsTrack}),
          "outside_gate: an observation paired above the gate starts a track");
}

}  // namespace

// homography_method = ransac (ours, for speed): the same known T as LMedS, from matches with
// 30 % gross outliers, and the same answer on a second call (OpenCV seeds its sampler per call).
void test_homography_ransac() {
    const cv::Matx33d a(1.01, 0.02, 3, -0.01, 0.99, -2, 1e-5, 2e-5, 1);  // T_t^{t-1}
    cv::RNG rng(7);
    FeatureMatches m;
    for (int i = 0; i < 150; ++i) {
        const cv::Point2d cur(rng.uniform(0.0, 640.0), rng.uniform(0.0, 480.0));
        cv::Point2d prev = apply_homography(a, cur) + cv::Point2d(rng.gaussian(0.2), rng.gaussian(0.2));
        if (i % 10 < 3) prev += cv::Point2d(rng.uniform(20.0, 40.0), rng.uniform(-40.0, -20.0));
        m.cur.emplace_back(cur);
        m.prev.emplace_back(prev);
    }
    Params p;
    p.homography_method = "ransac";
    const EgoMotionEstimator ransac(p);
    std::string failure;
    const auto first = ransac.estimate(m, cv::Size(640, 480), failure);
    const auto second = ransac.estimate(m, cv::Size(640, 480), failure);
    check(first.has_value() && second.has_value(), "ransac: homography estimated");
    const double worst = worst_mapping_error(first->t_to_prev, a);
    check(worst < 0.5, "ransac: within 0.5 px over the frame (" + std::to_string(worst) + ")");
    const int inliers = count_inliers(*first);
    check(inliers == 105, "ransac: the 105 true matches are the inliers (" + std::to_string(inliers) + ")");
    check(cv::norm(cv::Mat(first->t_to_prev), cv::Mat(second->t_to_prev), cv::NORM_INF) == 0 &&
              first->inlier == second->inlier, "ransac: the same matches give the same homography");
    p.homography_method = "msac";
    check(throws_config_error([&p] { EgoMotionEstimator{p}; }), "EgoMotionEstimator refuses homography_method msac");

    // ransac_dlt (ours): the same matches through our own sampler, 4-point solve and refit.
    p.homography_method = "ransac_dlt";
    p.homography_ransac_px = 2.0;
    const EgoMotionEstimator dlt(p);
    const auto own = dlt.estimate(m, cv::Size(640, 480), failure);
    const auto again = dlt.estimate(m, cv::Size(640, 480), failure);
    check(own.has_value() && again.has_value(), "ransac_dlt: homography estimated");
    const double own_worst = worst_mapping_error(own->t_to_prev, a);
    check(own_worst < 0.5, "ransac_dlt: within 0.5 px over the frame (" + std::to_string(own_worst) + ")");
    check(count_inliers(*own) == 105, "ransac_dlt: the 105 true matches are the inliers (" +
                                          std::to_string(count_inliers(*own)) + ")");
    check(cv::norm(cv::Mat(own->t_to_prev), cv::Mat(again->t_to_prev), cv::NORM_INF) == 0 && own->inlier == again->inlier,
          "ransac_dlt: the same matches give the same homography");
}

// The pieces of ransac_dlt against known answers.
void test_homography_fit_pieces() {
    const cv::Matx33d a(1.01, 0.02, 3, -0.01, 0.99, -2, 1e-5, 2e-5, 1);
    const cv::Point2d square[4] = {{10, 10}, {300, 20}, {290, 400}, {5, 380}};
    cv::Point2d mapped[4];
    for (int i = 0; i < 4; ++i) mapped[i] = apply_homography(a, square[i]);
    const auto exact = homography_from_4(square, mapped);
    check(exact.has_value() && worst_mapping_error(*exact, a) < 1e-6, "4-point homography: exact on 4 matches");
    const cv::Point2d on_a_line[4] = {{0, 0}, {10, 10}, {20, 20}, {5, 300}};
    check(!homography_from_4(on_a_line, mapped).has_value(), "4-point homography: three on a line is degenerate");
    const cv::Point2d mirrored[4] = {{-10, 10}, {-300, 20}, {-290, 400}, {-5, 380}};
    check(!homography_from_4(square, mirrored).has_value(), "4-point homography: a mirrored sample is refused");

    std::vector<cv::Point2f> from, to;
    cv::RNG rng(5);
    for (int i = 0; i < 40; ++i) {
        const cv::Point2d p(rng.uniform(0.0, 640.0), rng.uniform(0.0, 480.0));
        from.emplace_back(p);
        to.emplace_back(apply_homography(a, p));
    }
    std::vector<unsigned char> use(from.size(), 1);
    const auto fitted = homography_least_squares(from, to, use);
    check(fitted.has_value() && worst_mapping_error(*fitted, a) < 1e-3, "least squares: exact matches give T");
    std::vector<unsigned char> three(from.size(), 0);
    three[0] = three[1] = three[2] = 1;
    check(!homography_least_squares(from, to, three).has_value(), "least squares: 3 matches are too few");
    check(!fit_homography_ransac_dlt({from.begin(), from.begin() + 3}, {to.begin(), to.begin() + 3}, {}).has_value(),
          "ransac_dlt: 3 matches give no homography");
}

// homography_grid_columns and homography_exclude_tracks (ours): 60 ground matches spread over
// the frame follow T; a mover's 150 matches in one 60 x 60 px patch follow T and a 4 px step.
// Plain RANSAC fits the mover; an area-fair sample (one match per 32 px cell) or leaving the
// mover's track box out fits the ground, and calls the mover's matches outliers.
void test_homography_movers() {
    const cv::Matx33d a(1.01, 0.02, 3, -0.01, 0.99, -2, 1e-5, 2e-5, 1);  // T_t^{t-1}
    cv::RNG rng(11);
    FeatureMatches m;
    const auto add = [&m, &a, &rng](double x0, double x1, double y0, double y1, cv::Point2d step) {
        const cv::Point2d cur(rng.uniform(x0, x1), rng.uniform(y0, y1));
        m.cur.emplace_back(cur);
        m.prev.emplace_back(apply_homography(a, cur) + step + cv::Point2d(rng.gaussian(0.1), rng.gaussian(0.1)));
    };
    for (int i = 0; i < 150; ++i) add(300, 360, 200, 260, {4, 0});  // the mover's corners first: the strongest
    for (int i = 0; i < 60; ++i) add(0, 640, 0, 480, {0, 0});
    const Box mover_box{300, 200, 360, 260};  // frame t-1 pixels, as a track's last box
    const auto mover_inliers = [](const EgoMotion& e) {
        return static_cast<int>(std::count(e.inlier.begin(), e.inlier.begin() + 150, 1));
    };
    Params plain;
    plain.homography_method = "ransac";
    plain.homography_ransac_px = 2;
    std::string failure;
    const auto fitted_all = EgoMotionEstimator(plain).estimate(m, cv::Size(640, 480), failure, {mover_box});
    check(fitted_all && worst_mapping_error(fitted_all->t_to_prev, a) > 3, "movers: plain RANSAC follows the mover");

    Params grid = plain;
    grid.homography_grid_columns = 20;
    const auto by_area = EgoMotionEstimator(grid).estimate(m, cv::Size(640, 480), failure);
    check(by_area && worst_mapping_error(by_area->t_to_prev, a) < 0.5,
          "movers: one match per cell fits the ground (" + std::to_string(worst_mapping_error(by_area->t_to_prev, a)) + " px)");
    check(by_area && mover_inliers(*by_area) == 0 && count_inliers(*by_area) == 60,
          "movers: the cells' left-out matches are judged by their reprojection error");

    Params exclude = plain;
    exclude.homography_exclude_tracks = true;
    const auto without_mover = EgoMotionEstimator(exclude).estimate(m, cv::Size(640, 480), failure, {mover_box});
    check(without_mover && worst_mapping_error(without_mover->t_to_prev, a) < 0.5 && mover_inliers(*without_mover) == 0,
          "movers: leaving the track's box out fits the ground");
    const Box everything{-10, -10, 650, 490};
    const auto fallback = EgoMotionEstimator(exclude).estimate(m, cv::Size(640, 480), failure, {everything});
    check(fallback && cv::norm(cv::Mat(fallback->t_to_prev), cv::Mat(fitted_all->t_to_prev), cv::NORM_INF) == 0,
          "movers: a box over every match leaves too few, so all are fitted");
}

// motion_max_width (ours, for speed): D from frames reduced by a power of two, read in frame
// pixels. A bright block moving on a dark frame reads the same mean at 640 px through a
// 320 px D as at full resolution; a frame no wider than the limit is left as it is.
void test_motion_reduced() {
    const auto block_frames = [](int w, int h, cv::Mat& prev, cv::Mat& cur) {
        prev = cv::Mat::zeros(h, w, CV_8U);
        cur = prev.clone();
        cur(cv::Rect(w / 8, h / 8, w / 4, h / 2)).setTo(200);
    };
    cv::Mat prev, cur;
    block_frames(640, 480, prev, cur);
    Params full_p, reduced_p;
    reduced_p.motion_max_width = 320;
    MotionImage full(full_p, true), reduced(reduced_p, true);
    full.update(cur, prev, cv::Matx33d::eye());
    reduced.update(cur, prev, cv::Matx33d::eye());
    check(reduced.image().cols == 320 && reduced.image().rows == 240 && reduced.scale() == cv::Point2d(2, 2) &&
              reduced.frame_size() == cv::Size(640, 480), "640 px frames, limit 320: D is 320x240, read at p / 2");
    const Box block{80, 60, 240, 300}, outside{400, 300, 600, 460};
    check(full.mean_in(block) == 200.0 && reduced.mean_in(block) == 200.0, "block mean 200 at either resolution");
    check(reduced.mean_in(outside) == 0.0 && reduced.at(cv::Point2d(150, 200)) == 200.0 &&
              reduced.at(cv::Point2d(500, 400)) == 0.0, "reduced D read in frame pixels");
    // A camera shift of 8 px (T maps frame t to t-1 pixels) moves the block in D by 4 reduced
    // pixels: the warped frame t matches frame t-1 and nothing moves.
    cv::Mat shifted = cv::Mat::zeros(480, 640, CV_8U);
    cur(cv::Rect(0, 0, 632, 480)).copyTo(shifted(cv::Rect(8, 0, 632, 480)));
    MotionImage still(reduced_p, true);
    still.update(shifted, cur, cv::Matx33d(1, 0, -8, 0, 1, 0, 0, 0, 1));
    check(still.mean_in(Box{16, 0, 624, 480}) < 1.0, "reduced D cancels the camera's motion through the conjugated T");
    // The 5 px blur becomes 3 reduced pixels (about 6 frame pixels): one bright reduced pixel
    // spreads over 3x3 of them at 1/9 of its value, and no further.
    Params blurred_p = reduced_p;
    blurred_p.motion_blur_ksize = 5;
    MotionImage blurred(blurred_p, true);
    cv::Mat dot = cv::Mat::zeros(480, 640, CV_8U), dark = dot.clone();
    dot(cv::Rect(200, 100, 2, 2)).setTo(180);
    blurred.update(dot, dark, cv::Matx33d::eye());
    check(blurred.at(cv::Point2d(200, 100)) == 20.0 && blurred.at(cv::Point2d(202, 102)) == 20.0 &&
              blurred.at(cv::Point2d(204, 100)) == 0.0, "reduced D: the 5 px blur is 3 px at s = 2");
    block_frames(320, 240, prev, cur);
    MotionImage small(reduced_p, true);
    small.update(cur, prev, cv::Matx33d::eye());
    check(small.image().cols == 320 && small.scale() == cv::Point2d(1, 1), "a 320 px frame keeps its resolution");
    Params bad;
    bad.motion_max_width = -1;
    check(throws_config_error([&bad] { bad.validate("test"); }), "motion_max_width must be >= 0");

    // motion_small_stride = 2 (with motion_sparse, on a frame whose statistic takes every
    // pixel): D pixel u is frame pixel 2u. A 1 px line that moves by 2 px keeps its full step
    // at the sampled columns (motion_max_width's area reduction halves it), and the camera
    // shift of 8 px still cancels through T scaled to the sampled pixels.
    Params point_p, area_p = reduced_p;
    point_p.motion_sparse = true;
    point_p.motion_stats_samples = 0;
    point_p.motion_small_stride = 2;
    point_p.motion_threshold_sigmas = area_p.motion_threshold_sigmas = 0;
    cv::Mat line_prev = cv::Mat::zeros(480, 640, CV_8U), line_cur = line_prev.clone();
    line_prev.col(300).setTo(160);
    line_cur.col(302).setTo(160);
    MotionImage point(point_p, true), area(area_p, true);
    point.update(line_cur, line_prev, cv::Matx33d::eye());
    area.update(line_cur, line_prev, cv::Matx33d::eye());
    check(point.image().cols == 320 && point.scale() == cv::Point2d(2, 2) && point.at(cv::Point2d(300, 50)) == 160.0 &&
              point.at(cv::Point2d(302, 50)) == 160.0 && point.at(cv::Point2d(304, 50)) == 0.0 &&
              area.at(cv::Point2d(300, 50)) == 80.0, "point reduction: a 1 px line keeps its full step (area: half)");
    cv::Mat block_prev, block_cur, block_shifted = cv::Mat::zeros(480, 640, CV_8U);
    block_frames(640, 480, block_prev, block_cur);
    block_cur(cv::Rect(0, 0, 632, 480)).copyTo(block_shifted(cv::Rect(8, 0, 632, 480)));
    MotionImage point_still(point_p, true);
    point_still.update(block_shifted, block_cur, cv::Matx33d(1, 0, -8, 0, 1, 0, 0, 0, 1));
    check(point_still.mean_in(Box{16, 0, 624, 480}) < 1.0, "point reduction cancels the camera's motion through T / 2");
    bad = point_p;
    bad.motion_max_width = 320;
    check(throws_config_error([&bad] { bad.validate("test"); }), "motion_small_stride refuses motion_max_width");
    Params sparse_off = point_p;
    sparse_off.motion_sparse = false;
    MotionImage full_without_sparse(sparse_off, true);
    full_without_sparse.update(line_cur, line_prev, cv::Matx33d::eye());
    check(full_without_sparse.image().cols == 640, "motion_small_stride only with motion_sparse");
}

// motion_sparse (ours, for speed): D only where it is read. On a textured scene seen by a
// drifting, rotating camera with a moving block: reading D lazily (at points and over boxes
// in any order) gives exactly the eagerly computed image (the reference path), frame after
// frame; with the statistic over every pixel it is OpenCV's dense D to within one grey level
// (its own rounding), and a stride-4 statistic moves the threshold by little. A frame whose
// statistic needs every pixel keeps the dense D.
void test_motion_sparse() {
    cv::RNG rng(11);
    cv::Mat texture(560, 720, CV_8U);
    rng.fill(texture, cv::RNG::UNIFORM, 0, 256);
    cv::GaussianBlur(texture, texture, cv::Size(7, 7), 0);
    cv::normalize(texture, texture, 0, 255, cv::NORM_MINMAX);
    // Frame k is the texture seen through G_k (frame pixels to texture pixels), a block at 10k px.
    const auto view = [&texture](int k) {
        const double a = 0.004 * k, c = std::cos(a), s = std::sin(a);
        const cv::Matx33d g(c, -s, 30 + 3.0 * k, s, c, 20 + 1.5 * k, 1e-6 * k, 0, 1);
        cv::Mat frame;
        cv::warpPerspective(texture, frame, g, cv::Size(640, 480), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP);
        frame(cv::Rect(100 + 10 * k, 200, 40, 60)).setTo(250);
        return std::make_pair(frame, g);
    };
    Params p;
    p.motion_threshold_sigmas = 3;
    p.motion_blur_ksize = 5;
    p.motion_sparse = true;
    Params dense_p = p;
    dense_p.motion_sparse = false;
    Params strided_p = p;
    strided_p.motion_stats_samples = 19200;  // every 4th pixel of 640x480
    MotionImage lazy(strided_p, true), eager(strided_p, false), dense(dense_p, true);
    MotionImage every_pixel(p, true);  // motion_sparse, but stride 1 on this frame: the dense D
    SparseMotion full_stats(p, true), strided(strided_p, false);
    bool lazy_equals_eager = true, near_dense = true, block_found = true, stride_close = true;
    bool dense_when_every_pixel = true;
    double worst_share_off = 0;
    auto prev = view(0);
    for (int k = 1; k <= 6; ++k) {
        const auto cur = view(k);
        const cv::Matx33d t_to_prev = prev.second.inv() * cur.second;  // frame k -> texture -> frame k-1
        for (MotionImage* d : {&lazy, &eager, &dense, &every_pixel}) d->update(cur.first, prev.first, t_to_prev);
        dense_when_every_pixel = dense_when_every_pixel && cv::countNonZero(every_pixel.image() != dense.image()) == 0;
        full_stats.update(cur.first, prev.first, t_to_prev);
        strided.update(cur.first, prev.first, t_to_prev);
        for (int i = 0; i < 300; ++i) {
            const cv::Point2d q(rng.uniform(-5.0, 645.0), rng.uniform(-5.0, 485.0));
            lazy_equals_eager = lazy_equals_eager && lazy.at(q) == eager.at(q);
            if (i % 10 == 0) {
                const Box b{q.x, q.y, q.x + rng.uniform(1.0, 120.0), q.y + rng.uniform(1.0, 120.0)};
                lazy_equals_eager = lazy_equals_eager && lazy.mean_in(b) == eager.mean_in(b);
            }
        }
        lazy_equals_eager = lazy_equals_eager && cv::countNonZero(lazy.image() != eager.image()) == 0;
        cv::Mat off;
        cv::absdiff(full_stats.image(), dense.image(), off);
        double most = 0;
        cv::minMaxLoc(off, nullptr, &most);
        worst_share_off = std::max(worst_share_off, cv::countNonZero(off) / static_cast<double>(off.total()));
        near_dense = near_dense && most <= 1;
        // The block's old and new places (frame k-1 pixels) against the same area of texture.
        const double on_block = eager.mean_in(Box{88.0 + 10 * k, 200, 145.0 + 10 * k, 260});
        const double on_texture = eager.mean_in(Box{400, 50, 457, 110});
        block_found = block_found && on_block > 20 && on_block > 5 * on_texture;
        lazy_equals_eager = lazy_equals_eager && lazy.mean_in(Box{88.0 + 10 * k, 200, 145.0 + 10 * k, 260}) == on_block;
        const double t1 = full_stats.threshold_of_newest(), t4 = strided.threshold_of_newest();
        stride_close = stride_close && std::abs(t4 - t1) < 0.05 * t1;
        prev = cur;
    }
    check(lazy_equals_eager, "sparse D: read lazily at points and boxes = computed at every pixel");
    check(near_dense && worst_share_off < 0.01, "sparse D = OpenCV's dense D within 1 grey level (" +
          std::to_string(100 * worst_share_off) + " % of pixels differ)");
    check(block_found, "sparse D: the moving block reads as motion");
    check(dense_when_every_pixel, "motion_sparse with every pixel's statistic: the dense D");
    check(stride_close, "stride-4 statistic: threshold within 5 % of every pixel's");
    check(SparseMotion::stats_stride(cv::Size(640, 480), 19200) == 4 &&
              SparseMotion::stats_stride(cv::Size(160, 120), 19200) == 1 &&
              SparseMotion::stats_stride(cv::Size(1280, 720), 19200) == 6 &&
              SparseMotion::stats_stride(cv::Size(640, 480), 0) == 1, "stats stride from the sample count");
    for (const auto& [key, set] : std::vector<std::pair<std::string, std::function<void(Params&)>>>{
             {"motion_max_width", [](Params& q) { q.motion_max_width = 320; }},
             {"even blur", [](Params& q) { q.motion_blur_ksize = 4; }},
             {"negative samples", [](Params& q) { q.motion_stats_samples = -1; }}}) {
        Params bad = p;
        set(bad);
        check(throws_config_error([&bad] { bad.validate("test"); }), "motion_sparse refuses " + key);
    }
}

int main() {
    test_dbscan_known_layout();
    test_dbscan_grid_equals_brute_force();
    test_hungarian();
    test_significance();
    test_homography_chain();
    test_homography_ransac();
    test_homography_fit_pieces();
    test_homography_movers();
    test_motion_reduced();
    test_config_errors();
    test_rescaled_eps();
    test_box_tests_before_inflation();
    test_motion_sum_saturation();
    test_motion_sparse();
    test_fast_threshold();
    test_corner_budget_by_frame_size();
    test_lk_levels_by_frame_size();
    test_one_fast_pass_gives_the_halving_corners();
    test_window_length();
    test_timeout_on_frames_without_observations();
    test_kalman_step_after_skipped_frames();
    test_corner_order_library();
    test_lk_keep_outside();
    test_integer_geometry();
    test_new_tracks_outside_gate();
    test_symmetry_on_level_views();
    test_upper_motion_from_above_only();
    test_presets();
    test_strategies_from_params();
    test_stages_refuse_unknown_values();
    test_kalman_strategies();
    test_assignment_reference();
    test_assignment_policies();
    std::printf("%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
