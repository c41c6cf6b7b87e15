#include "stereoguide/features/edges.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <opencv2/imgproc.hpp>

#include "stereoguide/core/error.hpp"

namespace stereoguide::features {

namespace {

cv::Rect clip(const cv::Rect& r, const cv::Size& size) {
  return r & cv::Rect(0, 0, size.width, size.height);
}

int margin_for(const EdgeOptions& o) {
  return 4 + static_cast<int>(std::ceil(3.0 * o.gaussian_sigma_px));
}

cv::Mat smoothed(const cv::Mat& gray_crop, const EdgeOptions& o) {
  cv::Mat s;
  if (o.gaussian_sigma_px > 0) {
    cv::GaussianBlur(gray_crop, s, cv::Size(0, 0), o.gaussian_sigma_px, o.gaussian_sigma_px,
                     cv::BORDER_REPLICATE);
  } else {
    s = gray_crop;
  }
  return s;
}

double bilinear(const cv::Mat& m, double x, double y) {
  x = std::clamp(x, 0.0, m.cols - 1.000001);
  y = std::clamp(y, 0.0, m.rows - 1.000001);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double ax = x - x0, ay = y - y0;
  const int x1 = std::min(x0 + 1, m.cols - 1), y1 = std::min(y0 + 1, m.rows - 1);
  const float* r0 = m.ptr<float>(y0);
  const float* r1 = m.ptr<float>(y1);
  return (1 - ay) * ((1 - ax) * r0[x0] + ax * r0[x1]) + ay * ((1 - ax) * r1[x0] + ax * r1[x1]);
}

// The edge point at integer pixel (u, v) with unit gradient (nx, ny), moved along the gradient to
// the peak of the parabola through |∇I| at −1, 0, +1 (mm, m0, mp):
// δ = (m₋ − m₊) / (2 (m₋ − 2 m₀ + m₊)), clamped to half a pixel.
EdgePoint parabola_peak_point(double u, double v, double nx, double ny, double mm, double m0,
                              double mp) {
  const double denom = mm - 2 * m0 + mp;
  double delta = 0;
  if (denom < -1e-12) delta = std::clamp(0.5 * (mm - mp) / denom, -0.5, 0.5);
  EdgePoint p;
  p.q_px = {u + delta * nx, v + delta * ny};
  p.gradient_dir = {nx, ny};
  p.gradient_mag = m0;
  return p;
}

}  // namespace

cv::Mat canny_edges_in_region(const cv::Mat& gray, const cv::Rect& region,
                              const EdgeOptions& options) {
  SG_EXPECTS(gray.type() == CV_8UC1);
  cv::Mat out = cv::Mat::zeros(gray.size(), CV_8U);
  const cv::Rect roi = clip(region, gray.size());
  if (roi.empty()) return out;
  const int m = margin_for(options);
  const cv::Rect big =
      clip(cv::Rect(roi.x - m, roi.y - m, roi.width + 2 * m, roi.height + 2 * m), gray.size());
  cv::Mat s = smoothed(gray(big), options);
  cv::Mat e;
  cv::Canny(s, e, options.canny_low, options.canny_high, 3, true);
  const cv::Rect inner(roi.x - big.x, roi.y - big.y, roi.width, roi.height);
  e(inner).copyTo(out(roi));
  return out;
}

namespace {

// Sub-pixel points of the edge pixels inside `roi` from the gradients of the crop `big`.
std::vector<EdgePoint> points_from_gradients(const cv::Mat& edges, const cv::Rect& roi,
                                             const cv::Rect& big, const cv::Mat& gx,
                                             const cv::Mat& gy, const cv::Mat& mag) {
  std::vector<EdgePoint> points;
  for (int v = roi.y; v < roi.y + roi.height; ++v) {
    const unsigned char* row = edges.ptr<unsigned char>(v);
    for (int u = roi.x; u < roi.x + roi.width; ++u) {
      if (!row[u]) continue;
      const int x = u - big.x, y = v - big.y;
      const double dx = gx.at<float>(y, x), dy = gy.at<float>(y, x);
      const double g = std::hypot(dx, dy);
      if (g <= 1e-9) continue;
      const double nx = dx / g, ny = dy / g;
      points.push_back(parabola_peak_point(u, v, nx, ny, bilinear(mag, x - nx, y - ny),
                                           mag.at<float>(y, x), bilinear(mag, x + nx, y + ny)));
    }
  }
  return points;
}

// The same as points_from_gradients with gx = 0.125 dx, gy = 0.125 dy (CV_16S Sobel) and
// mag = |(gx, gy)| in float, evaluated on demand.
std::vector<EdgePoint> points_from_integer_gradients(const cv::Mat& edges, const cv::Rect& roi,
                                                     const cv::Rect& big, const cv::Mat& dx,
                                                     const cv::Mat& dy) {
  auto mag_at = [&](int x, int y) {
    const float a = static_cast<float>(dx.at<short>(y, x)) * 0.125f,
                b = static_cast<float>(dy.at<short>(y, x)) * 0.125f;
    return std::sqrt(a * a + b * b);
  };
  // bilinear() of the magnitude image, with the same clamping and arithmetic.
  auto mag_bilinear = [&](double x, double y) {
    x = std::clamp(x, 0.0, dx.cols - 1.000001);
    y = std::clamp(y, 0.0, dx.rows - 1.000001);
    const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
    const double ax = x - x0, ay = y - y0;
    const int x1 = std::min(x0 + 1, dx.cols - 1), y1 = std::min(y0 + 1, dx.rows - 1);
    return (1 - ay) * ((1 - ax) * mag_at(x0, y0) + ax * mag_at(x1, y0)) +
           ay * ((1 - ax) * mag_at(x0, y1) + ax * mag_at(x1, y1));
  };
  std::vector<EdgePoint> points;
  for (int v = roi.y; v < roi.y + roi.height; ++v) {
    const unsigned char* row = edges.ptr<unsigned char>(v);
    for (int u = roi.x; u < roi.x + roi.width; ++u) {
      if (u + 8 <= roi.x + roi.width) {  // eight pixels at once: edges are sparse
        std::uint64_t word;
        std::memcpy(&word, row + u, sizeof word);
        if (!word) {
          u += 7;
          continue;
        }
      }
      if (!row[u]) continue;
      const int x = u - big.x, y = v - big.y;
      const double gxv = static_cast<float>(dx.at<short>(y, x)) * 0.125f,
                   gyv = static_cast<float>(dy.at<short>(y, x)) * 0.125f;
      const double g = std::hypot(gxv, gyv);
      if (g <= 1e-9) continue;
      const double nx = gxv / g, ny = gyv / g;
      points.push_back(parabola_peak_point(u, v, nx, ny, mag_bilinear(x - nx, y - ny), mag_at(x, y),
                                           mag_bilinear(x + nx, y + ny)));
    }
  }
  return points;
}

}  // namespace

std::vector<EdgePoint> subpixel_edge_points(const cv::Mat& gray, const cv::Mat& edges,
                                            const cv::Rect& region, const EdgeOptions& options) {
  SG_EXPECTS(gray.type() == CV_8UC1 && edges.type() == CV_8UC1 && gray.size() == edges.size());
  const cv::Rect roi = clip(region, gray.size());
  if (roi.empty()) return {};
  const int m = margin_for(options);
  const cv::Rect big =
      clip(cv::Rect(roi.x - m, roi.y - m, roi.width + 2 * m, roi.height + 2 * m), gray.size());
  cv::Mat s = smoothed(gray(big), options);
  cv::Mat gx, gy, mag;
  cv::Sobel(s, gx, CV_32F, 1, 0, 3, 0.125);
  cv::Sobel(s, gy, CV_32F, 0, 1, 3, 0.125);
  cv::magnitude(gx, gy, mag);
  return points_from_gradients(edges, roi, big, gx, gy, mag);
}

std::vector<EdgePoint> canny_subpixel_edge_points(const cv::Mat& gray, const cv::Rect& region,
                                                  const EdgeOptions& options, cv::Mat* edges_out) {
  SG_EXPECTS(gray.type() == CV_8UC1);
  cv::Mat edges = cv::Mat::zeros(gray.size(), CV_8U);
  const cv::Rect roi = clip(region, gray.size());
  std::vector<EdgePoint> points;
  if (!roi.empty()) {
    const int m = margin_for(options);
    const cv::Rect big =
        clip(cv::Rect(roi.x - m, roi.y - m, roi.width + 2 * m, roi.height + 2 * m), gray.size());
    const cv::Mat s = smoothed(gray(big), options);
    // Integer Sobel (what Canny computes internally, border replicated as in cv::Canny), shared.
    cv::Mat dx, dy;
    cv::Sobel(s, dx, CV_16S, 1, 0, 3, 1, 0, cv::BORDER_REPLICATE);
    cv::Sobel(s, dy, CV_16S, 0, 1, 3, 1, 0, cv::BORDER_REPLICATE);
    cv::Mat e;
    cv::Canny(dx, dy, e, options.canny_low, options.canny_high, true);
    const cv::Rect inner(roi.x - big.x, roi.y - big.y, roi.width, roi.height);
    e(inner).copyTo(edges(roi));
    // Sub-pixel points straight from the integer gradients: the scaled gradient and its
    // magnitude are evaluated only at the edge pixels and their bilinear neighbours (the same
    // float values as convertTo(·, 0.125) and cv::magnitude on the whole crop: exact scaling,
    // correctly rounded sqrt), not stored for the whole crop.
    points = points_from_integer_gradients(edges, roi, big, dx, dy);
  }
  if (edges_out) *edges_out = edges;
  return points;
}

}  // namespace stereoguide::features
