// Boxes, homographies and the ring of inter-frame camera motions.
// Convention: T_t^{t-1} maps a pixel of frame t to the same scene point's pixel in frame
// t-1 (x_{t-1} ~ T_t^{t-1} x_t in homogeneous coordinates).
#pragma once
#include <deque>
#include <opencv2/core.hpp>

namespace refdet {

struct Box {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // pixels, [x_min, y_min, x_max, y_max]
    double width() const { return x1 - x0; }
    double height() const { return y1 - y0; }
    cv::Point2d centre() const { return {(x0 + x1) / 2, (y0 + y1) / 2}; }
};

cv::Point2d apply_homography(const cv::Matx33d& h, const cv::Point2d& p);
// Axis-aligned bounding box of the four mapped corners.
Box apply_homography(const cv::Matx33d& h, const Box& b);
bool is_usable_homography(const cv::Matx33d& h);

// The last `capacity` inter-frame motions, newest last: element i of a full ring is
// T_{t-capacity+1+i}^{t-capacity+i}.
class HomographyRing {
public:
    explicit HomographyRing(int capacity) : capacity_(capacity) {}
    void push(const cv::Matx33d& t_to_prev);
    void clear() { ring_.clear(); }
    int size() const { return static_cast<int>(ring_.size()); }
    // T_t^{t-count} = T_{t-count+1}^{t-count} * ... * T_t^{t-1}: maps frame t (the newest)
    // into frame t-count. Requires count <= size(); count = 0 gives the identity.
    cv::Matx33d chain(int count) const;

private:
    int capacity_;
    std::deque<cv::Matx33d> ring_;
};

}  // namespace refdet
