#include "sparse_motion.hpp"

#include <algorithm>
#include <cmath>

namespace refdet {
namespace {

constexpr int kSubpixelBits = 5;  // sample points rounded to 1/32 px (OpenCV's INTER_BITS)
constexpr int kSubpixel = 1 << kSubpixelBits;
constexpr uint32_t kLastStamp = 255;  // stamps are 8 bits (1-255; 0: never computed), then the caches restart

// OpenCV's BORDER_REFLECT_101 index into [0, n): -1 -> 1, n -> n - 2.
int reflect101(int i, int n) {
    if (n == 1) return 0;
    while (i < 0 || i >= n) i = i < 0 ? -i : 2 * (n - 1) - i;
    return i;
}

// sum / count rounded half to even (cv::Mat::convertTo's cvRound), for sum >= 0, at most 255.
uint8_t rounded_mean(int sum, int count) {
    int q = sum / count;
    const int twice_rest = 2 * (sum - q * count);
    if (twice_rest > count || (twice_rest == count && (q & 1))) ++q;
    return static_cast<uint8_t>(std::min(q, 255));
}

// A cache entry: a value of this frame when its upper 8 bits are the frame's stamp.
uint16_t cache_entry(uint32_t stamp, uint8_t value) { return static_cast<uint16_t>(stamp << 8 | value); }

}  // namespace

SparseMotion::SparseMotion(const Params& params, bool eager)
    : params_(params),
      eager_(eager),
      saturating_sum_(params.motion_accumulation == "8bit_signed"),
      blur_radius_(params.motion_blur_ksize > 1 ? params.motion_blur_ksize / 2 : 0) {}

int SparseMotion::raw_diff(const Diff& d, int x, int y) const {
    const int prev = d.prev.at<uint8_t>(y, x);
    if (!params_.ego_motion) return std::abs(static_cast<int>(d.cur.at<uint8_t>(y, x)) - prev);
    const cv::Matx33d& m = d.prev_to_cur;
    const double w = m(2, 0) * x + m(2, 1) * y + m(2, 2);
    if (w == 0) return 0;
    const double scale = kSubpixel / w;
    const double fx = (m(0, 0) * x + m(0, 1) * y + m(0, 2)) * scale;
    const double fy = (m(1, 0) * x + m(1, 1) * y + m(1, 2)) * scale;
    // Outside [-1, size] frame pixels there is no data; inside, the rounding cannot overflow.
    if (!(fx >= -kSubpixel && fy >= -kSubpixel && fx <= kSubpixel * d.cur.cols && fy <= kSubpixel * d.cur.rows)) return 0;
    const int sx = cvRound(fx), sy = cvRound(fy);
    const int x0 = sx >> kSubpixelBits, y0 = sy >> kSubpixelBits;  // floor division by kSubpixel
    if (x0 < 0 || y0 < 0 || x0 >= d.cur.cols - 1 || y0 >= d.cur.rows - 1) return 0;  // no data
    const int ax = sx & (kSubpixel - 1), ay = sy & (kSubpixel - 1);
    const uint8_t* r0 = d.cur.ptr<uint8_t>(y0) + x0;
    const uint8_t* r1 = d.cur.ptr<uint8_t>(y0 + 1) + x0;
    const int sum = (kSubpixel - ax) * (kSubpixel - ay) * r0[0] + ax * (kSubpixel - ay) * r0[1] +
                    (kSubpixel - ax) * ay * r1[0] + ax * ay * r1[1];
    const int warped = (sum + kSubpixel * kSubpixel / 2) / (kSubpixel * kSubpixel);
    return std::abs(warped - prev);
}

int SparseMotion::kept_diff(Diff& d, int x, int y) const {
    int16_t& cached = d.kept[static_cast<size_t>(y) * d.prev.cols + x];
    if (cached < 0) {
        const int v = raw_diff(d, x, y);
        cached = static_cast<int16_t>(v > d.threshold ? v : 0);  // THRESH_TOZERO
    }
    return cached;
}

int SparseMotion::stats_stride(cv::Size frame, int samples) {
    if (samples <= 0) return 1;
    return std::max(1, static_cast<int>(std::floor(std::sqrt(static_cast<double>(frame.area()) / samples))));
}

double SparseMotion::threshold_for(const Diff& d) const {
    const int s = stats_stride(d.prev.size(), params_.motion_stats_samples);
    double sum = 0, sum_sq = 0;
    long long n = 0;
    for (int y = s / 2; y < d.prev.rows; y += s)
        for (int x = s / 2; x < d.prev.cols; x += s) {
            const double v = raw_diff(d, x, y);
            sum += v;
            sum_sq += v * v;
            ++n;
        }
    const double mean = sum / static_cast<double>(n);
    const double sigma = std::sqrt(std::max(0.0, sum_sq / static_cast<double>(n) - mean * mean));
    return mean + params_.motion_threshold_sigmas * sigma;
}

void SparseMotion::update(const cv::Mat& grey_t, const cv::Mat& grey_prev, const cv::Matx33d& t_to_prev) {
    Diff d;
    d.cur = grey_t;
    d.prev = grey_prev;
    d.prev_to_cur = t_to_prev.inv(cv::DECOMP_LU);
    d.threshold = threshold_for(d);
    while (static_cast<int>(history_.size()) >= params_.motion_lowpass_frames) {
        d.kept.swap(history_.front().kept);  // reuse the oldest's buffer
        history_.pop_front();
    }
    d.kept.assign(static_cast<size_t>(grey_prev.total()), -1);
    history_.push_back(std::move(d));

    if (size_ != grey_prev.size() || frame_stamp_ == kLastStamp) {
        size_ = grey_prev.size();
        mean_.assign(static_cast<size_t>(size_.area()), 0);
        motion_.assign(static_cast<size_t>(size_.area()), 0);
        frame_stamp_ = 0;
    }
    ++frame_stamp_;
    if (eager_) ensure_motion(0, 0, size_.width, size_.height);
}

void SparseMotion::ensure_mean(int x, int y) const {
    uint16_t& entry = mean_[static_cast<size_t>(y) * size_.width + x];
    if (entry >> 8 == frame_stamp_) return;
    int sum = 0;
    for (Diff& d : history_) sum += kept_diff(d, x, y);
    if (saturating_sum_) sum = std::min(sum, 127);  // 8bit_signed
    entry = cache_entry(frame_stamp_, rounded_mean(sum, static_cast<int>(history_.size())));
}

void SparseMotion::ensure_means(int x0, int y0, int x1, int y1) const {
    x0 = std::max(x0, 0), y0 = std::max(y0, 0);
    x1 = std::min(x1, size_.width), y1 = std::min(y1, size_.height);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) ensure_mean(x, y);
}

int SparseMotion::blurred(int x, int y) const {
    const int r = blur_radius_, w = size_.width, h = size_.height;
    int sum = 0;
    if (x >= r && y >= r && x + r < w && y + r < h) {
        for (int dy = -r; dy <= r; ++dy) {
            const uint16_t* row = mean_.data() + static_cast<size_t>(y + dy) * w + x;
            for (int dx = -r; dx <= r; ++dx) sum += row[dx] & 0xFF;
        }
    } else {
        for (int dy = -r; dy <= r; ++dy) {
            const size_t row = static_cast<size_t>(reflect101(y + dy, h)) * w;
            for (int dx = -r; dx <= r; ++dx) sum += mean_[row + reflect101(x + dx, w)] & 0xFF;
        }
    }
    return rounded_mean(sum, (2 * r + 1) * (2 * r + 1));
}

void SparseMotion::ensure_motion(int x0, int y0, int x1, int y1) const {
    x0 = std::max(x0, 0), y0 = std::max(y0, 0);
    x1 = std::min(x1, size_.width), y1 = std::min(y1, size_.height);
    if (x1 <= x0 || y1 <= y0) return;
    const int r = blur_radius_;
    ensure_means(x0 - r, y0 - r, x1 + r, y1 + r);  // reflected reads stay within r of the edge
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            uint16_t& entry = motion_[static_cast<size_t>(y) * size_.width + x];
            if (entry >> 8 != frame_stamp_) entry = cache_entry(frame_stamp_, static_cast<uint8_t>(blurred(x, y)));
        }
}

double SparseMotion::at(const cv::Point2d& p) const {
    const int x = static_cast<int>(std::floor(p.x)), y = static_cast<int>(std::floor(p.y));
    if (history_.empty() || x < 0 || y < 0 || x >= size_.width || y >= size_.height) return 0.0;
    ensure_motion(x, y, x + 1, y + 1);
    return motion_[static_cast<size_t>(y) * size_.width + x] & 0xFF;
}

double SparseMotion::mean_in(const Box& box) const {
    // As MotionImage::mean_in: pixel (x, y) is inside when x0 <= x < x1, edges rounded.
    const int x0 = std::clamp(static_cast<int>(std::lround(box.x0)), 0, size_.width);
    const int x1 = std::clamp(static_cast<int>(std::lround(box.x1)), 0, size_.width);
    const int y0 = std::clamp(static_cast<int>(std::lround(box.y0)), 0, size_.height);
    const int y1 = std::clamp(static_cast<int>(std::lround(box.y1)), 0, size_.height);
    if (history_.empty() || x1 <= x0 || y1 <= y0) return 0.0;
    ensure_motion(x0, y0, x1, y1);
    long long sum = 0;
    for (int y = y0; y < y1; ++y) {
        const uint16_t* row = motion_.data() + static_cast<size_t>(y) * size_.width;
        for (int x = x0; x < x1; ++x) sum += row[x] & 0xFF;
    }
    return static_cast<double>(sum) / (static_cast<double>(x1 - x0) * (y1 - y0));
}

cv::Mat SparseMotion::image() const {
    cv::Mat d(size_, CV_8U, cv::Scalar(0));
    if (history_.empty()) return d;
    ensure_motion(0, 0, size_.width, size_.height);
    std::transform(motion_.begin(), motion_.end(), d.ptr<uint8_t>(), [](uint16_t e) { return static_cast<uint8_t>(e); });
    return d;
}

}  // namespace refdet
