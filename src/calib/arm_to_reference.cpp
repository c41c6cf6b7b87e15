#include "stereoguide/calib/arm_to_reference.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "stereoguide/core/error.hpp"
#include "stereoguide/core/json_document.hpp"
#include "stereoguide/geometry/rigid_transform.hpp"

namespace stereoguide::calib {

namespace {

Eigen::Vector3d tool_point(const ArmMove& m, const Eigen::Vector3d& p_tool) {
  return (m.R_arm_tool ? *m.R_arm_tool : Eigen::Matrix3d::Identity()) * p_tool + m.d_arm_m;
}

// Kabsch for p_ref ≈ R s + c; returns (R, c).
std::optional<RigidFit> kabsch(const std::vector<Eigen::Vector3d>& s,
                               const std::vector<Eigen::Vector3d>& p) {
  return fit_rigid_transform(s, p);
}

double condition_of_centred(const std::vector<Eigen::Vector3d>& s) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : s) mean += v;
  mean /= static_cast<double>(s.size());
  Eigen::MatrixXd D(3, static_cast<Eigen::Index>(s.size()));
  for (size_t i = 0; i < s.size(); ++i) D.col(static_cast<Eigen::Index>(i)) = s[i] - mean;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(D);
  const auto& sv = svd.singularValues();
  return sv[2] > 0 ? sv[0] / sv[2] : std::numeric_limits<double>::infinity();
}

}  // namespace

ArmToReferenceResult calibrate_arm_to_reference(const std::vector<ArmMove>& moves,
                                                const ArmToReferenceOptions& options,
                                                const std::string& where) {
  if (static_cast<int>(moves.size()) < options.min_moves) {
    throw Error("need at least " + std::to_string(options.min_moves) + " moves, got " +
                    std::to_string(moves.size()),
                where);
  }
  bool rotating = false;
  for (size_t i = 0; i < moves.size(); ++i) {
    const auto& m = moves[i];
    const bool finite = m.d_arm_m.allFinite() && m.p_ref_m.allFinite() &&
                        (!m.R_arm_tool || m.R_arm_tool->allFinite());
    if (!finite)
      throw Error("non-finite value in move " + std::to_string(i),
                  where + ":moves[" + std::to_string(i) + "]");
    if (m.R_arm_tool) {
      if (!is_rotation(*m.R_arm_tool, 1e-6))
        throw Error("R_arm_tool is not a rotation",
                    where + ":moves[" + std::to_string(i) + "].R_arm_tool");
      if (!m.R_arm_tool->isIdentity(1e-12)) rotating = true;
    }
  }
  std::vector<Eigen::Vector3d> s, p;
  for (const auto& m : moves) {
    s.push_back(m.d_arm_m);
    p.push_back(m.p_ref_m);
  }
  ArmToReferenceResult result;
  result.move_condition_number = condition_of_centred(s);
  if (!(result.move_condition_number <= options.max_condition_number)) {
    result.failure_reason =
        "degenerate moves: the increments are (nearly) coplanar or collinear (condition number " +
        std::to_string(result.move_condition_number) + " > " +
        std::to_string(options.max_condition_number) + "); R is not determined";
    return result;
  }
  auto fit = kabsch(s, p);
  if (!fit) {
    result.failure_reason = "degenerate moves: Kabsch found no unique rotation";
    return result;
  }
  ArmToReference sol;
  sol.move_condition_number = result.move_condition_number;
  sol.R_ref_arm = fit->T_dst_src.linear();
  sol.offset_ref_m = fit->T_dst_src.translation();
  if (rotating) {
    // Alternating least squares over (R, p_tool, t), METHODS A2 "refine by least squares".
    Eigen::Vector3d p_tool = Eigen::Vector3d::Zero(), t = sol.offset_ref_m;
    Eigen::Matrix3d R = sol.R_ref_arm;
    double previous = std::numeric_limits<double>::infinity();
    for (int it = 0; it < options.max_iterations; ++it) {
      // (p_tool, t) given R: p_i − R d_i = R R_i p_tool + t.
      Eigen::Matrix<double, 6, 6> N = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
      for (const auto& m : moves) {
        Eigen::Matrix<double, 3, 6> A;
        A << R * (m.R_arm_tool ? *m.R_arm_tool : Eigen::Matrix3d::Identity()),
            Eigen::Matrix3d::Identity();
        N += A.transpose() * A;
        b += A.transpose() * (m.p_ref_m - R * m.d_arm_m);
      }
      const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svdN(N);
      const double cond = svdN.singularValues()[0] / std::max(svdN.singularValues()[5], 1e-300);
      sol.separation_condition_number = cond;
      if (!(cond <= options.max_separation_condition)) break;  // rotations too small to separate
      const Eigen::Matrix<double, 6, 1> x = N.ldlt().solve(b);
      p_tool = x.head<3>();
      t = x.tail<3>();
      // R given p_tool: Kabsch on s_i = R_i p_tool + d_i.
      std::vector<Eigen::Vector3d> si;
      for (const auto& m : moves) si.push_back(tool_point(m, p_tool));
      const auto f = kabsch(si, p);
      if (!f) break;
      R = f->T_dst_src.linear();
      double cost = 0;
      for (size_t i = 0; i < moves.size(); ++i) cost += (p[i] - R * si[i] - t).squaredNorm();
      sol.iterations = it + 1;
      if (previous - cost < 1e-15 * std::max(1.0, cost)) {
        previous = cost;
        break;
      }
      previous = cost;
    }
    if (sol.separation_condition_number &&
        *sol.separation_condition_number <= options.max_separation_condition) {
      sol.R_ref_arm = R;
      sol.p_tool_m = p_tool;
      sol.t_ref_arm_m = t;
      sol.offset_ref_m = R * p_tool + t;
    }
  }
  double ss = 0;
  for (const auto& m : moves) {
    const Eigen::Vector3d pred =
        sol.p_tool_m
            ? Eigen::Vector3d(sol.R_ref_arm * tool_point(m, *sol.p_tool_m) + *sol.t_ref_arm_m)
            : Eigen::Vector3d(sol.R_ref_arm * m.d_arm_m + sol.offset_ref_m);
    const double e = (m.p_ref_m - pred).norm();
    sol.residual_m.push_back(e);
    ss += e * e;
  }
  sol.rms_m = std::sqrt(ss / static_cast<double>(moves.size()));
  // The moves' own spread: RMS distance of the increments from their mean.
  Eigen::Vector3d mean_d = Eigen::Vector3d::Zero();
  for (const auto& m : moves) mean_d += m.d_arm_m;
  mean_d /= static_cast<double>(moves.size());
  double spread_ss = 0;
  for (const auto& m : moves) spread_ss += (m.d_arm_m - mean_d).squaredNorm();
  const double spread_m = std::sqrt(spread_ss / static_cast<double>(moves.size()));
  if (!(sol.rms_m <= options.max_relative_rms * spread_m)) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "the moves do not fit one rigid transform: residual RMS %.4g m for moves spread "
                  "over %.4g m",
                  sol.rms_m, spread_m);
    result.failure_reason = buf;
    result.failure_reason +=
        " (p_ref_m and delta_m in different units, e.g. mm and m? a mirrored axis? moves and "
        "measurements out of order? "
        "or measurements too noisy for moves this small: --max-relative-rms)";
    return result;
  }
  result.solution = sol;
  return result;
}

namespace {
double number_at(const nlohmann::json& j, const std::string& where) {
  if (j.is_number()) return j.get<double>();
  if (j.is_null() || (j.is_string() && (j == "nan" || j == "NaN")))
    throw Error("value is NaN or null", where);
  throw Error("expected a number", where);
}
Eigen::Vector3d vec3_at(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) throw Error("expected an array of 3 numbers", where);
  return {number_at(j[0], where + "[0]"), number_at(j[1], where + "[1]"),
          number_at(j[2], where + "[2]")};
}
}  // namespace

std::vector<ArmMove> read_moves_file(const std::string& path) {
  // Bounded (size, nesting), a repeated key refused (core/json_document.hpp).
  const nlohmann::json j = read_json_document(path);
  if (!j.is_object() || !j.contains("moves") || !j["moves"].is_array())
    throw Error("missing array 'moves'", path + ":moves");
  std::vector<ArmMove> moves;
  for (size_t i = 0; i < j["moves"].size(); ++i) {
    const auto& m = j["moves"][i];
    const std::string w = path + ":moves[" + std::to_string(i) + "]";
    if (!m.is_object() || !m.contains("delta_m") || !m.contains("p_ref_m"))
      throw Error("each move needs delta_m and p_ref_m", w);
    // A misspelt key would be ignored, and a misspelt R_arm_tool turns a rotating move into a
    // translation-only one: a wrong R with exit 0.
    for (const auto& item : m.items()) {
      const std::string& k = item.key();
      if (k == "comment" || k.starts_with('_')) continue;  // annotations a person may add
      if (k != "delta_m" && k != "p_ref_m" && k != "R_arm_tool")
        throw Error("unknown key '" + k +
                        "' (a move has delta_m, p_ref_m and optionally R_arm_tool; "
                        "annotations: comment or a key starting with _)",
                    w + "." + k);
    }
    ArmMove move;
    move.d_arm_m = vec3_at(m["delta_m"], w + ".delta_m");
    move.p_ref_m = vec3_at(m["p_ref_m"], w + ".p_ref_m");
    if (m.contains("R_arm_tool")) {
      const auto& r = m["R_arm_tool"];
      if (!r.is_array() || r.size() != 3)
        throw Error("expected 3 rows of 3 numbers", w + ".R_arm_tool");
      Eigen::Matrix3d R;
      for (int row = 0; row < 3; ++row)
        R.row(row) =
            vec3_at(r[static_cast<size_t>(row)], w + ".R_arm_tool[" + std::to_string(row) + "]")
                .transpose();
      move.R_arm_tool = R;
    }
    moves.push_back(move);
  }
  return moves;
}

}  // namespace stereoguide::calib
