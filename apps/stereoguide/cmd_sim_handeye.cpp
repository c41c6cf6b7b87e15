// `stereoguide sim handeye`: paper B's hand-eye accuracy experiment (issue 7). Thin: parse, call
// experiments::run_handeye_experiment, print JSON, write the docs/results.md section.
#include <iostream>
#include <optional>
#include <sstream>

#include "cli_outputs.hpp"
#include "commands.hpp"
#include "stereoguide/core/error.hpp"
#include "stereoguide/core/progress.hpp"
#include "stereoguide/core/results_doc.hpp"
#include "stereoguide/experiments/handeye_experiment.hpp"

namespace stereoguide::cli {

void add_sim_handeye_command(CLI::App& sim) {
  auto* cmd = sim.add_subcommand(
      "handeye", "Paper B's hand-eye accuracy experiment with an active stereo head");
  struct Opts {
    int trials = 50;
    std::uint64_t seed = 1;
    std::vector<double> focal{25, 35, 45};
    std::string mode = "both";
    double baseline_m = 0.94, depth_m = 2.05;
    std::string json, corners = "xcorner", ratio = "unity", update = "broyden",
                      zoom_k = "image_size", after_zoom = "k-only";
    double start_map_rig_error = 0;
    double vertical_offset_m = 0.02;
    int threads = 0;
    ResultsDocOption results;
    bool robustness = false;
    // Error-source knobs (studies of what limits the accuracy; defaults = the paper's setting).
    std::optional<double> arm_repeatability_m, plate_thickness_m, image_noise_grey,
        pan_tilt_sigma_rad, analytic_noise_px;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--trials", o->trials, "trials per setting")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", o->seed, "seed (trial i seeded from (seed, i))")->capture_default_str();
  cmd->add_option("--focal-mm", o->focal, "final focal lengths, mm (comma separated)")
      ->capture_default_str()
      ->delimiter(',');
  cmd->add_option("--mode", o->mode, "static|fixating|both")
      ->capture_default_str()
      ->check(CLI::IsMember({"static", "fixating", "both"}));
  cmd->add_option("--baseline-m", o->baseline_m, "stereo baseline (m, 0.01–10)")
      ->capture_default_str()
      ->check(positive_number());
  cmd->add_option("--depth-m", o->depth_m, "farthest target depth from the baseline (m, 0.5–10)")
      ->capture_default_str()
      ->check(positive_number());
  cmd->add_option("--json", o->json, "write JSON here (default stdout)");
  cmd->add_option("--corners", o->corners,
                  "task points: xcorner (printed checker X-corners on the plates' front faces), "
                  "rendered (the plates' silhouette corners, paper B) or analytic (true "
                  "projections + noise)")
      ->capture_default_str()
      ->check(CLI::IsMember({"xcorner", "rendered", "analytic"}));
  cmd->add_option("--ratio", o->ratio, "rsd ratio: unity|common_fit|per_point")
      ->capture_default_str()
      ->check(CLI::IsMember({"unity", "common_fit", "per_point"}));
  cmd->add_option("--update", o->update, "map update: broyden|rls|none")
      ->capture_default_str()
      ->check(CLI::IsMember({"broyden", "rls", "none"}));
  cmd->add_option("--zoom-k", o->zoom_k, "zoom factor source: image_size|lens_model")
      ->capture_default_str()
      ->check(CLI::IsMember({"image_size", "lens_model"}));
  cmd->add_option("--after-zoom", o->after_zoom,
                  "after the zoom: k-only (scale the map by k = f'/f, paper B Eq. 5) or reprobe "
                  "(probe it again with small moves)")
      ->capture_default_str()
      ->check(CLI::IsMember({"k-only", "reprobe"}));
  cmd->add_option("--start-map-rig-error", o->start_map_rig_error,
                  "start from the map the probe moves give on a rig this much different "
                  "(relative baseline and focal error, e.g. 0.1; 0: probe the real rig)")
      ->capture_default_str()
      ->check(number_in_range(0, 0.5));
  cmd->add_option("--vertical-offset-m", o->vertical_offset_m,
                  "approach offset above the target (m)")
      ->capture_default_str()
      ->check(positive_number());
  add_threads_option(*cmd, o->threads);
  add_results_doc_options(*cmd, o->results, "`sim-handeye` (or `sim-handeye-robustness`)");
  cmd->add_option("--arm-repeatability-m", o->arm_repeatability_m,
                  "arm repeatability, 1σ per axis (m; default 2e-05, at most 0.01)")
      ->check(number_in_range(0, 0.01));
  cmd->add_option("--plate-thickness-m", o->plate_thickness_m,
                  "plate thickness (m; default 0.001; a 3.5\" floppy disk is 0.0033)")
      ->check(CLI::Range(1e-5, 0.01));
  cmd->add_option("--image-noise", o->image_noise_grey,
                  "rendered image noise σ, grey levels (default 1.5, at most 255)")
      ->check(number_in_range(0, 255));
  cmd->add_option("--pan-tilt-sigma-rad", o->pan_tilt_sigma_rad,
                  "pan/tilt repeatability per command, 1σ (rad; default 2e-05, at most 0.1)")
      ->check(number_in_range(0, 0.1));
  cmd->add_option("--analytic-noise-px", o->analytic_noise_px,
                  "corner noise σ with --corners analytic (px; default 0.05, at most 10)")
      ->check(number_in_range(0, 10));
  cmd->add_flag(
      "--robustness", o->robustness,
      "instead: uncalibrated servoing vs calibrated triangulation under calibration errors (static "
      "cameras at the last --focal-mm)");
  cmd->callback([o, cmd] {
    experiments::HandeyeExperimentConfig c;
    c.trials = o->trials;
    c.seed = o->seed;
    c.focal_mm = o->focal;
    for (double f : c.focal_mm)
      if (!(f >= 5 && f <= 200)) {
        std::ostringstream what;
        what << "focal length " << f << " mm out of range [5, 200] mm";
        throw Error(what.str(), "--focal-mm");
      }
    c.modes.clear();
    if (o->mode != "fixating") c.modes.push_back(experiments::HeadMode::static_cameras);
    if (o->mode != "static") c.modes.push_back(experiments::HeadMode::fixating);
    c.baseline_m = o->baseline_m;
    c.depth_m = o->depth_m;
    if (c.depth_m < 0.5 || c.depth_m > 10)
      throw Error("depth out of range [0.5, 10] m", "--depth-m");
    // Below a centimetre the one-pixel depth bound runs into metres (and vanishes numerically).
    if (c.baseline_m < 0.01 || c.baseline_m > 10)
      throw Error("baseline out of range [0.01, 10] m", "--baseline-m");
    c.corners = o->corners == "analytic"   ? experiments::CornerMode::analytic
                : o->corners == "rendered" ? experiments::CornerMode::rendered
                                           : experiments::CornerMode::xcorner;
    c.servo.rsd.ratio = *handeye::ratio_mode_from_string(o->ratio);
    c.servo.update = *handeye::map_update_from_string(o->update);
    c.servo.zoom_source = o->zoom_k == "lens_model" ? handeye::ZoomFactorSource::lens_model
                                                    : handeye::ZoomFactorSource::image_size;
    c.servo.vertical_offset_m = o->vertical_offset_m;
    c.servo.after_zoom = *handeye::after_zoom_from_string(o->after_zoom);
    c.start_map_rig_error = o->start_map_rig_error;
    c.threads = o->threads;
    // Non-default knobs are part of the reproduce line.
    std::ostringstream knobs;
    const auto knob = [&knobs](const char* flag, const std::optional<double>& v, double& field) {
      if (!v) return;
      field = *v;
      knobs << " " << flag << " " << *v;
    };
    knob("--arm-repeatability-m", o->arm_repeatability_m, c.arm_repeatability_m);
    knob("--plate-thickness-m", o->plate_thickness_m, c.plate_thickness_m);
    knob("--image-noise", o->image_noise_grey, c.image_noise_grey);
    knob("--pan-tilt-sigma-rad", o->pan_tilt_sigma_rad, c.pan_tilt_sigma_rad);
    knob("--analytic-noise-px", o->analytic_noise_px, c.analytic_noise_px);
    // Output paths are checked now, not after a run of minutes.
    OutputFiles outputs;
    Output& json = add_json_output(outputs, o->json);
    const auto results_doc = results_doc_target(o->results);
    // What both reproduce lines need beyond trials, seed, focal and corners.
    std::ostringstream geometry;
    geometry << " --baseline-m " << c.baseline_m << " --depth-m " << c.depth_m;
    std::ostringstream servo;
    servo << " --ratio " << o->ratio << " --update " << o->update << " --zoom-k " << o->zoom_k
          << " --after-zoom " << o->after_zoom;
    if (c.start_map_rig_error > 0) servo << " --start-map-rig-error " << c.start_map_rig_error;
    if (cmd->count("--vertical-offset-m") > 0)
      servo << " --vertical-offset-m " << c.servo.vertical_offset_m;
    if (o->robustness) {
      const auto perturbations = experiments::default_perturbations();
      ProgressBar bar("sim handeye --robustness",
                      c.trials * static_cast<int>(perturbations.size()));
      c.progress = bar.callback();
      const experiments::RobustnessResult rr =
          experiments::run_robustness_experiment(c, perturbations);
      bar.finish();
      write_json(json, experiments::to_json(rr));
      outputs.commit();
      if (results_doc) {
        std::string cmdline = "stereoguide sim handeye --robustness --trials ";
        cmdline += std::to_string(c.trials);
        cmdline += " --seed ";
        cmdline += std::to_string(c.seed);
        std::ostringstream f;
        f << c.focal_mm.back();
        cmdline += " --focal-mm ";
        cmdline += f.str();
        cmdline += " --corners ";
        cmdline += o->corners;
        cmdline += geometry.str();
        cmdline += servo.str();
        cmdline += knobs.str();
        update_results_section(*results_doc, "sim-handeye-robustness",
                               experiments::to_markdown(rr, cmdline));
      }
      return;
    }
    ProgressBar bar("sim handeye", c.trials * static_cast<int>(c.focal_mm.size() * c.modes.size()));
    c.progress = bar.callback();
    const experiments::HandeyeExperimentResult r = experiments::run_handeye_experiment(c);
    bar.finish();
    write_json(json, experiments::to_json(r));
    outputs.commit();
    if (results_doc) {
      std::ostringstream cmdline;
      cmdline << "stereoguide sim handeye --trials " << c.trials << " --seed " << c.seed
              << " --focal-mm ";
      for (std::size_t i = 0; i < c.focal_mm.size(); ++i)
        cmdline << (i ? "," : "") << c.focal_mm[i];
      cmdline << " --mode " << o->mode << geometry.str() << " --corners " << o->corners
              << servo.str() << knobs.str();
      update_results_section(*results_doc, "sim-handeye",
                             experiments::to_markdown(r, cmdline.str()));
    }
  });
}

}  // namespace stereoguide::cli
