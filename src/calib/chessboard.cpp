#include "stereoguide/calib/chessboard.hpp"

#include <algorithm>
#include <cmath>
#include <regex>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stereoguide/core/error.hpp"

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
  BoardSpec b;
  b.cols = std::stoi(m[1].str());
  b.rows = std::stoi(m[2].str());
  b.square_m = square_m;
  if (b.cols < 2 || b.rows < 2) throw Error("board needs at least 2x2 inner corners", where);
  if (!(square_m > 0) || !std::isfinite(square_m)) throw Error("square size must be positive (metres)", "--square");
  return b;
}

std::vector<std::filesystem::path> expand_image_glob(const std::string& pattern, const std::string& where) {
  std::vector<std::filesystem::path> out;
  if (pattern.find_first_of("*?[") == std::string::npos) {
    if (!std::filesystem::exists(pattern)) throw Error("no such file '" + pattern + "'", where);
    out.emplace_back(pattern);
    return out;
  }
  std::vector<cv::String> found;
  try {
    cv::glob(pattern, found, false);
  } catch (const cv::Exception&) {
    found.clear();
  }
  for (const auto& f : found) out.emplace_back(f);
  std::sort(out.begin(), out.end());
  if (out.empty()) throw Error("no files match '" + pattern + "'", where);
  return out;
}

SubpixWindow parse_subpix_window(const std::string& text, const std::string& where) {
  if (text == "fixed") return SubpixWindow::fixed;
  if (text == "adaptive") return SubpixWindow::adaptive;
  throw Error("must be 'fixed' or 'adaptive', got '" + text + "'", where);
}

std::optional<std::vector<cv::Point2f>> detect_chessboard(const cv::Mat& gray, const BoardSpec& board,
                                                          SubpixWindow window) {
  std::vector<cv::Point2f> corners;
  const bool found = cv::findChessboardCorners(gray, cv::Size(board.cols, board.rows), corners,
                                               cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
  if (!found || static_cast<int>(corners.size()) != board.corner_count()) return std::nullopt;
  // Adaptive: the window (2w + 1 pixels wide) must not reach the neighbouring corners, or their
  // edges pull the estimate (a bias of a pixel or more on small or distant boards).
  double spacing_px = 1e9;
  for (int r = 0; r < board.rows; ++r) {
    for (int c = 0; c < board.cols; ++c) {
      const cv::Point2f& p = corners[static_cast<std::size_t>(r * board.cols + c)];
      if (c + 1 < board.cols) spacing_px = std::min(spacing_px, cv::norm(corners[static_cast<std::size_t>(r * board.cols + c + 1)] - p));
      if (r + 1 < board.rows) spacing_px = std::min(spacing_px, cv::norm(corners[static_cast<std::size_t>((r + 1) * board.cols + c)] - p));
    }
  }
  const int half_window =
      window == SubpixWindow::fixed ? 11 : std::clamp(static_cast<int>(std::floor(spacing_px / 2 - 1)), 2, 11);
  cv::cornerSubPix(gray, corners, cv::Size(half_window, half_window), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01));
  return corners;
}

namespace {
cv::Mat read_gray(const std::filesystem::path& path) {
  cv::Mat img = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  if (img.empty()) throw Error("cannot read image (missing, unreadable or not an image)", path.string());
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
                        " differs from the first image's " + std::to_string(set.image_size.width) + "x" +
                        std::to_string(set.image_size.height),
                    path->string());
      }
    }
    auto ql = detect_chessboard(gl, board, window);
    auto qr = detect_chessboard(gr, board, window);
    if (ql && qr) {
      set.pairs.push_back({left[i].string(), right[i].string(), std::move(*ql), std::move(*qr)});
    } else {
      const std::string which = (!ql && !qr) ? "both views" : (!ql ? "left view" : "right view");
      set.skipped.push_back({left[i].string(), right[i].string(), "board not found in " + which});
    }
  }
  if (static_cast<int>(set.pairs.size()) < min_pairs) {
    throw Error("only " + std::to_string(set.pairs.size()) + " of " + std::to_string(left.size()) +
                    " pairs show the " + std::to_string(board.cols) + "x" + std::to_string(board.rows) +
                    " board in both views; at least " + std::to_string(min_pairs) + " are needed",
                "--left/--right");
  }
  return set;
}

}  // namespace stereoguide::calib
