// SPDX-License-Identifier: MIT
#include "anim/keyframed_set.h"

#include "anim/internal/animation_lookup.h"

#include <algorithm>
#include <cmath>

namespace xanim::anim {

namespace {

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool finite(const Quat& q) {
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}
// Key times must be finite and ≥ 0: the period is the largest key time (SEMANTICS 1.2), and a
// negative or NaN time would make it, and every periodic position, meaningless.
bool valid_time(double ticks) {
  return std::isfinite(ticks) && ticks >= 0.0;
}
template <class Key>
bool valid_key(const Key& k) {
  return valid_time(k.time_ticks) && finite(k.value);
}

template <class Key>
bool valid_keys(std::span<const Key> keys) {
  return std::all_of(keys.begin(), keys.end(), [](const Key& k) { return valid_key(k); });
}

template <class Key>
std::vector<Key> sorted_copy(std::span<const Key> keys) {
  std::vector<Key> out(keys.begin(), keys.end());
  // SEMANTICS 1.1: stable, because real files carry out-of-order keys and keys at one time must
  // keep their order (1.4: with equal times the later key wins, a step).
  std::stable_sort(out.begin(), out.end(),
                   [](const Key& a, const Key& b) { return a.time_ticks < b.time_ticks; });
  return out;
}

// Why a hint: a frame loop advances a little each time, so the next lookup almost always lands in
// the same interval or the next one. Checking those two first makes playback O(1) per channel;
// the binary search (SEMANTICS 1.4: never a linear scan) handles jumps, loops and ping-pong
// turns. The hint only decides where to look: the checks are exact comparisons, so every hint
// finds the same interval and hinted sampling equals unhinted sampling bit for bit (the contract
// of AnimationSet::sample_srt_hinted that lets the controller keep hints as a cache).
// The interval [i, i + 1] holding tick t, for t strictly inside the keys (so there are at
// least two, and the later key's time is greater than the earlier's: no division by zero, and
// equal times resolve to the later key, a step). `hint` is where the last lookup ended: checked
// first, then its successor, then a binary search.
template <class Key>
std::size_t find_interval(const std::vector<Key>& keys, double t, std::uint32_t* hint) {
  const std::size_t n = keys.size();
  if (hint != nullptr) {
    const std::size_t c = *hint;
    if (c + 1 < n && keys[c].time_ticks <= t) {
      if (t < keys[c + 1].time_ticks) return c;
      if (c + 2 < n && t < keys[c + 2].time_ticks) {
        *hint = static_cast<std::uint32_t>(c + 1);
        return c + 1;
      }
    }
  }
  const auto after = std::upper_bound(
      keys.begin(), keys.end(), t, [](double time, const Key& k) { return time < k.time_ticks; });
  const auto i = static_cast<std::size_t>(after - keys.begin()) - 1;
  if (hint != nullptr) *hint = static_cast<std::uint32_t>(i);
  return i;
}

// SEMANTICS 1.4 for a scale or translation channel; `identity` for an empty list.
Vec3 sample_vector(const std::vector<VectorKey>& keys, double t, const Vec3& identity,
                   std::uint32_t* hint) {
  if (keys.empty()) return identity;
  if (t <= keys.front().time_ticks) return keys.front().value;
  if (t >= keys.back().time_ticks) return keys.back().value;
  const std::size_t i = find_interval(keys, t, hint);
  const VectorKey& k0 = keys[i];
  const VectorKey& k1 = keys[i + 1];
  return lerp(k0.value, k1.value, (t - k0.time_ticks) / (k1.time_ticks - k0.time_ticks));
}

template <class Key>
D3dxStatus copy_keys(const std::vector<Key>& keys, std::span<Key> out) {
  if (out.size() < keys.size()) return D3dxStatus::invalid_call;
  std::copy(keys.begin(), keys.end(), out.begin());
  return D3dxStatus::ok;
}

template <class Key>
D3dxStatus get_key(const std::vector<Key>& keys, std::size_t key, Key* out) {
  if (out == nullptr || key >= keys.size()) return D3dxStatus::invalid_call;
  *out = keys[key];
  return D3dxStatus::ok;
}

template <class Key>
D3dxStatus set_key(std::vector<Key>& keys, std::size_t key, const Key& value) {
  if (key >= keys.size() || !valid_key(value)) return D3dxStatus::invalid_call;
  // An edited key must stay between its neighbours: re-sorting would renumber the keys under a
  // caller who addresses them by index.
  if (key > 0 && value.time_ticks < keys[key - 1].time_ticks) return D3dxStatus::invalid_call;
  if (key + 1 < keys.size() && value.time_ticks > keys[key + 1].time_ticks) {
    return D3dxStatus::invalid_call;
  }
  keys[key] = value;
  return D3dxStatus::ok;
}

template <class Key>
D3dxStatus erase_key(std::vector<Key>& keys, std::size_t key) {
  if (key >= keys.size()) return D3dxStatus::invalid_call;
  keys.erase(keys.begin() + static_cast<std::ptrdiff_t>(key));
  return D3dxStatus::ok;
}

// (position, ordinal) lexicographic order of callback occurrences.
bool after_cursor(double pos, std::int64_t ord, const CallbackCursor& c) {
  return pos > c.position_s || (pos == c.position_s && ord > c.ordinal);
}
bool before_cursor(double pos, std::int64_t ord, const CallbackCursor& c) {
  return pos < c.position_s || (pos == c.position_s && ord < c.ordinal);
}

}  // namespace

Expected<std::shared_ptr<KeyframedAnimationSet>> KeyframedAnimationSet::create(
    std::string name, double ticks_per_second, Playback playback, std::size_t max_animations,
    std::span<const CallbackKey> callback_keys) {
  // "invalid_call" first: the D3DX call this mirrors returns D3DERR_INVALIDCALL here.
  // The tick rate maps every key time to seconds (seconds = ticks / ticks_per_second); zero,
  // negative or NaN would make every position NaN or infinite, so it is refused here, not sampled
  // later.
  const std::string where = "invalid_call: animation set \"" + name + "\": ";
  if (!std::isfinite(ticks_per_second) || !(ticks_per_second > 0.0)) {
    return unexpected(where + "ticks per second must be finite and > 0, got " +
                      std::to_string(ticks_per_second));
  }
  if (max_animations == 0) return unexpected(where + "max_animations must be > 0");
  if (playback != Playback::loop && playback != Playback::once && playback != Playback::pingpong) {
    return unexpected(where + "unknown playback " + std::to_string(static_cast<int>(playback)));
  }
  for (std::size_t i = 0; i < callback_keys.size(); ++i) {
    if (!valid_time(callback_keys[i].time_ticks)) {
      return unexpected(where + "callback key " + std::to_string(i) +
                        " has a negative or non-finite time");
    }
  }
  return std::shared_ptr<KeyframedAnimationSet>(new KeyframedAnimationSet(
      std::move(name), ticks_per_second, playback, max_animations, callback_keys));
}

KeyframedAnimationSet::KeyframedAnimationSet(std::string name, double ticks_per_second,
                                             Playback playback, std::size_t max_animations,
                                             std::span<const CallbackKey> callback_keys)
    : name_(std::move(name)),
      ticks_per_second_(ticks_per_second),
      playback_(playback),
      max_animations_(max_animations),
      callback_keys_(callback_keys.begin(), callback_keys.end()) {
  animations_.reserve(max_animations);
  on_callbacks_changed();
}

void KeyframedAnimationSet::on_keys_changed() {
  // SEMANTICS 1.2: the period covers every S, R, T key of every animation and every callback key,
  // so a callback after the last pose key still lies inside the loop. Keys are sorted, so each
  // list's last key is its latest.
  double latest = 0.0;
  for (const Animation& a : animations_) {
    if (!a.scale.empty()) latest = std::max(latest, a.scale.back().time_ticks);
    if (!a.rotation.empty()) latest = std::max(latest, a.rotation.back().time_ticks);
    if (!a.translation.empty()) latest = std::max(latest, a.translation.back().time_ticks);
  }
  for (const CallbackKey& k : callback_keys_) latest = std::max(latest, k.time_ticks);
  period_ticks_ = latest;
}

void KeyframedAnimationSet::on_callbacks_changed() {
  // The callback keys stay in the caller's order (get/set_callback_key address them by index); the
  // occurrence search reads a sorted copy in seconds, stable so keys at one time keep their order
  // (2.3: each fires once, in key order).
  std::vector<std::size_t> order(callback_keys_.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return callback_keys_[a].time_ticks < callback_keys_[b].time_ticks;
  });
  sorted_callbacks_.clear();
  for (std::size_t i : order) {
    sorted_callbacks_.push_back(
        {callback_keys_[i].time_ticks / ticks_per_second_, callback_keys_[i].payload});
  }
  on_keys_changed();
}

double KeyframedAnimationSet::periodic_position_s(double position_s) const {
  return periodic_position(playback_, period_s(), position_s);
}

double KeyframedAnimationSet::reset_position_s(double position_s) const {
  return reset_position(playback_, period_s(), position_s);
}

D3dxStatus KeyframedAnimationSet::animation_index(std::string_view name, std::size_t* index) const {
  return internal::animation_index_by_name(animations_, name, index);
}

D3dxStatus KeyframedAnimationSet::animation_name(std::size_t index, std::string_view* name) const {
  return internal::animation_name_by_index(animations_, index, name);
}

// Prepared arcs: what slerp_shortest decides per call depends only on the key pair: whether the
// next key is taken negated (q and −q are one rotation; the shorter arc has a non-negative dot
// product, SEMANTICS 1.4), θ, 1/sin θ, and whether the keys are so close to parallel that
// 1/sin θ would amplify rounding and a linear blend is used instead. Done once whenever keys
// change, a sample is left with two sines and a blend. After the sign flip cos θ ≥ 0, so θ ≤ π/2,
// the range sin_quarter_turn covers.
void KeyframedAnimationSet::prepare_arcs(Animation& a) {
  a.arcs.assign(a.rotation.empty() ? 0 : a.rotation.size() - 1, Arc{});
  for (std::size_t i = 0; i + 1 < a.rotation.size(); ++i) {
    // The same numbers slerp_shortest computes, done once per key pair instead of per sample.
    a.arcs[i] = prepare_slerp_arc(a.rotation[i].value, a.rotation[i + 1].value);
  }
}

D3dxStatus KeyframedAnimationSet::sample(double periodic_position_s, std::size_t animation,
                                         Srt* out, SampleHint* hint) const {
  if (animation >= animations_.size() || out == nullptr) return D3dxStatus::invalid_call;
  const Animation& a = animations_[animation];
  const double t = periodic_position_s * ticks_per_second_;
  out->scale = sample_vector(a.scale, t, Vec3(1.0), hint != nullptr ? &hint->scale : nullptr);
  out->translation =
      sample_vector(a.translation, t, Vec3(0.0), hint != nullptr ? &hint->translation : nullptr);
  // SEMANTICS 1.5: keys hold the file's quaternion and GetSRT returns the conjugate of the
  // interpolated key. Conjugating after interpolating equals interpolating the conjugates
  // (conjugation is linear and keeps dot products, so the arcs prepared from the stored keys are
  // the conjugates' arcs too), and it is one sign flip per sample instead of one per key pair.
  out->rotation =  // SEMANTICS 1.5
      glm::conjugate(sample_rotation(a, t, hint != nullptr ? &hint->rotation : nullptr));
  return D3dxStatus::ok;
}

Quat KeyframedAnimationSet::sample_rotation(const Animation& a, double t, std::uint32_t* hint) {
  Quat q(1.0, 0.0, 0.0, 0.0);
  const auto& r = a.rotation;
  if (!r.empty()) {
    if (t <= r.front().time_ticks) {
      q = r.front().value;
    } else if (t >= r.back().time_ticks) {
      q = r.back().value;
    } else {
      const std::size_t i = find_interval(r, t, hint);
      const double s = (t - r[i].time_ticks) / (r[i + 1].time_ticks - r[i].time_ticks);
      const Arc& arc = a.arcs[i];
      double wa = 1.0 - s;
      double wb = s;
      if (!arc.linear) {
        const Double2 w = sin_quarter_turn2(Double2{(1.0 - s) * arc.theta, s * arc.theta});
        wa = w[0] * arc.inv_sin_theta;
        wb = w[1] * arc.inv_sin_theta;
      }
      wb *= arc.sign;
      const Quat& q0 = r[i].value;
      const Quat& q1 = r[i + 1].value;
      q = Quat(wa * q0.w + wb * q1.w, wa * q0.x + wb * q1.x, wa * q0.y + wb * q1.y,
               wa * q0.z + wb * q1.z);
    }
  }
  return q;
}

void KeyframedAnimationSet::sample_many(double periodic_position_s,
                                        std::span<const std::int64_t> animations,
                                        std::span<Srt> out, std::span<SampleHint> hints,
                                        std::span<std::uint8_t> valid) const {
  // Channel by channel over all animations, with the same arithmetic as sample(): small loop
  // bodies let the processor overlap independent lookups and slerps.
  const double t = periodic_position_s * ticks_per_second_;
  const std::size_t n = animations.size();
  for (std::size_t i = 0; i < n; ++i) {
    valid[i] = animations[i] >= 0 && static_cast<std::size_t>(animations[i]) < animations_.size();
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!valid[i]) continue;
    const Animation& a = animations_[static_cast<std::size_t>(animations[i])];
    out[i].scale = sample_vector(a.scale, t, Vec3(1.0), &hints[i].scale);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!valid[i]) continue;
    const Animation& a = animations_[static_cast<std::size_t>(animations[i])];
    out[i].translation = sample_vector(a.translation, t, Vec3(0.0), &hints[i].translation);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!valid[i]) continue;
    const Animation& a = animations_[static_cast<std::size_t>(animations[i])];
    out[i].rotation = glm::conjugate(sample_rotation(a, t, &hints[i].rotation));
  }
}

D3dxStatus KeyframedAnimationSet::sample_srt(double periodic_position_s, std::size_t animation,
                                             Srt* out) const {
  return sample(periodic_position_s, animation, out, nullptr);
}

D3dxStatus KeyframedAnimationSet::sample_srt_hinted(double periodic_position_s,
                                                    std::size_t animation, Srt* out,
                                                    SampleHint* hint) const {
  return sample(periodic_position_s, animation, out, hint);
}

// Occurrences of callback keys on the track-position axis (SEMANTICS 2.2), with K sorted keys at
// times t_j in [0, P]:
//   ONCE, or P = 0:  t_j                                   ordinal j
//   LOOP:            m·P + t_j          for every cycle m   ordinal j
//   PINGPONG:        2m·P + t_j         (forward half)      ordinal j
//                    2m·P + 2P − t_j    (backward half)     ordinal 2K − 1 − j, only 0 < t_j < P
// (keys at 0 and at P are turning points: they occur once per reflection, in the forward half).
// Each run below is sorted by (position, ordinal), so the first occurrence past the cursor is a
// binary search per run; only the runs of the cycles around the cursor can hold it.
D3dxStatus KeyframedAnimationSet::find_occurrence(CallbackCursor from, Direction direction,
                                                  CallbackOccurrence* out) const {
  if (out == nullptr || std::isnan(from.position_s)) return D3dxStatus::invalid_call;
  const std::size_t k_count = sorted_callbacks_.size();
  if (k_count == 0) return D3dxStatus::not_found;
  const auto k = static_cast<std::int64_t>(k_count);
  const double period = period_s();
  const bool forward = direction == Direction::forward;

  bool found = false;
  CallbackOccurrence best;
  auto consider = [&](double pos, std::int64_t ord, void* payload) {
    const bool better =
        !found ||
        (forward ? (pos < best.position_s || (pos == best.position_s && ord < best.ordinal))
                 : (pos > best.position_s || (pos == best.position_s && ord > best.ordinal)));
    if (better) {
      best = {pos, ord, payload};
      found = true;
    }
  };
  // One sorted run of `len` occurrences given by `at(i) -> (pos, ord, payload)`.
  auto search_run = [&](std::size_t len, auto at) {
    if (len == 0) return;
    if (forward) {
      std::size_t lo = 0, hi = len;  // first i with at(i) after the cursor
      while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        const auto [pos, ord, payload] = at(mid);
        (void)payload;
        if (after_cursor(pos, ord, from)) {
          hi = mid;
        } else {
          lo = mid + 1;
        }
      }
      if (lo < len) {
        const auto [pos, ord, payload] = at(lo);
        consider(pos, ord, payload);
      }
    } else {
      std::size_t lo = 0, hi = len;  // first i with at(i) not before the cursor
      while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        const auto [pos, ord, payload] = at(mid);
        (void)payload;
        if (before_cursor(pos, ord, from)) {
          lo = mid + 1;
        } else {
          hi = mid;
        }
      }
      if (lo > 0) {
        const auto [pos, ord, payload] = at(lo - 1);
        consider(pos, ord, payload);
      }
    }
  };
  struct Occ {
    double pos;
    std::int64_t ord;
    void* payload;
  };

  const bool flat = !(period > 0.0) || playback_ == Playback::once;
  if (flat) {
    search_run(k_count, [&](std::size_t i) {
      return Occ{sorted_callbacks_[i].time_s, static_cast<std::int64_t>(i),
                 sorted_callbacks_[i].payload};
    });
  } else if (playback_ == Playback::loop) {
    const double n = std::floor(from.position_s / period);
    for (double m = n - 2.0; m <= n + 2.0; m += 1.0) {
      const double base = m * period;
      search_run(k_count, [&](std::size_t i) {
        return Occ{base + sorted_callbacks_[i].time_s, static_cast<std::int64_t>(i),
                   sorted_callbacks_[i].payload};
      });
    }
  } else {
    const double cycle = 2.0 * period;
    const double n = std::floor(from.position_s / cycle);
    // Keys strictly inside (0, P) reflect; [lo, hi) is their range in sorted order.
    std::size_t lo = 0;
    while (lo < k_count && !(sorted_callbacks_[lo].time_s > 0.0)) ++lo;
    std::size_t hi = lo;
    while (hi < k_count && sorted_callbacks_[hi].time_s < period) ++hi;
    for (double m = n - 2.0; m <= n + 2.0; m += 1.0) {
      const double base = m * cycle;
      search_run(k_count, [&](std::size_t i) {
        return Occ{base + sorted_callbacks_[i].time_s, static_cast<std::int64_t>(i),
                   sorted_callbacks_[i].payload};
      });
      search_run(hi - lo, [&](std::size_t i) {
        const std::size_t j = hi - 1 - i;
        return Occ{base + cycle - sorted_callbacks_[j].time_s,
                   2 * k - 1 - static_cast<std::int64_t>(j), sorted_callbacks_[j].payload};
      });
    }
  }
  if (!found) return D3dxStatus::not_found;
  *out = best;
  return D3dxStatus::ok;
}

D3dxStatus KeyframedAnimationSet::next_callback_occurrence(CallbackCursor from, Direction direction,
                                                           CallbackOccurrence* out) const {
  return find_occurrence(from, direction, out);
}

D3dxStatus KeyframedAnimationSet::next_callback(double position_s, CallbackSearch flags,
                                                double* callback_position_s, void** payload) const {
  const bool backward = has_flag(flags, CallbackSearch::behind_initial_position);
  const bool excluding = has_flag(flags, CallbackSearch::excluding_initial_position);
  CallbackCursor from;
  if (!backward) {
    // SEMANTICS 2.2: a key exactly at x is found unless EXCLUDING_INITIAL_POSITION: the cursor
    // starts before or after all keys at x, mirrored when searching backward.
    from = excluding ? CallbackCursor::after_all_at(position_s)
                     : CallbackCursor::before_all_at(position_s);
  } else {
    from = excluding ? CallbackCursor::before_all_at(position_s)
                     : CallbackCursor::after_all_at(position_s);
  }
  CallbackOccurrence occ;
  const D3dxStatus s =
      find_occurrence(from, backward ? Direction::backward : Direction::forward, &occ);
  if (s != D3dxStatus::ok) return s;
  if (callback_position_s != nullptr) *callback_position_s = occ.position_s;
  if (payload != nullptr) *payload = occ.payload;
  return D3dxStatus::ok;
}

D3dxStatus KeyframedAnimationSet::register_animation_srt_keys(
    std::string_view name, std::span<const VectorKey> scale,
    std::span<const QuaternionKey> rotation, std::span<const VectorKey> translation,
    std::size_t* index) {
  if (animations_.size() >= max_animations_) return D3dxStatus::invalid_call;
  // Animations are bound to outputs by name (controller_mixer.cpp), so two with one name would make
  // the binding ambiguous.
  if (animation_index(name, nullptr) == D3dxStatus::ok) return D3dxStatus::invalid_call;
  if (!valid_keys(scale) || !valid_keys(rotation) || !valid_keys(translation)) {
    return D3dxStatus::invalid_call;
  }
  animations_.push_back(
      {std::string(name), sorted_copy(scale), sorted_copy(rotation), sorted_copy(translation), {}});
  prepare_arcs(animations_.back());
  if (index != nullptr) *index = animations_.size() - 1;
  // The controller's name bindings index animations by position, and the revision tells it to
  // resolve them again.
  ++layout_revision_;
  on_keys_changed();
  return D3dxStatus::ok;
}

D3dxStatus KeyframedAnimationSet::unregister_animation(std::size_t animation) {
  if (animation >= animations_.size()) return D3dxStatus::invalid_call;
  animations_.erase(animations_.begin() + static_cast<std::ptrdiff_t>(animation));
  ++layout_revision_;
  on_keys_changed();
  return D3dxStatus::ok;
}

std::size_t KeyframedAnimationSet::scale_key_count(std::size_t animation) const {
  return animation < animations_.size() ? animations_[animation].scale.size() : 0;
}
std::size_t KeyframedAnimationSet::rotation_key_count(std::size_t animation) const {
  return animation < animations_.size() ? animations_[animation].rotation.size() : 0;
}
std::size_t KeyframedAnimationSet::translation_key_count(std::size_t animation) const {
  return animation < animations_.size() ? animations_[animation].translation.size() : 0;
}

D3dxStatus KeyframedAnimationSet::get_scale_keys(std::size_t animation,
                                                 std::span<VectorKey> out) const {
  if (animation >= animations_.size()) return D3dxStatus::invalid_call;
  return copy_keys(animations_[animation].scale, out);
}
D3dxStatus KeyframedAnimationSet::get_rotation_keys(std::size_t animation,
                                                    std::span<QuaternionKey> out) const {
  if (animation >= animations_.size()) return D3dxStatus::invalid_call;
  return copy_keys(animations_[animation].rotation, out);
}
D3dxStatus KeyframedAnimationSet::get_translation_keys(std::size_t animation,
                                                       std::span<VectorKey> out) const {
  if (animation >= animations_.size()) return D3dxStatus::invalid_call;
  return copy_keys(animations_[animation].translation, out);
}

std::span<const VectorKey> KeyframedAnimationSet::scale_keys(std::size_t animation) const {
  if (animation >= animations_.size()) return {};
  return animations_[animation].scale;
}
std::span<const QuaternionKey> KeyframedAnimationSet::rotation_keys(std::size_t animation) const {
  if (animation >= animations_.size()) return {};
  return animations_[animation].rotation;
}
std::span<const VectorKey> KeyframedAnimationSet::translation_keys(std::size_t animation) const {
  if (animation >= animations_.size()) return {};
  return animations_[animation].translation;
}

D3dxStatus KeyframedAnimationSet::get_scale_key(std::size_t animation, std::size_t key,
                                                VectorKey* out) const {
  if (animation >= animations_.size()) return D3dxStatus::invalid_call;
  return get_key(animations_[animation].scale, key, out);
}
D3dxStatus KeyframedAnimationSet::get_rotation_key(std::size_t animation, std::size_t key,
                                                   QuaternionKey* out) const {
  if (animation >= animations_.size()) return D3dxStatus::invalid_call;
  return get_key(animations_[animation].rotation, key, out);
}
D3dxStatus KeyframedAnimationSet::get_translation_key(std::size_t animation, std::size_t key,
                                                      VectorKey* out) const {
  if (animation >= animations_.size()) return D3dxStatus::invalid_call;
  return get_key(animations_[animation].translation, key, out);
}

D3dxStatus KeyframedAnimationSet::set_scale_key(std::size_t animation, std::size_t key,
                                                const VectorKey& value) {
  if (animation >= animations_.size()) return D3dxStatus::invalid_call;
  const D3dxStatus s = set_key(animations_[animation].scale, key, value);
  if (s == D3dxStatus::ok) on_keys_changed();
  return s;
}
D3dxStatus KeyframedAnimationSet::set_rotation_key(std::size_t animation, std::size_t key,
                                                   const QuaternionKey& value) {
  if (animation >= animations_.size()) return D3dxStatus::invalid_call;
  const D3dxStatus s = set_key(animations_[animation].rotation, key, value);
  if (s == D3dxStatus::ok) {
    prepare_arcs(animations_[animation]);
    on_keys_changed();
  }
  return s;
}
D3dxStatus KeyframedAnimationSet::set_translation_key(std::size_t animation, std::size_t key,
                                                      const VectorKey& value) {
  if (animation >= animations_.size()) return D3dxStatus::invalid_call;
  const D3dxStatus s = set_key(animations_[animation].translation, key, value);
  if (s == D3dxStatus::ok) on_keys_changed();
  return s;
}

D3dxStatus KeyframedAnimationSet::unregister_scale_key(std::size_t animation, std::size_t key) {
  if (animation >= animations_.size()) return D3dxStatus::invalid_call;
  const D3dxStatus s = erase_key(animations_[animation].scale, key);
  if (s == D3dxStatus::ok) on_keys_changed();
  return s;
}
D3dxStatus KeyframedAnimationSet::unregister_rotation_key(std::size_t animation, std::size_t key) {
  if (animation >= animations_.size()) return D3dxStatus::invalid_call;
  const D3dxStatus s = erase_key(animations_[animation].rotation, key);
  if (s == D3dxStatus::ok) {
    prepare_arcs(animations_[animation]);
    on_keys_changed();
  }
  return s;
}
D3dxStatus KeyframedAnimationSet::unregister_translation_key(std::size_t animation,
                                                             std::size_t key) {
  if (animation >= animations_.size()) return D3dxStatus::invalid_call;
  const D3dxStatus s = erase_key(animations_[animation].translation, key);
  if (s == D3dxStatus::ok) on_keys_changed();
  return s;
}

D3dxStatus KeyframedAnimationSet::get_callback_keys(std::span<CallbackKey> out) const {
  return copy_keys(callback_keys_, out);
}

D3dxStatus KeyframedAnimationSet::get_callback_key(std::size_t key, CallbackKey* out) const {
  if (out == nullptr || key >= callback_keys_.size()) return D3dxStatus::invalid_call;
  *out = callback_keys_[key];
  return D3dxStatus::ok;
}

D3dxStatus KeyframedAnimationSet::set_callback_key(std::size_t key, const CallbackKey& value) {
  if (key >= callback_keys_.size() || !valid_time(value.time_ticks))
    return D3dxStatus::invalid_call;
  callback_keys_[key] = value;
  on_callbacks_changed();
  return D3dxStatus::ok;
}

}  // namespace xanim::anim
