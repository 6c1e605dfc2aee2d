// blend_gate: a host that blends two clips frame by frame and lets plumb
// reject the implausible part of the blend (issue 6). Like any host it
// reaches the plugin only through sdk/ (plumb.hpp + loader).
//
//   blend_gate A.bvh B.bvh OUT.bvh [--schedule triangle|ramp|constant] [--weight W]
//              [--low S] [--high S] [--max-rate R] [--lag N] [--start S] [--duration S] [--no-gate]
//              [--trace] [--plugin P]
//
// Every frame: the target weight w of B comes from the schedule; the
// candidate blend (slerp per joint along the arc continuous in time; the
// root's height blended, its horizontal motion integrated from the blended
// displacements, B's start moved horizontally onto A's) is probed. If its frame score is below the gate's
// threshold, a line search (bisection with probe, which leaves the validator
// untouched) finds the largest weight that passes; that pose is stepped and
// written. Weights change by at most --max-rate per second (a jump in weight
// is a jump in pose), so the search is over [prev - d, min(w, prev + d)];
// when nothing there passes the weight goes down as fast as allowed. A alone
// runs through its own validator too: each cut says on how many of its
// frames the base clip itself is below the gate. Hysteresis: after a cut the threshold is --high until a frame passes at
// its target weight, else --low. In flight (as the validator judges the
// last stepped frame) the weight is held and nothing is cut: a changing
// weight cannot keep a flight ballistic. Each run of cut frames is printed with the
// criterion that failed at the target weight, its value and threshold.
//
// Bad input: one line on stderr, exit code 2.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <plumb/plumb.hpp>
#include <plumb_io/bvh.h>
#include <plumb_io/describe.h>

namespace {

using plumb_io::Motion;
using plumb_io::Quat;
using plumb_io::Vec3;

struct Args {
  std::string a, b, out, plugin, schedule = "triangle";
  double weight = 1.0;      // constant schedule / peak of the others
  double low = 0.5;         // gate threshold on the frame score
  double high = 0.7;        // threshold after a cut (hysteresis)
  double max_rate = 1.0;    // largest change of the weight per second (0 to 1 in 1 s)
  double start_s = 0, duration_s = 0;  // 0 = to the end
  bool no_gate = false;     // write the plain blend (for comparison)
  bool trace = false;       // one line per frame on stdout
  uint32_t lag = 0;         // validator latency in frames (plumb_validator_create_info.lag_frames)
};

const char* kLine = "blend_gate";

double rate_of(const plumb_io::Clip& c) {
  if (c.rate_hz > 0) return c.rate_hz;
  const size_t n = c.frame_count();
  return n > 1 ? double(n - 1) / (c.times_s[n - 1] - c.times_s[0]) : 0;
}

// Frames of `m` (excluded ones dropped) in [start, start + duration), times from 0.
Motion trimmed(const Motion& m, double start, double duration) {
  Motion o = m;
  plumb_io::Clip& c = o.clip;
  const size_t n = c.joint_count;
  std::vector<uint8_t> drop(c.frame_count(), 0);
  for (size_t f : m.clip.excluded_frames) drop[f] = 1;
  c.times_s.clear();
  c.root_translation.clear();
  c.rotations.clear();
  c.translations.clear();
  c.excluded_frames.clear();
  c.exclusion_reasons.clear();
  const double t0 = m.clip.times_s.empty() ? 0 : m.clip.times_s.front();
  for (size_t f = 0; f < m.clip.frame_count(); ++f) {
    const double t = m.clip.times_s[f] - t0;
    if (drop[f] || t < start - 1e-9 || (duration > 0 && t >= start + duration - 1e-9)) continue;
    c.times_s.push_back(t);
    c.root_translation.push_back(m.clip.root_translation[f]);
    c.rotations.insert(c.rotations.end(), m.clip.rotations.begin() + f * n, m.clip.rotations.begin() + (f + 1) * n);
    if (!m.clip.translations.empty())
      c.translations.insert(c.translations.end(), m.clip.translations.begin() + f * n,
                            m.clip.translations.begin() + (f + 1) * n);
  }
  if (c.frame_count() < 2) throw plumb_io::InputError(m.source, 0, "fewer than 2 frames in --start/--duration");
  const double s0 = c.times_s.front();
  for (double& t : c.times_s) t -= s0;
  return o;
}

// B resampled at A's frames (B's rate may differ), converted to A's units,
// its start moved horizontally onto A's start.
struct Resampled {
  std::vector<Vec3> root;
  std::vector<Quat> rot;
};
Resampled resample(const Motion& a, const Motion& b) {
  const size_t n = a.clip.joint_count, nb = b.clip.frame_count();
  const double ratio = rate_of(b.clip) / rate_of(a.clip);
  const double scale = b.conventions.metres_per_unit / a.conventions.metres_per_unit;
  const int up = static_cast<int>(a.conventions.up_axis);
  Resampled r;
  const size_t frames = std::min(a.clip.frame_count(), static_cast<size_t>(double(nb - 1) / ratio) + 1);
  r.root.resize(frames);
  r.rot.resize(frames * n);
  for (size_t f = 0; f < frames; ++f) {
    const double u = std::min(double(f) * ratio, double(nb - 1));
    const size_t i = static_cast<size_t>(u), k = std::min(i + 1, nb - 1);
    const double w = u - double(i);
    r.root[f] = ((1 - w) * b.clip.root_translation[i] + w * b.clip.root_translation[k]) * scale;
    for (size_t j = 0; j < n; ++j)
      r.rot[f * n + j] = b.clip.rotations[i * n + j].slerp(w, b.clip.rotations[k * n + j]).normalized();
  }
  Vec3 align = a.clip.root_translation[0] - r.root[0];
  align[up] = 0;
  for (Vec3& p : r.root) p += align;
  return r;
}

// The ground height (m, along up) that plumb's offline analysis of `m` finds.
double ground_height_m(const plumb::Library& lib, const plumb::Model& model, const Motion& m) {
  const plumb_io::Clip& c = m.clip;
  const size_t n = c.joint_count, frames = c.frame_count();
  std::vector<double> roots(3 * frames), rots(4 * frames * n), trans;
  for (size_t f = 0; f < frames; ++f) {
    for (int d = 0; d < 3; ++d) roots[3 * f + d] = c.root_translation[f][d];
    for (size_t j = 0; j < n; ++j) {
      const Quat& q = c.rotations[f * n + j];
      double* o = &rots[4 * (f * n + j)];
      o[0] = q.w(); o[1] = q.x(); o[2] = q.y(); o[3] = q.z();
    }
  }
  if (!c.translations.empty()) {
    trans.resize(3 * frames * n);
    for (size_t i = 0; i < frames * n; ++i)
      for (int d = 0; d < 3; ++d) trans[3 * i + d] = c.translations[i][d];
  }
  plumb_clip_desc cd{};
  cd.struct_size = sizeof cd;
  cd.frame_count = static_cast<uint32_t>(frames);
  cd.times_s = c.times_s.data();
  cd.root_translations = roots.data();
  cd.rotations = rots.data();
  cd.translations = trans.empty() ? nullptr : trans.data();
  plumb_analysis_info ai{};
  ai.struct_size = sizeof ai;
  plumb_analysis* an = nullptr;
  plumb_message msg{};
  const plumb_core_v1& core = lib.core();
  if (core.analysis_create(model.get(), &ai, &cd, &an, &msg) != PLUMB_OK)
    throw plumb_io::InputError(m.source, 0, std::string("analysis: ") + msg.text);
  plumb_analysis_summary sum{};
  sum.struct_size = sizeof sum;
  const plumb_status s = core.analysis_get_summary(an, &sum);
  core.analysis_destroy(an);
  if (s != PLUMB_OK) throw plumb_io::InputError(m.source, 0, "analysis summary failed");
  return sum.ground_height_m;
}

double schedule(const Args& a, double t, double duration) {
  const double x = duration > 0 ? std::clamp(t / duration, 0.0, 1.0) : 0;
  if (a.schedule == "constant") return a.weight;
  if (a.schedule == "ramp") return a.weight * x;
  return a.weight * (1 - std::abs(2 * x - 1));  // triangle: 0 -> W at mid-clip -> 0
}

struct Cut {        // a run of frames whose weight was cut or that were rejected
  size_t first = 0, last = 0;
  double min_target = 1, max_target = 0, min_accepted = 1, max_accepted = 0;
  size_t base_fails = 0;  // frames where A alone (own validator) is below the gate too
  double worst_score = 2;
  plumb_criterion criterion = -1;
  double value = 0, threshold = 0, gate = 0;
};

int run(const Args& args) {
  if (!(args.low >= 0 && args.low <= 1 && args.high >= args.low && args.high <= 1))
    throw plumb_io::InputError("--low/--high", 0, "need 0 <= low <= high <= 1");
  if (!(args.max_rate > 0)) throw plumb_io::InputError("--max-rate", 0, "must be > 0 (per second)");
  if (!(args.weight >= 0 && args.weight <= 1)) throw plumb_io::InputError("--weight", 0, "must be in [0, 1]");
  if (args.schedule != "triangle" && args.schedule != "ramp" && args.schedule != "constant")
    throw plumb_io::InputError("--schedule", 0, "'" + args.schedule + "' is not triangle, ramp or constant");
  const Motion a = trimmed(plumb_io::read_bvh(args.a), args.start_s, args.duration_s);
  const Motion b = trimmed(plumb_io::read_bvh(args.b), args.start_s, args.duration_s);
  if (a.skeleton.parents != b.skeleton.parents)
    throw plumb_io::InputError(args.b, 0, "another hierarchy than " + args.a + " (" +
                                              std::to_string(b.skeleton.joint_count()) + " joints vs " +
                                              std::to_string(a.skeleton.joint_count()) + "): cannot blend");
  if (a.conventions.up_axis != b.conventions.up_axis)
    throw plumb_io::InputError(args.b, 0, "another up axis than " + args.a);
  const Resampled rb = resample(a, b);
  const size_t n = a.clip.joint_count, frames = rb.root.size();

  plumb::Library lib(args.plugin.empty() ? nullptr : args.plugin.c_str());
  const plumb_io::ModelDescription desc(a, plumb_io::SubjectOptions{});
  const plumb::Model model(lib, desc.info());
  // The ground: as plumb's offline analysis estimates it from A (the
  // validator's default, the file's origin plane, is where few captures
  // put their floor).
  const double ground_m = ground_height_m(lib, model, a);
  const int up = static_cast<int>(a.conventions.up_axis);
  plumb_ground ground{};
  ground.struct_size = sizeof ground;
  ground.kind = PLUMB_GROUND_PLANE;
  ground.point[up] = ground_m / a.conventions.metres_per_unit;
  ground.normal[up] = 1;
  plumb_validator_create_info vi{};
  vi.ground = &ground;
  vi.struct_size = sizeof vi;
  vi.lag_frames = args.lag;
  vi.output_frame = PLUMB_OUTPUT_HOST_AXES;
  vi.frame_rate_hz = rate_of(a.clip);
  plumb::Validator v(model, &vi);
  plumb::FrameResult res(static_cast<uint32_t>(n));
  std::vector<plumb_criterion_info> info(PLUMB_CRITERION_COUNT);
  for (int k = 0; k < PLUMB_CRITERION_COUNT; ++k) {
    info[k].struct_size = sizeof info[k];
    lib.core().criterion_info(k, &info[k]);
  }

  // The accepted motion, built frame by frame.
  Motion out = a;
  plumb_io::Clip& oc = out.clip;
  oc.times_s.resize(frames);
  oc.root_translation.resize(frames);
  oc.rotations.resize(frames * n);
  if (!oc.translations.empty()) oc.translations.resize(frames * n);
  plumb_io::PoseBuffer pose(n);
  // B's rotation of each joint with the sign that keeps the arc from A's
  // continuous in time (the shortest arc of each frame flips where the two
  // turn more than 180 deg apart: the blend would spin 180 deg in a frame).
  std::vector<Quat> qb_arc(frames * n);
  {
    std::vector<Quat> prev_rel(n, Quat::Identity());
    for (size_t f = 0; f < frames; ++f)
      for (size_t j = 0; j < n; ++j) {
        const Quat& qa = a.clip.rotations[f * n + j];
        Quat qb = rb.rot[f * n + j];
        const Quat rel = qa.conjugate() * qb;
        if (f == 0 ? qa.dot(qb) < 0 : rel.coeffs().dot(prev_rel[j].coeffs()) < 0) qb.coeffs() = -qb.coeffs();
        prev_rel[j] = qa.conjugate() * qb;
        qb_arc[f * n + j] = qb;
      }
  }
  auto put = [&](size_t f, double w) {  // candidate at weight w into frame f
    // The root: its height blended, its horizontal motion integrated from
    // the blended displacements (blending horizontal positions would move
    // the root by the change of weight times the distance between A's and
    // B's roots, metres apart after a few seconds: every change of the
    // weight's rate would be a jump in the root's velocity).
    const Vec3 pa = a.clip.root_translation[f], pb = rb.root[f];
    Vec3 r = (1 - w) * pa + w * pb;
    if (f > 0) {
      const Vec3 step = (1 - w) * (pa - a.clip.root_translation[f - 1]) + w * (pb - rb.root[f - 1]);
      for (int d = 0; d < 3; ++d)
        if (d != up) r[d] = oc.root_translation[f - 1][d] + step[d];
    }
    oc.root_translation[f] = r;
    for (size_t j = 0; j < n; ++j)
      oc.rotations[f * n + j] = plumb_io::slerp_along(a.clip.rotations[f * n + j], qb_arc[f * n + j], w);
  };
  auto probe = [&](size_t f, double w) {
    put(f, w);
    if (v.probe(pose.set(oc, f), res.get()) != PLUMB_OK)
      throw plumb_io::InputError(args.a, 0, std::string("probe: ") + v.last_error());
    return res->score;  // NaN: not judged yet (too few frames)
  };
  auto passes = [](double score, double gate) { return !(score < gate); };  // NaN passes

  const double duration = a.clip.times_s[frames - 1];
  // A alone through its own validator: where the score already rejects the
  // base clip, the blend is not to blame (reported beside each cut).
  std::vector<uint8_t> a_fails(frames, 0);
  size_t a_failing = 0;
  {
    plumb::Validator va(model, &vi);
    plumb_io::PoseBuffer pa(n);
    for (size_t f = 0; f < frames; ++f) {
      if (va.step(pa.set(a.clip, f), res.get()) != PLUMB_OK)
        throw plumb_io::InputError(args.a, 0, std::string("step: ") + va.last_error());
      a_fails[f] = !passes(res->score, args.low);
      a_failing += a_fails[f];
    }
  }
  const double max_step = args.max_rate / rate_of(a.clip);  // weight change per frame
  bool strict = false;  // hysteresis state
  bool airborne = false;  // the last stepped frame had no contact (flight)
  struct Held {           // a run of flight frames whose weight was held
    size_t first, last;
    double weight, worst_score;
    plumb_criterion criterion;
  };
  std::vector<Held> held_runs;
  bool in_held = false;
  size_t held_frames = 0;
  std::vector<Cut> cuts;
  Cut cur;
  bool in_cut = false;
  size_t cut_frames = 0;
  std::map<std::string, size_t> by_criterion;
  std::vector<double> accepted_w(frames, 0);
  for (size_t f = 0; f < frames; ++f) {
    oc.times_s[f] = a.clip.times_s[f];
    const double target = schedule(args, oc.times_s[f], duration);
    const double gate = strict ? args.high : args.low;
    // Weights reachable from the previous frame's (a jump in weight is a
    // jump in pose): [lo, hi], hi as close to the target as the rate allows.
    const double prev = f > 0 ? accepted_w[f - 1] : target;
    const double lo = std::max(0.0, prev - max_step);
    const double hi = std::clamp(target, lo, prev + max_step);
    double w = hi;
    bool cut = false;
    // In flight nothing the body does changes its CoM acceleration (g), but
    // a changing weight would (by w'' (c_B - c_A) + 2 w' (c_B' - c_A')): a
    // cut in flight makes the flight less ballistic, never more. So while
    // the validator judges the last stepped frame as a flight, the weight
    // is held and nothing is cut.
    const bool held = !args.no_gate && airborne;
    if (held) w = prev;
    plumb_criterion why = -1;
    double why_score = 0, why_value = 0, why_threshold = 0;
    if (!args.no_gate && !airborne) {
      const double s = probe(f, hi);
      if (!passes(s, gate)) {
        cut = true;
        why = res->worst_criterion;
        why_score = s;
        if (why >= 0 && why < PLUMB_CRITERION_COUNT) {
          why_value = res->criteria[why].value;
          why_threshold = res->criteria[why].threshold;
        }
        w = lo;  // nothing passes: down as fast as allowed
        if (hi > lo && passes(probe(f, lo), gate)) {
          double l = lo, h = hi;
          for (int it = 0; it < 7; ++it) {  // to within (hi - lo) / 128
            const double mid = 0.5 * (l + h);
            (passes(probe(f, mid), gate) ? l : h) = mid;
          }
          w = l;
        }
      }
    }
    put(f, w);
    const bool base_fails = a_fails[f];
    accepted_w[f] = w;
    if (v.step(pose.set(oc, f), res.get()) != PLUMB_OK)
      throw plumb_io::InputError(args.a, 0, std::string("step: ") + v.last_error());
    {
      // A flight as the validator judges it: unexplained_wrench judged
      // against its flight threshold (every foot point 10 cm clear of the
      // ground, docs/score.md). Not the contact states: with A's ground the
      // real-time detector reports no foot contact on 207 of the walk's
      // own 839 frames, never in flight.
      const plumb_criterion_score& uw = res->criteria[PLUMB_CRITERION_UNEXPLAINED_WRENCH];
      airborne = (res->valid & PLUMB_VALID_SCORE) && uw.assessable &&
                 uw.threshold != info[PLUMB_CRITERION_UNEXPLAINED_WRENCH].threshold;
    }
    if (args.trace) {
      const plumb_criterion c = res->worst_criterion;
      std::printf("frame %zu t %.3f target %.3f accepted %.3f%s score %.3f (%s)%s\n", f, oc.times_s[f], target, w,
                  base_fails ? " (A alone fails)" : "", res->score, c >= 0 && c < PLUMB_CRITERION_COUNT ? info[c].name : "-",
                  airborne ? " flight" : "");
    }
    if (held) {
      if (!in_held) held_runs.push_back(Held{f, f, w, 2.0, -1});
      in_held = true;
      Held& h = held_runs.back();
      h.last = f;
      h.weight = w;
      ++held_frames;
      if (res->score < h.worst_score) {
        h.worst_score = res->score;
        h.criterion = res->worst_criterion;
      }
    } else {
      in_held = false;
    }
    strict = cut;
    if (cut) {
      ++cut_frames;
      if (!in_cut) {
        cur = Cut{};
        cur.first = f;
        in_cut = true;
      }
      cur.last = f;
      cur.min_target = std::min(cur.min_target, target);
      cur.max_target = std::max(cur.max_target, target);
      cur.min_accepted = std::min(cur.min_accepted, w);
      cur.max_accepted = std::max(cur.max_accepted, w);
      cur.base_fails += base_fails;
      if (why_score < cur.worst_score) {
        cur.worst_score = why_score;
        cur.criterion = why;
        cur.value = why_value;
        cur.threshold = why_threshold;
        cur.gate = gate;
      }
      if (why >= 0 && why < PLUMB_CRITERION_COUNT) ++by_criterion[info[why].name];
    } else if (in_cut) {
      cuts.push_back(cur);
      in_cut = false;
    }
  }
  if (in_cut) cuts.push_back(cur);

  std::printf("%s: %s + %s, %zu frames at %g Hz, schedule %s (peak weight %g), gate %g (%g after a cut)%s; "
              "ground %.4f m (plumb's estimate from A), lag %u\n",
              kLine, args.a.c_str(), args.b.c_str(), frames, rate_of(a.clip), args.schedule.c_str(), args.weight,
              args.low, args.high, args.no_gate ? ", gate OFF" : "", ground_m, args.lag);
  for (const Cut& c : cuts) {
    const bool named = c.criterion >= 0 && c.criterion < PLUMB_CRITERION_COUNT;
    std::printf("rejected frames %zu-%zu (%.3f-%.3f s): weight %.2f-%.2f cut to %.2f-%.2f%s; worst: frame score %.3f "
                "< %.2f, criterion %s value %.4g %s threshold %.4g %s\n",
                c.first, c.last, oc.times_s[c.first], oc.times_s[c.last], c.min_target, c.max_target, c.min_accepted,
                c.max_accepted,
                c.base_fails ? (" (A alone below the gate on " + std::to_string(c.base_fails) + " of them)").c_str() : "",
                c.worst_score, c.gate, named ? info[c.criterion].name : "none", c.value,
                named ? info[c.criterion].unit : "", c.threshold, named ? info[c.criterion].unit : "");
  }
  for (const Held& h : held_runs) {
    if (!(h.worst_score < args.low)) continue;
    const bool named = h.criterion >= 0 && h.criterion < PLUMB_CRITERION_COUNT;
    std::printf("held in flight frames %zu-%zu (%.3f-%.3f s): weight held at %.2f (in flight a changing weight "
                "cannot stay ballistic, nothing is cut); lowest frame score %.3f, criterion %s\n",
                h.first, h.last, oc.times_s[h.first], oc.times_s[h.last], h.weight, h.worst_score,
                named ? info[h.criterion].name : "none");
  }
  plumb_clip_score cs{};
  cs.struct_size = sizeof cs;
  lib.core().validator_get_clip_score(v.get(), &cs);
  std::printf("%s: %zu of %zu frames cut in %zu runs, %zu held in flight (A alone is below the gate on %zu frames);",
              kLine, cut_frames, frames, cuts.size(), held_frames, a_failing);
  for (const auto& [name, count] : by_criterion) std::printf(" %s %zu", name.c_str(), count);
  std::printf("; accepted motion clip score %.3f\n", cs.score);

  plumb_io::BvhWriteOptions wo;
  wo.from = a.conventions;
  plumb_io::write_bvh(args.out, out.skeleton, oc, wo);
  std::printf("%s: written %s\n", kLine, args.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"blend_gate: blend two clips and reject what plumb finds implausible"};
  Args args;
  app.add_option("A", args.a, "base clip (.bvh)")->required();
  app.add_option("B", args.b, "clip blended in (.bvh, same hierarchy)")->required();
  app.add_option("OUT", args.out, "accepted motion (.bvh)")->required();
  app.add_option("--schedule", args.schedule, "weight of B over time: triangle (0, W, 0), ramp (0 to W), constant (W)");
  app.add_option("--weight", args.weight, "W, the peak weight of B (default 1)");
  app.add_option("--low", args.low, "gate: least frame score accepted (default 0.5)");
  app.add_option("--high", args.high, "gate after a cut, until a frame passes at its target weight (default 0.7)");
  app.add_option("--max-rate", args.max_rate, "largest weight change per second (default 1: 0 to 1 in 1 s)");
  app.add_option("--start", args.start_s, "first second used of each clip");
  app.add_option("--duration", args.duration_s, "seconds used (default: to the end)");
  app.add_flag("--no-gate", args.no_gate, "write the plain blend (no probe, no cut)");
  app.add_option("--lag", args.lag, "validator latency in frames (<= 16): results describe frame t - lag");
  app.add_flag("--trace", args.trace, "print every frame: target and accepted weight, frame score, criterion");
  app.add_option("--plugin", args.plugin, "path to libplumb.so");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return run(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", kLine, e.what());
    return 2;
  }
}
