#include "stereoguide/handeye/plate_corner_tracker.hpp"

#include <cmath>

#include "stereoguide/core/error.hpp"

namespace stereoguide::handeye {

const char* to_string(MeasurementFailure failure) {
  switch (failure) {
    case MeasurementFailure::lost_in_left:
      return "corner lost in the left image";
    case MeasurementFailure::lost_in_right:
      return "corner lost in the right image";
    case MeasurementFailure::lost_in_both:
      return "corner lost in both images";
  }
  return "?";
}

PlateCornerTracker::PlateCornerTracker(robot::ActiveStereoHead& head,
                                       std::vector<TrackedCorner> corners, int reference_id,
                                       int target_id, const PlateTrackerOptions& options)
    : head_(head),
      corners_(std::move(corners)),
      reference_id_(reference_id),
      target_id_(target_id),
      options_(options) {
  bool has_f = false, has_t = false;
  for (const auto& c : corners_) {
    has_f |= c.id == reference_id;
    has_t |= c.id == target_id;
  }
  SG_EXPECTS(has_f && has_t);
}

void PlateCornerTracker::expect_motion(PointGroup group, const ImageMotion& left,
                                       const ImageMotion& right) {
  for (TrackedCorner& c : corners_) {
    if (group == PointGroup::reference && !c.reference_plate) continue;
    c.left_px = left.apply(c.left_px);
    c.right_px = right.apply(c.right_px);
  }
}

namespace {
cv::Rect around(const Eigen::Vector2d& q, int half) {
  return {static_cast<int>(std::lround(q.x())) - half, static_cast<int>(std::lround(q.y())) - half,
          2 * half + 1, 2 * half + 1};
}
}  // namespace

std::optional<CornerEstimate> PlateCornerTracker::refine(const TrackedCorner& c,
                                                         const robot::ImagePatch& patch,
                                                         const Eigen::Vector2d& guess_px,
                                                         bool wide) const {
  if (patch.rect.area() <= 0) return std::nullopt;
  if (c.kind == CornerKind::x_corner) {
    XCornerRefineOptions opts = options_.refine_xcorner;
    if (wide) {
      opts.search_radius_px = options_.retry_half_size_px - opts.window_half_px - 2.0;
    }
    const XCornerOutcome o = refine_xcorner(patch.image, patch.rect, guess_px, opts);
    if (!o) return std::nullopt;
    CornerEstimate e;
    e.q_px = o.value->q_px;
    return e;
  }
  CornerRefineOptions opts = options_.refine;
  if (wide) opts.fit_radius_px = options_.retry_half_size_px - 1.0;
  return refine_corner(patch.image, patch.rect, guess_px, opts).value;
}

MeasurementOutcome PlateCornerTracker::measure(PointSet points) {
  std::vector<cv::Rect> lr, rr;
  std::vector<std::size_t> wanted;  // corner index of each requested patch
  for (std::size_t i = 0; i < corners_.size(); ++i) {
    const TrackedCorner& c = corners_[i];
    const bool key = c.id == reference_id_ || c.id == target_id_;
    if (!key && points == PointSet::key) continue;
    wanted.push_back(i);
    lr.push_back(around(c.left_px, options_.half_size_px));
    rr.push_back(around(c.right_px, options_.half_size_px));
  }
  const robot::StereoPatches patches = head_.capture_patches(lr, rr);
  std::vector<std::optional<CornerEstimate>> left(corners_.size()), right(corners_.size());
  std::vector<std::size_t> retry_l, retry_r;
  for (std::size_t k = 0; k < wanted.size(); ++k) {
    const std::size_t i = wanted[k];
    left[i] = refine(corners_[i], patches.left[k], corners_[i].left_px, false);
    right[i] = refine(corners_[i], patches.right[k], corners_[i].right_px, false);
    const bool key = corners_[i].id == reference_id_ || corners_[i].id == target_id_;
    if (key && !left[i]) retry_l.push_back(i);
    if (key && !right[i]) retry_r.push_back(i);
  }
  if (!retry_l.empty() || !retry_r.empty()) {
    // Retry F / T with a larger patch (re-acquisition after an unexpected jump).
    std::vector<cv::Rect> l2, r2;
    for (std::size_t i : retry_l)
      l2.push_back(around(corners_[i].left_px, options_.retry_half_size_px));
    for (std::size_t i : retry_r)
      r2.push_back(around(corners_[i].right_px, options_.retry_half_size_px));
    const robot::StereoPatches p2 = head_.capture_patches(l2, r2);
    for (std::size_t k = 0; k < retry_l.size(); ++k) {
      const TrackedCorner& c = corners_[retry_l[k]];
      left[retry_l[k]] = refine(c, p2.left[k], c.left_px, true);
    }
    for (std::size_t k = 0; k < retry_r.size(); ++k) {
      const TrackedCorner& c = corners_[retry_r[k]];
      right[retry_r[k]] = refine(c, p2.right[k], c.right_px, true);
    }
  }
  MeasurementOutcome out;
  StereoMeasurement m;
  bool lost_l = false, lost_r = false;
  double sigma_sum = 0;
  // F's image motion relative to its prediction, for unmeasured corners of the reference plate.
  Eigen::Vector2d f_shift_l = Eigen::Vector2d::Zero(), f_shift_r = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < corners_.size(); ++i) {
    if (corners_[i].id != reference_id_) continue;
    if (left[i] && right[i]) {
      f_shift_l = left[i]->q_px - corners_[i].left_px;
      f_shift_r = right[i]->q_px - corners_[i].right_px;
    }
  }
  for (std::size_t i = 0; i < corners_.size(); ++i) {
    TrackedCorner& c = corners_[i];
    const bool key = c.id == reference_id_ || c.id == target_id_;
    if (!key && points == PointSet::key && c.reference_plate) {
      c.left_px += f_shift_l;
      c.right_px += f_shift_r;
      continue;
    }
    if (left[i]) c.left_px = left[i]->q_px;
    if (right[i]) c.right_px = right[i]->q_px;
    const bool key_f = c.id == reference_id_, key_t = c.id == target_id_;
    if (key_f || key_t) {
      lost_l |= !left[i];
      lost_r |= !right[i];
      if (left[i] && right[i]) {
        sigma_sum += left[i]->sigma_px + right[i]->sigma_px;
        (key_f ? m.reference : m.target) = StereoPixel{left[i]->q_px, right[i]->q_px};
      }
    } else if (left[i] && right[i]) {
      m.auxiliary.push_back({left[i]->q_px, right[i]->q_px});
      m.auxiliary_ids.push_back(c.id);
      m.auxiliary_moving.push_back(c.reference_plate ? 1 : 0);
    }
  }
  if (lost_l || lost_r) {
    out.failure = lost_l && lost_r ? MeasurementFailure::lost_in_both
                                   : (lost_l ? MeasurementFailure::lost_in_left
                                             : MeasurementFailure::lost_in_right);
    out.detail = to_string(*out.failure);
    return out;
  }
  last_sigma_px_ = sigma_sum / 4.0;
  out.value = std::move(m);
  return out;
}

}  // namespace stereoguide::handeye
