// plumb: the command-line host. Reaches the plugin only through the SDK.
//
//   plumb inspect FILE [--mass KG] [--height M] [--sex male|female] [--units U]
//                      [--up AXIS] [--map FILE.json] [--anthropometry FILE.json] [--json]
//   plumb validate INPUT --out DIR [subject and input options] [--cutoff HZ]
//                  [--contact-method M] [--treadmill auto|off|VX,VY,VZ]
//                  [--force-plates FILE | --compare-plates FILE] [--compare-moments FILE.sto
//                  [--reference-centres FILE.sto]] [--fit-mass] [--sto] [--report FILE.html]
//   plumb corrupt IN.bvh OUT.bvh --kind K [--amount X] [--seed N] [--other IN2.bvh]
//   plumb batch DIR|FILES... --out DIR [--jobs N] [input options] [--sex S] [--map FILE.json]
//               [--cutoff HZ] [--contact-method M] [--treadmill T] [--sto]
//               (exit 0: every clip ran; 1: some failed, see summary.csv)
//   input options: [--units U] [--up AXIS] (BVH, Assimp), [--rate HZ]
//                  [--animation NAME|INDEX] (glTF, Assimp), [--loop]
//
// Bad input: one line on stderr naming the file and the cause, exit code 2.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>

#include "inspect.h"
#include "validate.h"
#include "convert.h"
#include "export_mjcf.h"
#include "batch.h"
#include "corrupt.h"

namespace {

void add_input_options(CLI::App* cmd, plumb_cli::InputOptions* o) {
  cmd->add_option("--units", o->units, "units of the file: auto, m, cm, mm, inch, cmu")
      ->check(CLI::IsMember({"auto", "m", "cm", "mm", "inch", "cmu"}));
  cmd->add_option("--up", o->up, "up axis of the file: auto, x, y, z")
      ->check(CLI::IsMember({"auto", "x", "y", "z"}));
  cmd->add_option("--rate", o->rate_hz, "glTF/FBX/...: sampling rate in Hz (default: the keyframe rate)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--animation", o->animation, "glTF/FBX/...: animation to read, by name or index (default: the first)");
  cmd->add_flag("--loop", o->loop, "the clip is a cycle (glTF/FBX/...: detected when first and last poses match)");
}

void add_marker_options(CLI::App* cmd, plumb_cli::InputOptions* o) {
  cmd->add_option("--static", o->static_trial, "static calibration trial for marker input (.trc/.c3d)");
  cmd->add_option("--markers", o->markers_file, "JSON joint-centre definitions for marker input");
  cmd->add_option("--dh", o->dh_file, "mechanical model for marker input, modified DH parameters (JSON, plumb-mdh/1)");
}

void add_subject_options(CLI::App* cmd, plumb_cli::SubjectArgs* s) {
  cmd->add_option("--mass", s->mass_kg, "body mass in kg (default: estimated from stature)");
  cmd->add_option("--height", s->height_m, "stature in m (default: estimated from segment lengths)");
  cmd->add_option("--sex", s->sex, "male, female or unspecified (mean of both tables)")
      ->check(CLI::IsMember({"male", "female", "unspecified"}));
  cmd->add_option("--map", s->map_file, "JSON joint map {\"joints\": {\"Name\": \"hip_l\", ...}}");
  cmd->add_option("--anthropometry", s->anthropometry_file,
                  "JSON leg measures for the Vaughan regressions");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"plumb: is this motion physically possible?"};
  app.require_subcommand(0, 1);  // none with --version
  std::string plugin;
  app.add_option("--plugin", plugin, "path to libplumb.so (default: next to this program)");
  bool version = false;
  app.add_flag("--version", version, "print the CLI's and the plugin's versions");

  plumb_cli::InspectArgs inspect;
  CLI::App* cmd = app.add_subcommand("inspect", "show the skeleton mapping and the body model of a file");
  cmd->add_option("FILE", inspect.input, "motion file (.bvh, .trc, .c3d, .gltf, .glb, .fbx, .dae, ...)")->required();
  add_input_options(cmd, &inspect.input_options);
  add_marker_options(cmd, &inspect.input_options);
  add_subject_options(cmd, &inspect.subject);
  cmd->add_flag("--json", inspect.json, "print JSON instead of tables");

  plumb_cli::ValidateArgs validate;
  CLI::App* val = app.add_subcommand("validate", "inverse dynamics of a clip: contacts, GRF, joint loads");
  val->add_option("INPUT", validate.input, "motion file (.bvh, .trc, .c3d, .gltf, .glb, .fbx, .dae, ...)")->required();
  add_input_options(val, &validate.input_options);
  add_marker_options(val, &validate.input_options);
  add_subject_options(val, &validate.subject);
  val->add_option("--out", validate.out_dir, "output directory")->required();
  val->add_option("--cutoff", validate.cutoff_hz, "low-pass cut-off of the kinematics in Hz (default 6)");
  val->add_option("--contact-method", validate.contact_method, "auto, velocity, amplitude or config")
      ->check(CLI::IsMember({"auto", "velocity", "amplitude", "config"}));
  val->add_option("--treadmill", validate.treadmill, "auto, off or VX,VY,VZ (belt surface velocity, file axes, m/s)");
  val->add_option("--force-plates", validate.force_plates, "measured forces (.c3d, .mot, .sto): classical inverse dynamics");
  val->add_option("--compare-plates", validate.compare_plates,
                  "measured forces to compare the estimate and its gait events with");
  val->add_option("--compare-moments", validate.compare_moments,
                  "OpenSim inverse-dynamics .sto: hip/knee/ankle flexion moments compared (comparison.json)");
  val->add_option("--reference-centres", validate.reference_centres,
                  "with --compare-moments: the reference's joint centres (.sto: time, hip_l_x.. knee_r_z, metres, "
                  "file axes); the moments are also compared about them");
  val->add_flag("--fit-mass", validate.fit_mass,
                "fit the body mass to the plates over single-support frames (used unless --mass is given)");
  val->add_flag("--realtime", validate.realtime, "run the real-time pipeline");
  val->add_option("--lag", validate.lag, "real-time output latency in frames");
  val->add_option("--ground", validate.ground,
                  "the floor at this height (file units) along the file's up axis, as a host declares its "
                  "own: stance, dynamics and score use it (default: the clip's estimate for stance and "
                  "dynamics, and offline the file's plane at 0 for floating and penetration unless it "
                  "lies above the hips, a root-centred file: then the estimate; with --realtime the "
                  "estimate for all)")
      ->check(CLI::Validator(
          [](const std::string& text) {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            return end != text.c_str() && *end == 0 && std::isfinite(v) ? std::string()
                                                                          : "'" + text + "' is not a finite height";
          },
          "HEIGHT"));
  val->add_option("--fail-below", validate.fail_below, "exit code 1 when the clip score is below S (0..1)");
  val->add_option("--report", validate.report, "write a self-contained HTML report (plots, 3-D view, summary)");
  val->add_flag("--sto", validate.sto,
                "also write grf.mot + grf.xml (OpenSim ExternalLoads) and joint_moments.sto (OpenSim coordinates)");

  plumb_cli::BatchArgs batch;
  CLI::App* bat = app.add_subcommand("batch", "validate a motion library in parallel: summary.csv + a folder per clip");
  bat->add_option("INPUTS", batch.inputs, "directories (their motion files) or motion files")->required();
  bat->add_option("--out", batch.out_dir, "output directory")->required();
  bat->add_option("--jobs", batch.jobs, "worker threads (default: all cores)")->check(CLI::PositiveNumber);
  add_input_options(bat, &batch.validate.input_options);
  bat->add_option("--sex", batch.validate.subject.sex, "male, female or unspecified (mean of both tables)")
      ->check(CLI::IsMember({"male", "female", "unspecified"}));
  bat->add_option("--map", batch.validate.subject.map_file, "JSON joint map applied to every clip");
  bat->add_option("--cutoff", batch.validate.cutoff_hz, "low-pass cut-off of the kinematics in Hz (default 6)");
  bat->add_option("--contact-method", batch.validate.contact_method, "auto, velocity, amplitude or config")
      ->check(CLI::IsMember({"auto", "velocity", "amplitude", "config"}));
  bat->add_option("--treadmill", batch.validate.treadmill, "auto, off or VX,VY,VZ (belt velocity, file axes, m/s)");
  bat->add_flag("--sto", batch.validate.sto, "also write each clip's OpenSim files (see validate --sto)");

  std::string convert_in, convert_out;
  plumb_cli::InputOptions convert_opts;
  CLI::App* conv = app.add_subcommand("convert", "project a marker file onto the skeleton and write BVH (metres, Y up)");
  conv->add_option("IN", convert_in, "input (.trc, .c3d, .bvh)")->required();
  conv->add_option("OUT", convert_out, "output .bvh")->required();
  add_marker_options(conv, &convert_opts);

  plumb_cli::ExportMjcfArgs mjcf;
  CLI::App* mjx = app.add_subcommand("export-mjcf", "write the body model as MuJoCo MJCF (SI, Z up)");
  mjx->add_option("INPUT", mjcf.input, "motion file (.bvh, .trc, .c3d, .gltf, .glb, .fbx, .dae, ...)")->required();
  mjx->add_option("OUT", mjcf.output, "output .xml")->required();
  add_input_options(mjx, &mjcf.input_options);
  add_marker_options(mjx, &mjcf.input_options);
  add_subject_options(mjx, &mjcf.subject);

  plumb_cli::CorruptArgs corrupt;
  CLI::App* cor = app.add_subcommand("corrupt", "write an implausible (or mildly edited) variant of a BVH clip (docs/corrupt.md)");
  cor->add_option("IN", corrupt.input, "input .bvh")->required();
  cor->add_option("OUT", corrupt.output, "output .bvh (same hierarchy and channels)")->required();
  cor->add_option("--kind", corrupt.kind, "float, sink, slide, fast, jitter, teleport, pop, out_of_phase, in_place; mild: timewarp, noise, shift, reverse")
      ->required();
  cor->add_option("--amount", corrupt.amount, "size of the corruption (unit and default per kind: docs/corrupt.md)");
  cor->add_option("--seed", corrupt.seed, "random seed (jitter, noise, timewarp; pop: which joint)");
  cor->add_option("--other", corrupt.other, "out_of_phase: blend with this .bvh (same hierarchy) instead of the shifted clip");
  cor->add_option("--units", corrupt.units, "units of the file: auto, m, cm, mm, inch, cmu")
      ->check(CLI::IsMember({"auto", "m", "cm", "mm", "inch", "cmu"}));
  cor->add_option("--up", corrupt.up, "up axis of the file: auto, x, y, z")->check(CLI::IsMember({"auto", "x", "y", "z"}));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (!version && app.get_subcommands().empty()) {
    std::fprintf(stderr, "plumb: a subcommand is required (inspect, validate, batch, convert, export-mjcf); see --help\n");
    return 2;
  }
  try {
    if (cor->parsed()) return plumb_cli::run_corrupt(corrupt);
    const std::string plugin_file = plumb_cli::plugin_path(plugin);
    plumb::Library lib(plugin_file.c_str());
    if (version) {
      const uint32_t v = lib.plugin_version();
      std::printf("plumb CLI (ABI header %u.%u.%u), plugin %u.%u.%u: %s\n", PLUMB_VERSION_MAJOR, PLUMB_VERSION_MINOR,
                  PLUMB_VERSION_PATCH, static_cast<unsigned>(PLUMB_VERSION_MAJOR_OF(v)),
                  static_cast<unsigned>(PLUMB_VERSION_MINOR_OF(v)), static_cast<unsigned>(PLUMB_VERSION_PATCH_OF(v)),
                  plugin_file.c_str());
      return 0;
    }
    if (cmd->parsed()) return plumb_cli::run_inspect(inspect, lib);
    if (val->parsed()) return plumb_cli::run_validate(validate, lib);
    if (bat->parsed()) return plumb_cli::run_batch(batch, lib);
    if (conv->parsed()) return plumb_cli::run_convert(convert_in, convert_out, convert_opts);
    if (mjx->parsed()) return plumb_cli::run_export_mjcf(mjcf, lib);
  } catch (const plumb_io::InputError& e) {
    std::fprintf(stderr, "plumb: %s\n", e.what());
    return 2;
  } catch (const plumb::Error& e) {
    std::fprintf(stderr, "plumb: %s: %s\n", cmd->parsed() ? inspect.input.c_str() : validate.input.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plumb: %s\n", e.what());
    return 2;
  }
  return 0;
}
