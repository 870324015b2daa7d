// SPDX-License-Identifier: MIT
#include "anim/compression_error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace xanim::anim {

namespace {

// The error of one output: the largest distance between the images of the six virtual vertices
// ±s·e_k under the two matrices. (A − B)·(±s e_k, 1) = d ± s c_k, with d the difference of the
// translations and c_k of column k.
double vertex_error(const Mat4& a, const Mat4& b, double shell) {
  const glm::dvec3 d = glm::dvec3(a[3]) - glm::dvec3(b[3]);
  double worst = 0.0;
  for (int k = 0; k < 3; ++k) {
    const glm::dvec3 c = (glm::dvec3(a[k]) - glm::dvec3(b[k])) * shell;
    worst = std::max({worst, glm::length(d + c), glm::length(d - c)});
  }
  return worst;
}

double nearest_rank(std::vector<double>& v, double fraction) {
  if (v.empty()) return 0.0;
  const auto rank = static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(v.size())));
  const std::size_t i = std::min(v.size() - 1, rank == 0 ? 0 : rank - 1);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  return v[i];
}

}  // namespace

double model_size(const KeyframedAnimationSet& set, const FrameHierarchy* hierarchy) {
  glm::dvec3 lo(0.0);
  glm::dvec3 hi(0.0);
  bool any = false;
  auto add = [&](const glm::dvec3& p) {
    if (!any) {
      lo = hi = p;
      any = true;
    }
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  };
  if (hierarchy != nullptr && !hierarchy->empty()) {
    std::vector<Mat4> world(hierarchy->size());
    (void)hierarchy->compute_world_from_local(world);
    for (const Mat4& m : world) add(glm::dvec3(m[3]));
  } else {
    add(glm::dvec3(0.0));
    for (std::size_t a = 0; a < set.animation_count(); ++a) {
      for (const VectorKey& k : set.translation_keys(a)) add(k.value);
    }
  }
  const glm::dvec3 extent = hi - lo;
  const double h = std::max({extent.x, extent.y, extent.z});
  return std::isfinite(h) && h > 0.0 ? h : 1.0;
}

std::vector<double> error_grid_s(const KeyframedAnimationSet& original, int subdivisions) {
  std::vector<double> ticks;
  for (std::size_t a = 0; a < original.animation_count(); ++a) {
    for (const VectorKey& k : original.scale_keys(a)) ticks.push_back(k.time_ticks);
    for (const QuaternionKey& k : original.rotation_keys(a)) ticks.push_back(k.time_ticks);
    for (const VectorKey& k : original.translation_keys(a)) ticks.push_back(k.time_ticks);
  }
  ticks.push_back(original.period_ticks());
  std::sort(ticks.begin(), ticks.end());
  ticks.erase(std::unique(ticks.begin(), ticks.end()), ticks.end());
  const int n = std::max(1, subdivisions);
  std::vector<double> out;
  out.reserve(ticks.size() * static_cast<std::size_t>(n));
  const double tps = original.ticks_per_second();
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    out.push_back(ticks[i] / tps);
    if (i + 1 == ticks.size()) break;
    for (int j = 1; j < n; ++j) {
      const double t = ticks[i] + (ticks[i + 1] - ticks[i]) * j / n;
      out.push_back(t / tps);
    }
  }
  // Division can make neighbours equal or reorder them by an ulp; the grid stays a set.
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

Expected<ErrorReport> measure_error(const KeyframedAnimationSet& original,
                                    const AnimationSet& candidate,
                                    const ErrorMeasureOptions& options) {
  if (!std::isfinite(options.shell_distance) || !(options.shell_distance > 0.0)) {
    return unexpected("invalid_call: error measure: the shell distance must be finite and > 0");
  }
  if (options.subdivisions < 1) {
    return unexpected("invalid_call: error measure: subdivisions must be ≥ 1");
  }
  // Original animation → candidate animation, by name.
  const std::size_t count = original.animation_count();
  std::vector<std::size_t> in_candidate(count);
  for (std::size_t a = 0; a < count; ++a) {
    std::string_view name;
    (void)original.animation_name(a, &name);
    if (candidate.animation_index(name, &in_candidate[a]) != D3dxStatus::ok) {
      return unexpected("invalid_call: error measure: the candidate set \"" +
                        std::string(candidate.name()) + "\" has no animation \"" +
                        std::string(name) + "\"");
    }
  }

  ErrorReport report;
  report.times_s = error_grid_s(original, options.subdivisions);
  const FrameHierarchy* h = options.hierarchy;
  const std::size_t outputs = h != nullptr ? h->size() : count;
  // Which frame each animation drives (first of its name), and the reverse.
  std::vector<std::size_t> frame_of(count, kNoFrame);
  report.outputs.resize(outputs);
  if (h != nullptr) {
    for (std::size_t f = 0; f < outputs; ++f) report.outputs[f].name = std::string(h->name(f));
    for (std::size_t a = 0; a < count; ++a) {
      std::string_view name;
      (void)original.animation_name(a, &name);
      frame_of[a] = h->find(name);
      if (frame_of[a] != kNoFrame) report.outputs[frame_of[a]].animated = true;
    }
  } else {
    for (std::size_t a = 0; a < count; ++a) {
      std::string_view name;
      (void)original.animation_name(a, &name);
      report.outputs[a].name = std::string(name);
      report.outputs[a].animated = true;
    }
  }

  const std::size_t times = report.times_s.size();
  if (options.keep_series) report.errors.assign(outputs, std::vector<double>(times, 0.0));
  std::vector<double> all(outputs * times);  // [output × times + time]
  std::vector<Mat4> local_a(outputs);
  std::vector<Mat4> local_b(outputs);
  std::vector<Mat4> world_a(outputs);
  std::vector<Mat4> world_b(outputs);
  for (std::size_t ti = 0; ti < times; ++ti) {
    const double t = report.times_s[ti];
    if (h != nullptr) {
      for (std::size_t f = 0; f < outputs; ++f) local_a[f] = local_b[f] = h->parent_from_local(f);
    }
    for (std::size_t a = 0; a < count; ++a) {
      const std::size_t o = h != nullptr ? frame_of[a] : a;
      if (o == kNoFrame) continue;
      Srt sa;
      Srt sb;
      (void)original.sample_srt(t, a, &sa);
      (void)candidate.sample_srt(t, in_candidate[a], &sb);
      local_a[o] = matrix_from_srt(sa);
      local_b[o] = matrix_from_srt(sb);
    }
    const std::vector<Mat4>* pose_a = &local_a;
    const std::vector<Mat4>* pose_b = &local_b;
    if (h != nullptr) {
      for (std::size_t f = 0; f < outputs; ++f) {
        const std::size_t parent = h->parent(f);
        world_a[f] = parent == kNoFrame ? local_a[f] : world_a[parent] * local_a[f];
        world_b[f] = parent == kNoFrame ? local_b[f] : world_b[parent] * local_b[f];
      }
      pose_a = &world_a;
      pose_b = &world_b;
    }
    for (std::size_t o = 0; o < outputs; ++o) {
      const double e = vertex_error((*pose_a)[o], (*pose_b)[o], options.shell_distance);
      OutputError& out = report.outputs[o];
      if (ti == 0 || e > out.max) {
        out.max = e;
        out.max_time_s = t;
      }
      if (options.keep_series) report.errors[o][ti] = e;
      all[o * times + ti] = e;
    }
  }
  for (std::size_t o = 0; o < outputs; ++o) {
    OutputError& out = report.outputs[o];
    std::vector<double> v(all.begin() + static_cast<std::ptrdiff_t>(o * times),
                          all.begin() + static_cast<std::ptrdiff_t>((o + 1) * times));
    out.p99 = nearest_rank(v, 0.99);
    if (o == 0 || out.max > report.max) {
      report.max = out.max;
      report.max_output = o;
      report.max_time_s = out.max_time_s;
    }
  }
  report.p99 = nearest_rank(all, 0.99);
  return report;
}

}  // namespace xanim::anim
