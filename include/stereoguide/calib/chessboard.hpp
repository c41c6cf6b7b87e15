#pragma once
// Chessboard corner detection on stereo image sets (issue 3, "Stereo calibration from chessboard
// images"). Pixels follow docs/conventions.md (pixel (0, 0) is the centre of the top-left pixel,
// which is also OpenCV's convention for findChessboardCorners / cornerSubPix).
#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace stereoguide::calib {

// Inner-corner counts as OpenCV counts them (9x6 for OpenCV's sample board) and the square side.
struct BoardSpec {
  int cols = 9;
  int rows = 6;
  double square_m = 0.025;

  int corner_count() const { return cols * rows; }
  // Board-frame corners (OpenCV object-point frame: corner (0,0) at the origin, x along cols,
  // y along rows, z = 0), row-major as findChessboardCorners orders them.
  std::vector<cv::Point3f> object_points() const;
};

// Parses "COLSxROWS" (e.g. "9x6"); throws Error naming `where` when malformed or < 2x2.
BoardSpec parse_board(const std::string& text, double square_m,
                      const std::string& where = "--board");
// A board from outside the program (a Python caller) checked: throws Error naming board_where
// unless it has 2 to 999 inner corners a side, square_where unless square_m is positive and finite.
void validate_board(const BoardSpec& board, const std::string& board_where,
                    const std::string& square_where);

// Files matching a glob (wildcards in the file-name part; cv::glob semantics), in natural order
// (core/natural_order.hpp: left2 before left10), so 'left1..left12' pairs with
// 'right01..right12' as a user means it. A pattern without wildcards names one file. Throws Error
// when nothing matches.
std::vector<std::filesystem::path> expand_image_glob(const std::string& pattern,
                                                     const std::string& where);

// cornerSubPix's search window. `fixed`: half-window 11, as OpenCV's stereo_calib sample (its
// reference numbers on the sample set come from it). `adaptive`: 11, shrunk to ⌊spacing/2⌋ − 1
// (≥ 2) when adjacent corners are closer than 24 px, so the window never reaches a neighbouring
// corner, whose edges bias the estimate: on rendered 16 px squares `fixed` gives calibration RMS
// 1.4 px, `adaptive` 0.07 px; on OpenCV's sample set the stereo RMS drops from 0.447 to 0.318 px.
// `adaptive` is the default: on rendered OpenCV-sample-like boards (640x480, ~25 px squares,
// k1 −0.27) `fixed` leaves fx 1 % and the baseline 3 % (ekf: 6 %) off, `adaptive` 0.05 % and 0.1 %;
// at 320x240, `fixed` gave a 15 % baseline error. `fixed` reproduces OpenCV's sample numbers.
enum class SubpixWindow { fixed, adaptive };
// "fixed" | "adaptive"; throws Error naming `where` otherwise.
SubpixWindow parse_subpix_window(const std::string& text,
                                 const std::string& where = "--subpix-window");

// findChessboardCorners (adaptive threshold + normalisation) then cornerSubPix (window above,
// 30 iterations / 0.01 px, as OpenCV's stereo_calib sample). nullopt when the board is not found.
std::optional<std::vector<cv::Point2f>> detect_chessboard(
    const cv::Mat& gray, const BoardSpec& board, SubpixWindow window = SubpixWindow::adaptive);

// Reorders q_right so that its corner k is the same board corner as q_left's corner k.
// findChessboardCorners orders a board from its own image: for a board turned near 90° (or any
// turn of a square board) the left and right views can come back in different orders (180° or
// ±90° apart), and a stereo calibration on such a pair is garbage (baseline off by 95 % on
// rendered 7x5 boards). Chooses, among those re-orderings, the one whose left→right disparities
// vary least (correct for any rig whose cameras are rolled less than 90° relative to each other,
// 45° for a square board). A board that is not symmetric under a turn is left as OpenCV ordered it.
void align_corner_order(const std::vector<cv::Point2f>& q_left, std::vector<cv::Point2f>& q_right,
                        const BoardSpec& board);

// Corners found in both views of a pair.
struct StereoCornerPair {
  std::string left_name, right_name;  // file names as given
  std::vector<cv::Point2f> q_left, q_right;
};

struct SkippedPair {
  std::string left_name, right_name;
  std::string reason;  // "board not found in left" / "... in right" / "... in both"
};

struct StereoCornerSet {
  cv::Size image_size;
  std::vector<StereoCornerPair> pairs;
  std::vector<SkippedPair> skipped;
};

// Reads each left/right pair (grayscale), detects the board in both (right corners put in the
// left's order, align_corner_order); pairs failing in either view are skipped and listed.
// Throws Error when: the lists differ in length, an image is unreadable, image sizes differ
// (within or across pairs), or fewer than `min_pairs` pairs are usable.
StereoCornerSet detect_stereo_corners(const std::vector<std::filesystem::path>& left,
                                      const std::vector<std::filesystem::path>& right,
                                      const BoardSpec& board, int min_pairs = 3,
                                      SubpixWindow window = SubpixWindow::adaptive);

}  // namespace stereoguide::calib
