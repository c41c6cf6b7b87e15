#include "stereoguide/calib/chessboard.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>

#include "stereoguide/core/error.hpp"
#include "stereoguide/core/file_glob.hpp"
#include "stereoguide/core/natural_order.hpp"

namespace stereoguide::calib {

std::vector<cv::Point3f> BoardSpec::object_points() const {
  std::vector<cv::Point3f> p_board;
  p_board.reserve(static_cast<size_t>(corner_count()));
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      p_board.emplace_back(static_cast<float>(c * square_m), static_cast<float>(r * square_m), 0.f);
  return p_board;
}

BoardSpec parse_board(const std::string& text, double square_m, const std::string& where) {
  static const std::regex re(R"(^\s*(\d+)\s*[xX]\s*(\d+)\s*$)");
  std::smatch m;
  if (!std::regex_match(text, m, re)) {
    throw Error("board must be COLSxROWS inner corners (e.g. 9x6), got '" + text + "'", where);
  }
  // std::stoi would throw a bare "stoi" on a count beyond int; no real board has 1000 corners a
  // side.
  if (m[1].length() > 3 || m[2].length() > 3)
    throw Error("board counts must be below 1000, got '" + text + "'", where);
  BoardSpec b;
  b.cols = std::stoi(m[1].str());
  b.rows = std::stoi(m[2].str());
  b.square_m = square_m;
  validate_board(b, where, "--square");
  return b;
}

void validate_board(const BoardSpec& b, const std::string& board_where,
                    const std::string& square_where) {
  if (b.cols < 2 || b.rows < 2) throw Error("board needs at least 2x2 inner corners", board_where);
  if (b.cols >= 1000 || b.rows >= 1000) throw Error("board counts must be below 1000", board_where);
  if (!(b.square_m > 0) || !std::isfinite(b.square_m))
    throw Error("square size must be positive (metres)", square_where);
}

std::vector<std::filesystem::path> expand_image_glob(const std::string& pattern,
                                                     const std::string& where) {
  std::vector<std::filesystem::path> out;
  if (pattern.find_first_of("*?[") == std::string::npos) {
    if (!std::filesystem::exists(pattern)) throw Error("no such file '" + pattern + "'", where);
    out.emplace_back(pattern);
    return out;
  }
  return match_files(pattern, where);  // POSIX glob(3): bracket classes, natural order
}

SubpixWindow parse_subpix_window(const std::string& text, const std::string& where) {
  if (text == "fixed") return SubpixWindow::fixed;
  if (text == "adaptive") return SubpixWindow::adaptive;
  throw Error("must be 'fixed' or 'adaptive', got '" + text + "'", where);
}

std::optional<std::vector<cv::Point2f>> detect_chessboard(const cv::Mat& gray,
                                                          const BoardSpec& board,
                                                          SubpixWindow window) {
  std::vector<cv::Point2f> corners;
  const bool found =
      cv::findChessboardCorners(gray, cv::Size(board.cols, board.rows), corners,
                                cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
  if (!found || static_cast<int>(corners.size()) != board.corner_count()) return std::nullopt;
  // Adaptive: the window (2w + 1 pixels wide) must not reach the neighbouring corners, or their
  // edges pull the estimate (a bias of a pixel or more on small or distant boards).
  double spacing_px = 1e9;
  for (int r = 0; r < board.rows; ++r) {
    for (int c = 0; c < board.cols; ++c) {
      const cv::Point2f& p = corners[static_cast<std::size_t>(r * board.cols + c)];
      if (c + 1 < board.cols)
        spacing_px = std::min(
            spacing_px, cv::norm(corners[static_cast<std::size_t>(r * board.cols + c + 1)] - p));
      if (r + 1 < board.rows)
        spacing_px = std::min(
            spacing_px, cv::norm(corners[static_cast<std::size_t>((r + 1) * board.cols + c)] - p));
    }
  }
  const int half_window = window == SubpixWindow::fixed
                              ? 11
                              : std::clamp(static_cast<int>(std::floor(spacing_px / 2 - 1)), 2, 11);
  cv::cornerSubPix(gray, corners, cv::Size(half_window, half_window), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01));
  return corners;
}

namespace {

// Spread of the disparity vectors q_right[map[i]] − q_left[i] about their mean (px²).
double disparity_spread(const std::vector<cv::Point2f>& q_left,
                        const std::vector<cv::Point2f>& q_right, const std::vector<int>& map) {
  cv::Point2d mean(0, 0);
  for (size_t i = 0; i < q_left.size(); ++i)
    mean += cv::Point2d(q_right[static_cast<size_t>(map[i])] - q_left[i]);
  mean *= 1.0 / static_cast<double>(q_left.size());
  double s = 0;
  for (size_t i = 0; i < q_left.size(); ++i) {
    const cv::Point2d d = cv::Point2d(q_right[static_cast<size_t>(map[i])] - q_left[i]) - mean;
    s += d.dot(d);
  }
  return s;
}

}  // namespace

void align_corner_order(const std::vector<cv::Point2f>& q_left, std::vector<cv::Point2f>& q_right,
                        const BoardSpec& board) {
  SG_EXPECTS(static_cast<int>(q_left.size()) == board.corner_count() &&
             q_left.size() == q_right.size());
  const int C = board.cols, R = board.rows, n = board.corner_count();
  // Orderings of the same grid that findChessboardCorners may return: the board turned by 180°
  // (corner k ↔ n − 1 − k) when the pattern looks the same turned (cols + rows even; an odd ×
  // even board's squares change colour under the turn, and OpenCV orders it by colour — trying the
  // turn there would mis-order a correct pair from a camera mounted upside down) and, for a square
  // board, by ±90°. Index maps: map[k] = which right corner is the left's corner k.
  std::vector<std::vector<int>> candidates;
  std::vector<int> identity(static_cast<size_t>(n)), reversed(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    identity[static_cast<size_t>(k)] = k;
    reversed[static_cast<size_t>(k)] = n - 1 - k;
  }
  candidates.push_back(identity);
  if ((C + R) % 2 == 0) candidates.push_back(reversed);
  if (C == R) {
    std::vector<int> cw(static_cast<size_t>(n)), ccw(static_cast<size_t>(n));
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < C; ++c) {
        cw[static_cast<size_t>(r * C + c)] = c * C + (C - 1 - r);
        ccw[static_cast<size_t>(r * C + c)] = (C - 1 - c) * C + r;
      }
    candidates.push_back(cw);
    candidates.push_back(ccw);
  }
  // A stereo pair sees the board shifted by a disparity that varies only with depth (and with the
  // cameras' relative roll, below 90° — 45° for a square board); a wrong ordering swaps corners
  // across the board, so its spread is of the board's own size. Keep the smallest spread.
  size_t best = 0;
  double best_spread = disparity_spread(q_left, q_right, identity);
  for (size_t i = 1; i < candidates.size(); ++i) {
    const double s = disparity_spread(q_left, q_right, candidates[i]);
    if (s < best_spread) {
      best_spread = s;
      best = i;
    }
  }
  if (best == 0) return;
  std::vector<cv::Point2f> reordered(q_right.size());
  for (int k = 0; k < n; ++k)
    reordered[static_cast<size_t>(k)] =
        q_right[static_cast<size_t>(candidates[best][static_cast<size_t>(k)])];
  q_right = std::move(reordered);
}

namespace {
cv::Mat read_gray(const std::filesystem::path& path) {
  cv::Mat img = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  if (img.empty())
    throw Error("cannot read image (missing, unreadable or not an image)", path.string());
  return img;
}
}  // namespace

StereoCornerSet detect_stereo_corners(const std::vector<std::filesystem::path>& left,
                                      const std::vector<std::filesystem::path>& right,
                                      const BoardSpec& board, int min_pairs, SubpixWindow window) {
  if (left.size() != right.size()) {
    throw Error("left and right image counts differ (" + std::to_string(left.size()) + " vs " +
                    std::to_string(right.size()) + ")",
                "--left/--right");
  }
  StereoCornerSet set;
  for (size_t i = 0; i < left.size(); ++i) {
    const cv::Mat gl = read_gray(left[i]);
    const cv::Mat gr = read_gray(right[i]);
    if (set.image_size.empty()) set.image_size = gl.size();
    for (const auto& [img, path] : {std::pair{&gl, &left[i]}, std::pair{&gr, &right[i]}}) {
      if (img->size() != set.image_size) {
        throw Error("image size " + std::to_string(img->cols) + "x" + std::to_string(img->rows) +
                        " differs from the first image's " + std::to_string(set.image_size.width) +
                        "x" + std::to_string(set.image_size.height),
                    path->string());
      }
    }
    auto ql = detect_chessboard(gl, board, window);
    auto qr = detect_chessboard(gr, board, window);
    if (ql && qr) {
      align_corner_order(*ql, *qr, board);
      set.pairs.push_back({left[i].string(), right[i].string(), std::move(*ql), std::move(*qr)});
    } else {
      const std::string which = (!ql && !qr) ? "both views" : (!ql ? "left view" : "right view");
      set.skipped.push_back({left[i].string(), right[i].string(), "board not found in " + which});
    }
  }
  if (static_cast<int>(set.pairs.size()) < min_pairs) {
    throw Error("only " + std::to_string(set.pairs.size()) + " of " + std::to_string(left.size()) +
                    " pairs show the " + std::to_string(board.cols) + "x" +
                    std::to_string(board.rows) + " board in both views; at least " +
                    std::to_string(min_pairs) + " are needed",
                "--left/--right");
  }
  return set;
}

}  // namespace stereoguide::calib
