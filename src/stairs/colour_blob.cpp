#include "stereoguide/stairs/colour_blob.hpp"

#include <algorithm>

#include "stereoguide/core/error.hpp"

namespace stereoguide::stairs {

namespace {

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];  // path halving
    i = parent[i];
  }
  return i;
}

}  // namespace

std::optional<Blob> largest_blob(const cv::Mat& mask) {
  SG_EXPECTS(mask.type() == CV_8UC1);
  // Runs of non-zero pixels per row; runs of consecutive rows are 8-connected when their column
  // ranges overlap or touch diagonally. Union-find over the runs.
  std::vector<PixelRun> runs;
  std::vector<int> parent;
  std::size_t prev_begin = 0, prev_end = 0;
  for (int y = 0; y < mask.rows; ++y) {
    const unsigned char* row = mask.ptr<unsigned char>(y);
    const std::size_t cur_begin = runs.size();
    for (int x = 0; x < mask.cols;) {
      while (x < mask.cols && !row[x]) ++x;
      if (x == mask.cols) break;
      const int x0 = x;
      while (x < mask.cols && row[x]) ++x;
      runs.push_back({y, x0, x - 1});
      parent.push_back(static_cast<int>(runs.size() - 1));
    }
    std::size_t q = prev_begin;
    for (std::size_t r = cur_begin; r < runs.size(); ++r) {
      // Runs of a row are ordered, so a previous-row run left of this one is left of the next.
      while (q < prev_end && runs[q].x1 < runs[r].x0 - 1) ++q;
      for (std::size_t k = q; k < prev_end && runs[k].x0 <= runs[r].x1 + 1; ++k) {
        const int a = find_root(parent, static_cast<int>(r)),
                  b = find_root(parent, static_cast<int>(k));
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
    }
    prev_begin = cur_begin;
    prev_end = runs.size();
  }
  if (runs.empty()) return std::nullopt;
  struct Stats {
    int area = 0;
    std::pair<int, int> first_block{1 << 30, 1 << 30};  // (block row, block column)
    int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  };
  std::vector<Stats> st(runs.size());
  std::vector<int> root(runs.size());
  for (std::size_t r = 0; r < runs.size(); ++r) {
    root[r] = find_root(parent, static_cast<int>(r));
    Stats& s = st[static_cast<std::size_t>(root[r])];
    const PixelRun& run = runs[r];
    s.area += run.x1 - run.x0 + 1;
    s.first_block = std::min(s.first_block, std::make_pair(run.y >> 1, run.x0 >> 1));
    s.x0 = std::min(s.x0, run.x0);
    s.x1 = std::max(s.x1, run.x1);
    s.y0 = std::min(s.y0, run.y);
    s.y1 = std::max(s.y1, run.y);
  }
  int best = -1;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    if (root[r] != static_cast<int>(r)) continue;
    if (best < 0 || st[r].area > st[static_cast<std::size_t>(best)].area ||
        (st[r].area == st[static_cast<std::size_t>(best)].area &&
         st[r].first_block < st[static_cast<std::size_t>(best)].first_block))
      best = static_cast<int>(r);
  }
  const Stats& s = st[static_cast<std::size_t>(best)];
  Blob blob;
  blob.area_px = s.area;
  blob.bbox = cv::Rect(s.x0, s.y0, s.x1 - s.x0 + 1, s.y1 - s.y0 + 1);
  for (std::size_t r = 0; r < runs.size(); ++r)
    if (root[r] == best) blob.runs.push_back(runs[r]);
  return blob;
}

void paint_blob(const Blob& blob, cv::Mat& dst, const cv::Point& offset) {
  SG_EXPECTS(dst.type() == CV_8UC1);
  for (const PixelRun& run : blob.runs) {
    const int y = run.y + offset.y;
    if (y < 0 || y >= dst.rows) continue;
    const int a = std::max(0, run.x0 + offset.x), b = std::min(dst.cols - 1, run.x1 + offset.x);
    if (b >= a) std::fill(dst.ptr<unsigned char>(y) + a, dst.ptr<unsigned char>(y) + b + 1, 255);
  }
}

}  // namespace stereoguide::stairs
