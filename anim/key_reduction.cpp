// SPDX-License-Identifier: MIT
#include "anim/key_reduction.h"

#include "anim/math.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace xanim::anim {

namespace {

// Per animation: how far from its joint the vertices it moves lie, and how many animated frames
// share the bound along the longest chain through its frame.
struct Share {
  double reach = 0.0;
  double divisor = 1.0;
  // With a hierarchy, an animation that names no frame: the world measure cannot see it, so its
  // channels are held to a third of the bound each (S, R and T together within it) at the shell
  // distance, whatever factor the search tries.
  bool unseen = false;
};

std::vector<Share> shares(const KeyframedAnimationSet& set, const FrameHierarchy* hierarchy,
                          double shell) {
  std::vector<Share> out(set.animation_count(), Share{shell, 1.0, false});
  if (hierarchy == nullptr || hierarchy->empty()) return out;
  const std::size_t n = hierarchy->size();
  std::vector<Mat4> world(n);
  if (!hierarchy->compute_world_from_local(world)) return out;
  auto origin = [&](std::size_t f) { return Vec3(world[f][3]); };
  // The farthest joint of each subtree, from the subtree's own joint.
  std::vector<double> farthest(n, 0.0);
  for (std::size_t g = 0; g < n; ++g) {
    for (std::size_t a = hierarchy->parent(g); a != kNoFrame; a = hierarchy->parent(a)) {
      farthest[a] = std::max(farthest[a], glm::length(origin(g) - origin(a)));
    }
  }
  std::vector<std::size_t> frame_of(set.animation_count(), kNoFrame);
  std::vector<int> animated(n, 0);
  for (std::size_t i = 0; i < set.animation_count(); ++i) {
    std::string_view name;
    set.animation_name(i, &name);
    frame_of[i] = hierarchy->find(name);
    if (frame_of[i] != kNoFrame) animated[frame_of[i]] = 1;
  }
  // Animated frames from the root down to each frame (up) and from it down to its deepest leaf
  // (down): the most that share the bound on a path through it is up + down − itself.
  std::vector<int> up(n, 0), down(n, 0), below(n, 0);
  for (std::size_t f = 0; f < n; ++f) {
    const std::size_t p = hierarchy->parent(f);
    up[f] = animated[f] + (p == kNoFrame ? 0 : up[p]);
  }
  for (std::size_t f = n; f-- > 0;) {
    down[f] = animated[f] + below[f];
    const std::size_t p = hierarchy->parent(f);
    if (p != kNoFrame) below[p] = std::max(below[p], down[f]);
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::size_t f = frame_of[i];
    if (f == kNoFrame) {
      out[i].unseen = true;
      continue;
    }
    out[i].reach = farthest[f] + shell;
    out[i].divisor = std::max(1, up[f] + down[f] - animated[f]);
  }
  return out;
}

// The largest displacement of a vertex at distance `reach` between two values of a channel.
double vector_distance(const Vec3& a, const Vec3& b) {
  return glm::length(a - b);
}

double scale_distance(const Vec3& a, const Vec3& b, double reach) {
  const Vec3 d = glm::abs(a - b);
  return reach * std::max({d.x, d.y, d.z});
}

double rotation_distance(const Quat& a, const Quat& b, double reach) {
  const double la = glm::length(a), lb = glm::length(b);
  if (la == 0.0 || lb == 0.0) return la == lb ? 0.0 : 2.0 * reach;
  const double c = std::min(1.0, std::abs(glm::dot(a, b)) / (la * lb));  // cos(θ/2)
  return 2.0 * reach * std::sqrt(std::max(0.0, 1.0 - c * c));            // 2 r sin(θ/2)
}

// The keys of one channel that interpolation between kept neighbours cannot replace within
// `tolerance`. `interpolate(a, b, s)` is the set's own interpolation, `distance(a, b)` the
// displacement between two values.
template <class Key, class Interpolate, class Distance>
std::vector<Key> reduce_channel(std::span<const Key> keys, double tolerance,
                                Interpolate interpolate, Distance distance) {
  const std::size_t n = keys.size();
  if (n <= 2) return {keys.begin(), keys.end()};
  // Whether keys i and j alone reproduce every key between them, and every midpoint between two
  // consecutive keys, within the tolerance. A step (equal times) is never spanned.
  auto spans = [&](std::size_t i, std::size_t j) {
    const double t0 = keys[i].time_ticks, t1 = keys[j].time_ticks;
    for (std::size_t m = i; m < j; ++m) {
      if (keys[m].time_ticks == keys[m + 1].time_ticks) return false;
    }
    auto approximated = [&](double t) {
      return interpolate(keys[i].value, keys[j].value, (t - t0) / (t1 - t0));
    };
    for (std::size_t m = i; m < j; ++m) {
      if (m > i && distance(approximated(keys[m].time_ticks), keys[m].value) > tolerance) {
        return false;
      }
      const double mid = 0.5 * (keys[m].time_ticks + keys[m + 1].time_ticks);
      if (distance(approximated(mid), interpolate(keys[m].value, keys[m + 1].value, 0.5)) >
          tolerance) {
        return false;
      }
    }
    return true;
  };
  std::vector<Key> kept{keys[0]};
  std::size_t i = 0;
  while (i + 1 < n) {
    std::size_t j = i + 1;
    while (j + 1 < n && spans(i, j + 1)) ++j;
    kept.push_back(keys[j]);
    i = j;
  }
  return kept;
}

std::size_t key_count(const KeyframedAnimationSet& set) {
  std::size_t n = 0;
  for (std::size_t a = 0; a < set.animation_count(); ++a) {
    n += set.scale_key_count(a) + set.rotation_key_count(a) + set.translation_key_count(a);
  }
  return n;
}

std::size_t key_bytes(const KeyframedAnimationSet& set) {
  std::size_t bytes = 0;
  for (std::size_t a = 0; a < set.animation_count(); ++a) {
    bytes += set.scale_key_count(a) * 16 + set.rotation_key_count(a) * 20 +
             set.translation_key_count(a) * 16;
  }
  return bytes;
}

// The set with every channel reduced at `factor` × its share of `bound`; factor < 0 keeps every
// key.
Expected<std::shared_ptr<KeyframedAnimationSet>> reduced_set(const KeyframedAnimationSet& set,
                                                             const std::vector<Share>& share,
                                                             double bound, double factor) {
  std::vector<CallbackKey> callbacks(set.callback_key_count());
  set.get_callback_keys(callbacks);
  auto created =
      KeyframedAnimationSet::create(std::string(set.name()), set.ticks_per_second(), set.playback(),
                                    std::max<std::size_t>(1, set.animation_count()), callbacks);
  if (!created) return unexpected(std::move(created).error());
  std::shared_ptr<KeyframedAnimationSet> out = std::move(*created);
  for (std::size_t a = 0; a < set.animation_count(); ++a) {
    std::string_view name;
    set.animation_name(a, &name);
    const double tolerance =
        share[a].unseen ? std::min(factor, 1.0) * bound / 3.0 : factor * bound / share[a].divisor;
    const double reach = share[a].reach;
    std::vector<VectorKey> s(set.scale_keys(a).begin(), set.scale_keys(a).end());
    std::vector<QuaternionKey> r(set.rotation_keys(a).begin(), set.rotation_keys(a).end());
    std::vector<VectorKey> t(set.translation_keys(a).begin(), set.translation_keys(a).end());
    if (factor >= 0.0) {
      auto vector_lerp = [](const Vec3& x, const Vec3& y, double u) { return lerp(x, y, u); };
      auto quat_slerp = [](const Quat& x, const Quat& y, double u) {
        return slerp_shortest(x, y, u);
      };
      s = reduce_channel<VectorKey>(
          set.scale_keys(a), tolerance, vector_lerp,
          [reach](const Vec3& x, const Vec3& y) { return scale_distance(x, y, reach); });
      r = reduce_channel<QuaternionKey>(
          set.rotation_keys(a), tolerance, quat_slerp,
          [reach](const Quat& x, const Quat& y) { return rotation_distance(x, y, reach); });
      t = reduce_channel<VectorKey>(set.translation_keys(a), tolerance, vector_lerp,
                                    vector_distance);
    }
    if (out->register_animation_srt_keys(name, s, r, t) != D3dxStatus::ok) {
      return unexpected("invalid_call: set \"" + std::string(set.name()) + "\": animation \"" +
                        std::string(name) + "\" cannot be registered again");
    }
  }
  return out;
}

}  // namespace

Expected<KeyReduction> reduce_keys(const KeyframedAnimationSet& set, const CompressTarget& target,
                                   const FrameHierarchy* hierarchy) {
  auto resolved = resolve_target(set, hierarchy, target);
  if (!resolved) return unexpected(std::move(resolved).error());
  const double bound = resolved->bound;
  const std::vector<Share> share = shares(set, hierarchy, resolved->shell_distance);
  ErrorMeasureOptions measure;
  measure.shell_distance = resolved->shell_distance;
  measure.hierarchy = hierarchy;
  measure.keep_series = false;

  struct Attempt {
    std::shared_ptr<KeyframedAnimationSet> set;
    ErrorReport error;
  };
  auto attempt = [&](double factor) -> Expected<Attempt> {
    auto reduced = reduced_set(set, share, bound, factor);
    if (!reduced) return unexpected(std::move(reduced).error());
    auto error = measure_error(set, **reduced, measure);
    if (!error) return unexpected(std::move(error).error());
    return Attempt{std::move(*reduced), std::move(*error)};
  };

  // Every key (factor −1) holds any bound; the shares' factor is searched for the largest that
  // holds it: doubled from 1 while it holds, else halved, then bisected.
  auto best = attempt(-1.0);
  if (!best) return unexpected(std::move(best).error());
  if (bound > 0.0) {
    double good = 0.0, bad = 0.0;
    auto holds = [&](double factor) -> Expected<bool> {
      auto a = attempt(factor);
      if (!a) return unexpected(std::move(a).error());
      if (a->error.max > bound) return false;
      if (key_count(*a->set) <= key_count(*best->set)) best = std::move(*a);
      return true;
    };
    auto first = holds(1.0);
    if (!first) return unexpected(std::move(first).error());
    if (*first) {
      good = 1.0;
      for (double f = 2.0; f <= 64.0; f *= 2.0) {
        auto h = holds(f);
        if (!h) return unexpected(std::move(h).error());
        if (!*h) {
          bad = f;
          break;
        }
        good = f;
      }
    } else {
      bad = 1.0;
      for (double f = 0.5; f >= 1.0 / 64.0; f *= 0.5) {
        auto h = holds(f);
        if (!h) return unexpected(std::move(h).error());
        if (*h) {
          good = f;
          break;
        }
        bad = f;
      }
    }
    for (int step = 0; step < 4 && good > 0.0 && bad > good; ++step) {
      const double mid = 0.5 * (good + bad);
      auto h = holds(mid);
      if (!h) return unexpected(std::move(h).error());
      (*h ? good : bad) = mid;
    }
  }

  KeyReduction out;
  out.set = std::move(best->set);
  out.target = *resolved;
  out.keys_before = key_count(set);
  out.keys_after = key_count(*out.set);
  out.bytes_before = key_bytes(set);
  out.bytes_after = key_bytes(*out.set);
  out.error = std::move(best->error);
  return out;
}

}  // namespace xanim::anim
