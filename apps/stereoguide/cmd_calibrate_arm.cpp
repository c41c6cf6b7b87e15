// stereoguide calibrate-arm: METHODS A2 from a moves file; --hand-eye-study runs the AX = XB
// Monte-Carlo comparison of cv::calibrateHandEye's methods (library in calib/).
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli_outputs.hpp"
#include "commands.hpp"
#include "stereoguide/calib/arm_to_reference.hpp"
#include "stereoguide/calib/hand_eye_study.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/results_doc.hpp"

namespace stereoguide::cli {

namespace {
nlohmann::json vec_json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

std::string fmt(double v, const char* f = "%.4f") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}
}  // namespace

void add_calibrate_arm_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "calibrate-arm", "Arm-to-reference transform from known arm moves (docs/methods.md A2)");
  struct Args {
    std::string moves, json, results;
    bool study = false;
    int trials = 100, poses = 10;
    double rot_noise_deg = 0.1, trans_noise_m = 0.001;
    std::uint64_t seed = 1;
    double max_condition = 1e3;
    double max_relative_rms = calib::ArmToReferenceOptions{}.max_relative_rms;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--moves", a->moves, "moves.json (format in docs/calibration.md)");
  cmd->add_option("--max-condition", a->max_condition,
                  "Condition number of the moves above which they are degenerate")
      ->capture_default_str();
  cmd->add_option("--max-relative-rms", a->max_relative_rms,
                  "Residual RMS, as a fraction of the moves' spread, above which no rigid "
                  "transform explains the "
                  "measurements (raise it for noisy far measurements of small moves)")
      ->capture_default_str()
      ->check(positive_number());
  cmd->add_option("--json", a->json, "Write the JSON result to this file instead of stdout");
  cmd->add_flag("--hand-eye-study", a->study,
                "Run the cv::calibrateHandEye Monte-Carlo study instead");
  cmd->add_option("--trials", a->trials, "Study: trials")->capture_default_str();
  cmd->add_option("--poses", a->poses, "Study: poses per trial")->capture_default_str();
  cmd->add_option("--rotation-noise-deg", a->rot_noise_deg,
                  "Study: camera-to-target rotation noise (at most 10)")
      ->capture_default_str()
      ->check(number_in_range(0, 10));
  cmd->add_option("--translation-noise-m", a->trans_noise_m,
                  "Study: camera-to-target translation noise per axis (at most 0.1)")
      ->capture_default_str()
      ->check(number_in_range(0, 0.1));
  cmd->add_option("--seed", a->seed, "Study: seed")->capture_default_str();
  cmd->add_option("--results-doc,--results", a->results,
                  "Study: also write its section of this results markdown");
  cmd->callback([a] {
    OutputFiles outputs;
    if (!a->moves.empty()) outputs.add_input(a->moves, "--moves");
    Output& json = add_json_output(outputs, a->json);
    if (a->study) {
      if (a->trials < 1) throw Error("must be at least 1", "--trials");
      if (a->poses < 3) throw Error("must be at least 3", "--poses");
      calib::HandEyeStudyOptions o;
      o.trials = a->trials;
      o.poses = a->poses;
      o.rotation_noise_deg = a->rot_noise_deg;
      o.translation_noise_m = a->trans_noise_m;
      o.seed = a->seed;
      const auto stats = calib::run_hand_eye_study(o);
      nlohmann::json j = nlohmann::json::array();
      std::ostringstream md;
      md << "### Hand-eye AX = XB: cv::calibrateHandEye, " << o.trials << " trials × " << o.poses
         << " poses, noise " << o.rotation_noise_deg << "° / " << o.translation_noise_m * 1000
         << " mm\n\n"
         << "`stereoguide calibrate-arm --hand-eye-study --trials " << o.trials << " --poses "
         << o.poses << " --rotation-noise-deg " << o.rotation_noise_deg << " --translation-noise-m "
         << o.translation_noise_m << " --seed " << o.seed << "`\n\n"
         << "| method | rot max (deg) | rot mean | rot std | trans max (mm) | trans mean | trans "
            "std | failed |\n"
         << "|---|---|---|---|---|---|---|---|\n";
      for (const auto& s : stats) {
        j.push_back({{"method", calib::to_string(s.method)},
                     {"rotation_max_deg", s.rotation_max_deg},
                     {"rotation_mean_deg", s.rotation_mean_deg},
                     {"rotation_std_deg", s.rotation_std_deg},
                     {"translation_max_m", s.translation_max_m},
                     {"translation_mean_m", s.translation_mean_m},
                     {"translation_std_m", s.translation_std_m},
                     {"failures", s.failures}});
        md << "| " << calib::to_string(s.method) << " | " << fmt(s.rotation_max_deg) << " | "
           << fmt(s.rotation_mean_deg) << " | " << fmt(s.rotation_std_deg) << " | "
           << fmt(s.translation_max_m * 1000, "%.3f") << " | "
           << fmt(s.translation_mean_m * 1000, "%.3f") << " | "
           << fmt(s.translation_std_m * 1000, "%.3f") << " | " << s.failures << " |\n";
      }
      if (!a->results.empty()) update_results_section(a->results, "hand_eye_study", md.str());
      write_json(json, {{"hand_eye_study", j}});
      outputs.commit();
      return;
    }
    if (a->moves.empty()) throw Error("--moves is required (or --hand-eye-study)", "--moves");
    const auto moves = calib::read_moves_file(a->moves);
    calib::ArmToReferenceOptions o;
    o.max_condition_number = a->max_condition;
    o.max_relative_rms = a->max_relative_rms;
    const auto r = calib::calibrate_arm_to_reference(moves, o, a->moves);
    if (!r.solution) throw Error(r.failure_reason, a->moves);
    const auto& s = *r.solution;
    nlohmann::json R = nlohmann::json::array();
    for (int i = 0; i < 3; ++i)
      R.push_back({s.R_ref_arm(i, 0), s.R_ref_arm(i, 1), s.R_ref_arm(i, 2)});
    nlohmann::json j = {
        {"moves", moves.size()},
        {"R_ref_arm", R},
        {"offset_ref_m", vec_json(s.offset_ref_m)},
        {"separable", s.p_tool_m.has_value()},
        {"p_tool_m", s.p_tool_m ? vec_json(*s.p_tool_m) : nlohmann::json(nullptr)},
        {"t_ref_arm_m", s.t_ref_arm_m ? vec_json(*s.t_ref_arm_m) : nlohmann::json(nullptr)},
        {"rms_m", s.rms_m},
        {"residual_m", s.residual_m},
        {"move_condition_number", s.move_condition_number}};
    if (!s.p_tool_m)
      j["note"] =
          "translation-only moves: p_tool and t_ref_arm are not separable; offset_ref_m = R p_tool "
          "+ t_ref_arm";
    write_json(json, j);
    outputs.commit();
  });
}

}  // namespace stereoguide::cli
