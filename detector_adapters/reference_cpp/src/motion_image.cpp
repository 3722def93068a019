#include "motion_image.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace refdet {

MotionImage::MotionImage(const Params& params, bool use_integral)
    : params_(params), use_integral_(use_integral) {}

void MotionImage::update(const cv::Mat& grey_t, const cv::Mat& grey_prev, const cv::Matx33d& t_to_prev) {
    cv::Mat diff;
    if (params_.ego_motion) {
        // Start from I^{t-1} and leave it where frame t has no data (BORDER_TRANSPARENT),
        // so the difference is 0 outside the warped frame's footprint.
        cv::Mat warped = grey_prev.clone();
        cv::warpPerspective(grey_t, warped, t_to_prev, grey_prev.size(), cv::INTER_LINEAR,
                            cv::BORDER_TRANSPARENT);
        cv::absdiff(warped, grey_prev, diff);
    } else {
        cv::absdiff(grey_t, grey_prev, diff);
    }
    cv::Scalar mean, stddev;
    cv::meanStdDev(diff, mean, stddev);
    const double threshold = mean[0] + params_.motion_threshold_sigmas * stddev[0];
    cv::threshold(diff, diff, threshold, 0, cv::THRESH_TOZERO);

    history_.push_back(diff);
    if (history_.size() == 1) sum_ = cv::Mat::zeros(diff.size(), CV_16U);
    if (use_integral_) {
        cv::add(sum_, diff, sum_, cv::noArray(), CV_16U);  // running sum of the history
        if (static_cast<int>(history_.size()) > params_.motion_lowpass_frames) {
            cv::subtract(sum_, history_.front(), sum_, cv::noArray(), CV_16U);
            history_.pop_front();
        }
    } else {
        while (static_cast<int>(history_.size()) > params_.motion_lowpass_frames) history_.pop_front();
        sum_ = cv::Mat::zeros(diff.size(), CV_16U);
        for (const auto& d : history_) cv::add(sum_, d, sum_, cv::noArray(), CV_16U);
    }
    mean_of_history();
    if (params_.motion_blur_ksize > 1)
        cv::blur(motion_, motion_, cv::Size(params_.motion_blur_ksize, params_.motion_blur_ksize));
    if (use_integral_) cv::integral(motion_, integral_, CV_32S);
}

void MotionImage::mean_of_history() {
    const double scale = 1.0 / static_cast<double>(history_.size());
    if (params_.motion_accumulation == "16bit") {
        sum_.convertTo(motion_, CV_8U, scale);
        return;
    }
    // 8bit_signed: the library accumulated into CV_8S, so the sum saturates at 127. The
    // diffs are non-negative, so clamping the exact sum once equals saturating every add.
    cv::Mat saturated;
    cv::min(sum_, 127, saturated);
    saturated.convertTo(motion_, CV_8U, scale);
}

double MotionImage::at(const cv::Point2d& p) const {
    const int x = static_cast<int>(std::floor(p.x)), y = static_cast<int>(std::floor(p.y));
    if (x < 0 || y < 0 || x >= motion_.cols || y >= motion_.rows) return 0.0;
    return motion_.at<unsigned char>(y, x);
}

double MotionImage::mean_in(const Box& b) const {
    // Pixel (x, y) is inside when x0 <= x < x1 after rounding the edges to whole pixels.
    const int x0 = std::clamp(static_cast<int>(std::lround(b.x0)), 0, motion_.cols);
    const int x1 = std::clamp(static_cast<int>(std::lround(b.x1)), 0, motion_.cols);
    const int y0 = std::clamp(static_cast<int>(std::lround(b.y0)), 0, motion_.rows);
    const int y1 = std::clamp(static_cast<int>(std::lround(b.y1)), 0, motion_.rows);
    if (x1 <= x0 || y1 <= y0) return 0.0;
    long long sum = 0;
    if (use_integral_) {
        sum = static_cast<long long>(integral_.at<int>(y1, x1)) - integral_.at<int>(y0, x1) -
              integral_.at<int>(y1, x0) + integral_.at<int>(y0, x0);
    } else {
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) sum += motion_.at<unsigned char>(y, x);
    }
    return static_cast<double>(sum) / (static_cast<double>(x1 - x0) * (y1 - y0));
}

}  // namespace refdet
