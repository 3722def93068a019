#include "geometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace refdet {

cv::Point2d apply_homography(const cv::Matx33d& h, const cv::Point2d& p) {
    const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
    return {q[0] / q[2], q[1] / q[2]};
}

Box apply_homography(const cv::Matx33d& h, const Box& b) {
    const cv::Point2d corners[4] = {{b.x0, b.y0}, {b.x1, b.y0}, {b.x0, b.y1}, {b.x1, b.y1}};
    Box out{1e300, 1e300, -1e300, -1e300};
    for (const auto& c : corners) {
        const cv::Point2d m = apply_homography(h, c);
        out.x0 = std::min(out.x0, m.x);
        out.y0 = std::min(out.y0, m.y);
        out.x1 = std::max(out.x1, m.x);
        out.y1 = std::max(out.y1, m.y);
    }
    return out;
}

bool is_usable_homography(const cv::Matx33d& h) {
    for (int i = 0; i < 9; ++i)
        if (!std::isfinite(h.val[i])) return false;
    const double det2 = h(0, 0) * h(1, 1) - h(0, 1) * h(1, 0);
    return std::abs(h(2, 2)) > 1e-12 && det2 / (h(2, 2) * h(2, 2)) > 1e-3;
}

void HomographyRing::push(const cv::Matx33d& t_to_prev) {
    ring_.push_back(t_to_prev);
    while (size() > capacity_) ring_.pop_front();
}

cv::Matx33d HomographyRing::chain(int count) const {
    if (count < 0 || count > size()) throw std::out_of_range("HomographyRing::chain");
    cv::Matx33d out = cv::Matx33d::eye();
    // Left-multiply from the newest: out = T_{t-count+1} ... T_t.
    for (int i = size() - count; i < size(); ++i) out = out * ring_[i];
    return out;
}

}  // namespace refdet
