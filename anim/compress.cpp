// SPDX-License-Identifier: MIT
//
// The compressor: for every channel, the fewest bits that keep it within a tolerance; the
// tolerances come from the world-space bound split down each chain of the hierarchy; the
// result is decoded and measured with the real reader, and chains that exceed the bound are
// tightened until none does (see docs/compressed-animation-format.md, "How the bound is held").
#include "anim/compressed_set.h"
#include "anim/compression_error.h"
#include "anim/internal/compressed_format.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <string>

namespace xanim::anim {

namespace {

using format::BitWriter;

// Compressed sizes only shrink by the search below; the bound is checked against a hair less
// than the target so that what is measured survives one more float rounding (a keyframed copy
// written to a .X file, to_keyframed).
constexpr double kBoundMargin = 0.999;
// The tightening steps one search may take before it gives up on a lossy encoding.
constexpr int kMaxTightenings = 40;

using Value = glm::dvec4;  // vector: x, y, z, 0; rotation: w, x, y, z

Value as_value(const Vec3& v) {
  return Value(v.x, v.y, v.z, 0.0);
}
Value as_value(const Quat& q) {
  return Value(q.w, q.x, q.y, q.z);
}
Quat as_quat(const Value& v) {
  return Quat(v[0], v[1], v[2], v[3]);
}

// The rotation angle between two (not necessarily unit) quaternions, radians: 4 asin(|a − b|/2)
// of the unit, sign-matched pair, which stays precise for small angles where acos does not.
double angle_between(const Value& a, const Value& b) {
  const double la = glm::length(a);
  const double lb = glm::length(b);
  if (!(la > 0.0) || !(lb > 0.0)) return la == lb ? 0.0 : 3.14159265358979;
  Value ua = a / la;
  Value ub = b / lb;
  if (glm::dot(ua, ub) < 0.0) ub = -ub;
  return 4.0 * std::asin(std::min(1.0, glm::length(ua - ub) * 0.5));
}

enum class Kind { scale, rotation, translation };

// One channel of the original, with its truth on the grid.
struct Source {
  Kind kind = Kind::scale;
  std::vector<double> times;                  // ticks, sorted
  std::vector<Value> values;                  // as stored in the keyframed set
  std::vector<Value> unit;                    // rotation: normalised and sign-continuous
  const std::vector<double>* grid = nullptr;  // ticks
  std::vector<Value> truth;                   // the original channel sampled at every grid time
};

double channel_error(Kind kind, const Value& a, const Value& b) {
  return kind == Kind::rotation ? angle_between(a, b) : glm::length(a - b);
}

// An encoding of one channel: what the writer writes and what the reader will rebuild.
struct Code {
  unsigned mode = format::kModeIdentity;
  std::vector<std::uint32_t> kept;  // indices into Source::times
  // Quantized: per component bits and stored range (vector: f32 values; rotation: 16-bit units).
  unsigned bits[4] = {};
  float lo_f[4] = {};
  float hi_f[4] = {};
  std::uint32_t lo_u[4] = {};
  std::uint32_t hi_u[4] = {};
  double base[4] = {};
  double step[4] = {};
  bool per_key_code = false;
  unsigned code = 0;
  std::vector<std::uint32_t> q;  // per kept key: 4 slots (rotation: the three stored)
  std::vector<unsigned> codes;   // per kept key (rotation, per-key codes)
  std::vector<Value> decoded;    // per original key: its value as the reader rebuilds it
  // Constant.
  Value constant{0.0};
  unsigned constant_code = 0;
  unsigned constant_bits = 0;
  std::uint32_t constant_q[3] = {};
  std::uint64_t cost = 0;  // bits, estimated (index encoding approximated)
};

// --- Rotation quantization ----------------------------------------------------------------------

// The three components other than `largest`, in index order.
void three_of(const Value& q, unsigned largest, double out[3]) {
  unsigned k = 0;
  for (unsigned i = 0; i < 4; ++i) {
    if (i != largest) out[k++] = q[static_cast<int>(i)];
  }
}

std::uint32_t to_units_floor(double v) {
  return static_cast<std::uint32_t>(
      std::clamp(std::floor((v + 1.0) * 0.5 * format::kRangeUnits), 0.0, format::kRangeUnits));
}
std::uint32_t to_units_ceil(double v) {
  return static_cast<std::uint32_t>(
      std::clamp(std::ceil((v + 1.0) * 0.5 * format::kRangeUnits), 0.0, format::kRangeUnits));
}

unsigned bits_for_step(double range, double delta) {
  if (!(range > 2.0 * delta)) return 0;
  const double levels = range / (2.0 * delta);  // 2^b − 1 ≥ levels
  const double b = std::ceil(std::log2(levels + 1.0));
  return static_cast<unsigned>(std::clamp(b, 1.0, 63.0));
}

// Quantizes every key of a rotation channel with per-component error about `delta`, with the
// given code choice (fixed = 0..7, or per-key). False when a component needs more than the
// widest quantized width.
bool quantize_rotation(const Source& s, double delta, bool per_key, unsigned fixed_code, Code& c) {
  const std::size_t n = s.unit.size();
  c.mode = format::kModeQuantized;
  c.per_key_code = per_key;
  c.code = fixed_code;
  c.codes.assign(n, fixed_code);
  std::vector<Value> q = s.unit;
  for (std::size_t k = 0; k < n; ++k) {
    if (per_key) {
      unsigned largest = 0;
      for (unsigned i = 1; i < 4; ++i) {
        if (std::abs(q[k][static_cast<int>(i)]) > std::abs(q[k][static_cast<int>(largest)])) {
          largest = i;
        }
      }
      c.codes[k] = largest | (q[k][static_cast<int>(largest)] < 0.0 ? 4U : 0U);
    }
  }
  double lo[4] = {2, 2, 2, 2};
  double hi[4] = {-2, -2, -2, -2};
  for (std::size_t k = 0; k < n; ++k) {
    for (unsigned i = 0; i < 4; ++i) {
      if (i == (c.codes[k] & 3U)) continue;
      lo[i] = std::min(lo[i], q[k][static_cast<int>(i)]);
      hi[i] = std::max(hi[i], q[k][static_cast<int>(i)]);
    }
  }
  unsigned widest = 0;
  for (unsigned i = 0; i < 4; ++i) {
    if (lo[i] > hi[i]) {  // never stored
      c.bits[i] = 0;
      c.lo_u[i] = c.hi_u[i] = to_units_floor(0.0);
      c.base[i] = format::range_value(c.lo_u[i]);
      c.step[i] = 0.0;
      continue;
    }
    unsigned b = bits_for_step(hi[i] - lo[i], delta);
    // At least one bit per key (see quantize_vector): on the last stored component.
    const unsigned last_stored = (!per_key && (fixed_code & 3U) == 3U) ? 2U : 3U;
    if (!per_key && i == last_stored && b == 0 && widest == 0) b = 1;
    if (b > format::kMaxQuantizedBits) return false;
    c.bits[i] = b;
    if (b == 0) {
      const double mid = 0.5 * (lo[i] + hi[i]);
      c.lo_u[i] = c.hi_u[i] = static_cast<std::uint32_t>(std::clamp(
          std::nearbyint((mid + 1.0) * 0.5 * format::kRangeUnits), 0.0, format::kRangeUnits));
      c.base[i] = format::range_value(c.lo_u[i]);
      c.step[i] = 0.0;
    } else {
      c.lo_u[i] = to_units_floor(lo[i]);
      c.hi_u[i] = to_units_ceil(hi[i]);
      format::quantization(format::range_value(c.lo_u[i]), format::range_value(c.hi_u[i]), b,
                           &c.base[i], &c.step[i]);
    }
    widest = std::max(widest, b);
  }
  (void)widest;
  c.q.assign(n * 4, 0);
  c.decoded.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const unsigned largest = c.codes[k] & 3U;
    double three[3];
    unsigned j = 0;
    for (unsigned i = 0; i < 4; ++i) {
      if (i == largest) continue;
      const double v = q[k][static_cast<int>(i)];
      const std::uint32_t qi = format::quantize(v, c.bits[i], c.base[i], c.step[i]);
      c.q[k * 4 + j] = qi;
      three[j++] = c.bits[i] == 0 ? c.base[i] : c.base[i] + qi * c.step[i];
    }
    c.decoded[k] = as_value(format::rotation_from_three(c.codes[k], three));
  }
  return true;
}

bool quantize_vector(const Source& s, double delta, Code& c) {
  const std::size_t n = s.values.size();
  c.mode = format::kModeQuantized;
  for (int i = 0; i < 3; ++i) {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (const Value& v : s.values) {
      lo = std::min(lo, v[i]);
      hi = std::max(hi, v[i]);
    }
    unsigned b = bits_for_step(hi - lo, delta);
    if (b == 0) {
      // One value: the midpoint as a float, if that is within delta of every key.
      const auto mid = static_cast<float>(0.5 * (lo + hi));
      if (std::max(hi - mid, mid - lo) > delta) b = 1;
    }
    // Every key takes at least one bit (the format's rule, which bounds a reader's work by the
    // buffer's size): a channel of three 0-bit components gets one bit on z.
    if (i == 2 && b == 0 && c.bits[0] == 0 && c.bits[1] == 0) b = 1;
    if (b > format::kMaxQuantizedBits) return false;
    c.bits[i] = b;
    if (b == 0) {
      c.lo_f[i] = c.hi_f[i] = static_cast<float>(0.5 * (lo + hi));
      c.base[i] = c.lo_f[i];
      c.step[i] = 0.0;
    } else {
      // The stored ends are floats rounded outwards, so that the range covers every key.
      c.lo_f[i] = static_cast<float>(lo);
      if (c.lo_f[i] > lo) c.lo_f[i] = std::nextafter(c.lo_f[i], -INFINITY);
      c.hi_f[i] = static_cast<float>(hi);
      if (c.hi_f[i] < hi) c.hi_f[i] = std::nextafter(c.hi_f[i], INFINITY);
      format::quantization(c.lo_f[i], c.hi_f[i], b, &c.base[i], &c.step[i]);
    }
  }
  c.q.assign(n * 4, 0);
  c.decoded.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    Value d(0.0);
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t qi = format::quantize(s.values[k][i], c.bits[i], c.base[i], c.step[i]);
      c.q[k * 4 + static_cast<std::size_t>(i)] = qi;
      d[i] = c.bits[i] == 0 ? c.base[i] : c.base[i] + qi * c.step[i];
    }
    c.decoded[k] = d;
  }
  return true;
}

void raw_values(const Source& s, Code& c) {
  c.mode = format::kModeRaw;
  c.decoded.resize(s.values.size());
  for (std::size_t k = 0; k < s.values.size(); ++k) {
    Value d(0.0);
    for (int i = 0; i < 4; ++i) d[i] = static_cast<float>(s.values[k][i]);
    c.decoded[k] = d;
  }
}

// --- Key removal --------------------------------------------------------------------------------

Value interpolate(Kind kind, const Value& a, const Value& b, double s) {
  if (kind == Kind::rotation) return as_value(slerp_shortest(as_quat(a), as_quat(b), s));
  return a + (b - a) * s;
}

// Whether keeping keys i and j (and none between) holds `tol` on the grid times in [t_i, t_j].
bool segment_ok(const Source& s, const Code& c, std::size_t i, std::size_t j, double tol) {
  const std::vector<double>& grid = *s.grid;
  const double ti = s.times[i];
  const double tj = s.times[j];
  if (j > i + 1) {
    // Keys at one time make a step; both stay.
    for (std::size_t k = i + 1; k <= j; ++k) {
      if (s.times[k] == s.times[k - 1]) return false;
    }
  }
  auto g = std::lower_bound(grid.begin(), grid.end(), ti);
  for (; g != grid.end() && *g <= tj; ++g) {
    const auto gi = static_cast<std::size_t>(g - grid.begin());
    Value v;
    if (tj == ti) {
      v = c.decoded[j];
    } else {
      v = interpolate(s.kind, c.decoded[i], c.decoded[j], (*g - ti) / (tj - ti));
    }
    if (*g == tj) v = c.decoded[j];
    if (*g == ti && tj != ti) v = c.decoded[i];
    if (channel_error(s.kind, s.truth[gi], v) > tol) return false;
  }
  return true;
}

// The kept keys, greedily: from each kept key, a far next key that holds the tolerance (strong:
// also looks a few keys past the first that fails). False when even neighbouring keys
// fail (the quantization is too coarse for `tol`).
bool remove_keys(const Source& s, Code& c, double tol, bool strong) {
  const std::size_t n = s.times.size();
  c.kept.assign(1, 0);
  // Before the first key and after the last, both sets hold their end keys.
  const std::vector<double>& grid = *s.grid;
  for (std::size_t gi = 0; gi < grid.size(); ++gi) {
    if (grid[gi] < s.times.front() && channel_error(s.kind, s.truth[gi], c.decoded.front()) > tol) {
      return false;
    }
    if (grid[gi] > s.times.back() && channel_error(s.kind, s.truth[gi], c.decoded.back()) > tol) {
      return false;
    }
  }
  std::size_t a = 0;
  while (a + 1 < n) {
    if (!segment_ok(s, c, a, a + 1, tol)) return false;
    // Galloping: double the reach while it holds, then bisect towards the first failure, so a
    // long smooth stretch costs O(length · log length) checks, not O(length²).
    std::size_t best = a + 1;
    std::size_t fail = n;
    for (std::size_t step = 1; best + 1 < n;) {
      const std::size_t j = std::min(n - 1, best + step);
      if (!segment_ok(s, c, a, j, tol)) {
        fail = j;
        break;
      }
      best = j;
      step *= 2;
    }
    while (fail != n && fail - best > 1) {
      const std::size_t mid = best + (fail - best) / 2;
      if (segment_ok(s, c, a, mid, tol)) {
        best = mid;
      } else {
        fail = mid;
      }
    }
    // Strong: a few keys past the first failure may hold again.
    if (strong) {
      for (std::size_t j = best + 2; j < n && j <= best + 6; ++j) {
        if (segment_ok(s, c, a, j, tol)) best = j;
      }
    }
    c.kept.push_back(static_cast<std::uint32_t>(best));
    a = best;
  }
  return true;
}

std::uint64_t keyed_cost(const Code& c, Kind kind) {
  const std::uint64_t k = c.kept.size();
  std::uint64_t per_key = 0;
  std::uint64_t fixed = 2 + 5 + 1 + 5 + 16;
  if (c.mode == format::kModeRaw) {
    per_key = kind == Kind::rotation ? 128 : 96;
  } else if (kind == Kind::rotation) {
    unsigned widest = 0;
    for (unsigned i = 0; i < 4; ++i) {
      if (!c.per_key_code && i == (c.code & 3U)) continue;
      widest = std::max(widest, c.bits[i]);
      per_key += c.bits[i];
      fixed += 5 + (c.bits[i] == 0 ? 16 : 32);
    }
    fixed += 1 + (c.per_key_code ? 0 : 3);
    if (c.per_key_code) per_key = 3 + 3 * widest;
  } else {
    for (int i = 0; i < 3; ++i) {
      per_key += c.bits[i];
      fixed += 5 + (c.bits[i] == 0 ? 32 : 64);
    }
  }
  std::uint32_t widest_gap = 0;
  for (std::size_t i = 1; i < c.kept.size(); ++i) {
    widest_gap = std::max(widest_gap, c.kept[i] - c.kept[i - 1] - 1);
  }
  return fixed + k * (per_key + format::bits_for(widest_gap)) + format::bits_for(k);
}

// --- One channel --------------------------------------------------------------------------------

// The identity or a constant, when one holds `tol` on the grid (into `out`).
bool try_static(const Source& s, double tol, Code& best) {
  const std::size_t grid_n = s.truth.size();
  auto holds = [&](const Value& v) {
    for (std::size_t g = 0; g < grid_n; ++g) {
      if (channel_error(s.kind, s.truth[g], v) > tol) return false;
    }
    return true;
  };
  // The identity.
  const Value identity = s.kind == Kind::scale      ? Value(1, 1, 1, 0)
                         : s.kind == Kind::rotation ? Value(1, 0, 0, 0)
                                                    : Value(0.0);
  if (holds(identity)) return true;
  // A constant.
  if (s.kind != Kind::rotation) {
    Value lo(std::numeric_limits<double>::infinity());
    Value hi(-std::numeric_limits<double>::infinity());
    for (const Value& v : s.values) {
      lo = glm::min(lo, v);
      hi = glm::max(hi, v);
    }
    Value c(0.0);
    for (int i = 0; i < 3; ++i) c[i] = static_cast<float>(0.5 * (lo[i] + hi[i]));
    if (holds(c)) {
      best.mode = format::kModeConstant;
      best.constant = c;
      best.cost = 2 + 96;
      return true;
    }
  } else {
    Value mean(0.0);
    for (const Value& v : s.unit) mean += v;
    if (glm::length(mean) > 0.0) {
      mean /= glm::length(mean);
      unsigned largest = 0;
      for (int i = 1; i < 4; ++i) {
        if (std::abs(mean[i]) > std::abs(mean[static_cast<int>(largest)])) {
          largest = static_cast<unsigned>(i);
        }
      }
      const unsigned code = largest | (mean[static_cast<int>(largest)] < 0.0 ? 4U : 0U);
      double three[3];
      three_of(mean, largest, three);
      for (unsigned b = 4; b <= format::kMaxQuantizedBits; ++b) {
        double base = 0.0;
        double step = 0.0;
        format::quantization(-format::kSmallestThreeLimit, format::kSmallestThreeLimit, b, &base,
                             &step);
        double d[3];
        std::uint32_t qv[3];
        for (int i = 0; i < 3; ++i) {
          qv[i] = format::quantize(three[i], b, base, step);
          d[i] = format::dequantize(qv[i], b, base, step);
        }
        const Value v = as_value(format::rotation_from_three(code, d));
        if (holds(v)) {
          best.mode = format::kModeConstant;
          best.constant = v;
          best.constant_code = code;
          best.constant_bits = b;
          for (int i = 0; i < 3; ++i) best.constant_q[i] = qv[i];
          best.cost = 2 + 8 + 3 * b;
          return true;
        }
        // The error falls with the step until the constant's own spread dominates: stop there.
        if (step < tol * 1e-3) break;
      }
    }
  }
  return false;
}

// The cheapest encoding of `s` that holds `tol` (channel units: radians, or model units) on the
// grid; tol = 0 keeps every key as a 32-bit float.
Code encode_channel(const Source& s, double tol, bool strong) {
  Code best;
  if (s.times.empty()) return best;  // identity: no keys
  if (!(tol > 0.0)) {
    raw_values(s, best);
    best.kept.resize(s.times.size());
    for (std::size_t k = 0; k < s.times.size(); ++k) best.kept[k] = static_cast<std::uint32_t>(k);
    best.cost = keyed_cost(best, s.kind);
    return best;
  }
  if (try_static(s, tol, best)) return best;
  // Keyed: quantized at several error splits, or raw when nothing quantized holds.
  best.cost = std::numeric_limits<std::uint64_t>::max();
  static constexpr double kStandardSplits[] = {0.3, 0.5, 0.8, 1.2, 1.8, 2.6};
  static constexpr double kStrongSplits[] = {0.25, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0, 2.8, 4.0};
  const std::span<const double> splits =
      strong ? std::span<const double>(kStrongSplits) : std::span<const double>(kStandardSplits);
  std::vector<unsigned> codes;  // rotation code choices: per-key (8), or fixed codes
  if (s.kind == Kind::rotation) {
    codes.push_back(8);
    for (unsigned i = 0; i < 4; ++i) {
      const double first = s.unit.front()[static_cast<int>(i)];
      const bool usable = std::all_of(s.unit.begin(), s.unit.end(), [&](const Value& v) {
        return std::abs(v[static_cast<int>(i)]) >= 0.25 &&
               (v[static_cast<int>(i)] < 0.0) == (first < 0.0);
      });
      if (usable) codes.push_back(i | (first < 0.0 ? 4U : 0U));
    }
  } else {
    codes.push_back(0);
  }
  // Rotation: a component error δ moves the quaternion by at most ~3δ, the angle by ~6δ.
  const double per_component = s.kind == Kind::rotation ? tol / 6.0 : tol / std::sqrt(3.0);
  for (unsigned code : codes) {
    unsigned last_bits[4] = {99, 99, 99, 99};
    for (double split : splits) {
      Code c;
      const double delta = per_component * split;
      const bool quantized = s.kind == Kind::rotation
                                 ? quantize_rotation(s, delta, code == 8, code & 7U, c)
                                 : quantize_vector(s, delta, c);
      if (!quantized) continue;
      if (std::equal(std::begin(c.bits), std::end(c.bits), std::begin(last_bits))) continue;
      std::copy(std::begin(c.bits), std::end(c.bits), std::begin(last_bits));
      if (!remove_keys(s, c, tol, strong)) continue;
      c.cost = keyed_cost(c, s.kind);
      if (c.cost < best.cost) best = std::move(c);
    }
  }
  if (best.cost == std::numeric_limits<std::uint64_t>::max()) {
    Code c;
    raw_values(s, c);
    if (!remove_keys(s, c, tol, strong)) {
      c.kept.resize(s.times.size());
      for (std::size_t k = 0; k < s.times.size(); ++k) c.kept[k] = static_cast<std::uint32_t>(k);
    }
    c.cost = keyed_cost(c, s.kind);
    best = std::move(c);
  }
  return best;
}

// --- The writer ---------------------------------------------------------------------------------

struct AnimationCode {
  std::string name;
  Code channels[3];  // scale, rotation, translation
};

std::vector<std::byte> write_buffer(double period_ticks, const std::vector<AnimationCode>& anims,
                                    const std::vector<const Source*>& sources) {
  // The time table: every kept key's time.
  std::vector<double> table;
  for (std::size_t a = 0; a < anims.size(); ++a) {
    for (int c = 0; c < 3; ++c) {
      const Code& code = anims[a].channels[c];
      if (code.mode != format::kModeQuantized && code.mode != format::kModeRaw) continue;
      for (std::uint32_t k : code.kept) table.push_back(sources[a * 3 + c]->times[k]);
    }
  }
  std::sort(table.begin(), table.end());
  table.erase(std::unique(table.begin(), table.end()), table.end());
  const bool integral = std::all_of(
      table.begin(), table.end(), [](double t) { return t == std::floor(t) && t < 4294967296.0; });

  BitWriter w;
  for (int i = 0; i < static_cast<int>(format::kHeaderBytes); ++i) w.write(0, 8);
  w.write_f64(period_ticks);
  w.write(anims.size(), 32);
  w.write(table.size(), 32);
  w.write(integral ? 1 : 0, 1);
  if (!table.empty()) {
    if (integral) {
      std::uint64_t widest = 0;
      for (std::size_t i = 1; i < table.size(); ++i) {
        widest = std::max(widest, static_cast<std::uint64_t>(table[i] - table[i - 1]) - 1);
      }
      const unsigned delta_bits = format::bits_for(widest);
      w.write(static_cast<std::uint64_t>(table[0]), 32);
      w.write(delta_bits, 6);
      for (std::size_t i = 1; i < table.size(); ++i) {
        w.write(static_cast<std::uint64_t>(table[i] - table[i - 1]) - 1, delta_bits);
      }
    } else {
      for (double t : table) w.write_f64(t);
    }
  }
  // Names: lengths in name_bits (≤ 16), characters in 7 bits when all are ASCII.
  std::size_t longest = 0;
  bool ascii = true;
  for (const AnimationCode& anim : anims) {
    longest = std::max(longest, anim.name.size());
    for (char ch : anim.name) ascii = ascii && static_cast<unsigned char>(ch) < 128;
  }
  const unsigned name_bits = format::bits_for(longest);
  const unsigned char_bits = ascii ? 7 : 8;
  w.write(name_bits, 5);
  w.write(ascii ? 1 : 0, 1);
  const unsigned index_bits = format::bits_for(table.empty() ? 0 : table.size() - 1);
  for (std::size_t a = 0; a < anims.size(); ++a) {
    const AnimationCode& anim = anims[a];
    // Front coding: the length shared with the previous name, then the rest.
    const std::string& previous = a == 0 ? std::string() : anims[a - 1].name;
    std::size_t shared = 0;
    while (shared < previous.size() && shared < anim.name.size() &&
           previous[shared] == anim.name[shared]) {
      ++shared;
    }
    w.write(shared, name_bits);
    w.write(anim.name.size() - shared, name_bits);
    for (std::size_t i = shared; i < anim.name.size(); ++i) {
      w.write(static_cast<std::uint8_t>(anim.name[i]), char_bits);
    }
    for (int c = 0; c < 3; ++c) {
      const Code& code = anim.channels[c];
      const Source& src = *sources[a * 3 + c];
      const bool rotation = c == 1;
      w.write(code.mode, 2);
      if (code.mode == format::kModeIdentity) continue;
      if (code.mode == format::kModeConstant) {
        if (!rotation) {
          for (int i = 0; i < 3; ++i) w.write_f32(static_cast<float>(code.constant[i]));
        } else {
          w.write(code.constant_code, 3);
          w.write(code.constant_bits, 5);
          for (std::uint32_t q : code.constant_q) w.write(q, code.constant_bits);
        }
        continue;
      }
      // Which times.
      std::vector<std::uint64_t> index(code.kept.size());
      bool repeats = false;
      for (std::size_t k = 0; k < code.kept.size(); ++k) {
        const double t = src.times[code.kept[k]];
        index[k] = static_cast<std::uint64_t>(std::lower_bound(table.begin(), table.end(), t) -
                                              table.begin());
        if (k > 0 && index[k] == index[k - 1]) repeats = true;
      }
      std::uint64_t widest_gap = 0;
      for (std::size_t k = 1; k < index.size(); ++k) {
        widest_gap = std::max(widest_gap, index[k] - index[k - 1] - (repeats ? 0 : 1));
      }
      const unsigned count_bits = format::bits_for(index.size());
      const unsigned gap_bits = format::bits_for(widest_gap);
      w.write(count_bits, 5);
      w.write(index.size(), count_bits);
      w.write(repeats ? 1 : 0, 1);
      w.write(index[0], index_bits);
      w.write(gap_bits, 5);
      for (std::size_t k = 1; k < index.size(); ++k) {
        w.write(index[k] - index[k - 1] - (repeats ? 0 : 1), gap_bits);
      }
      // How the values are packed, then the values.
      if (code.mode == format::kModeRaw) {
        for (std::uint32_t k : code.kept) {
          const int n = rotation ? 4 : 3;
          for (int i = 0; i < n; ++i) w.write_f32(static_cast<float>(src.values[k][i]));
        }
        continue;
      }
      if (!rotation) {
        for (int i = 0; i < 3; ++i) {
          w.write(code.bits[i], 5);
          w.write_f32(code.lo_f[i]);
          if (code.bits[i] != 0) w.write_f32(code.hi_f[i]);
        }
        for (std::uint32_t k : code.kept) {
          for (int i = 0; i < 3; ++i)
            w.write(code.q[k * 4 + static_cast<std::size_t>(i)], code.bits[i]);
        }
        continue;
      }
      w.write(code.per_key_code ? 1 : 0, 1);
      if (!code.per_key_code) w.write(code.code, 3);
      unsigned widest = 0;
      for (unsigned i = 0; i < 4; ++i) {
        if (!code.per_key_code && i == (code.code & 3U)) continue;
        w.write(code.bits[i], 5);
        w.write(code.lo_u[i], 16);
        if (code.bits[i] != 0) w.write(code.hi_u[i], 16);
        widest = std::max(widest, code.bits[i]);
      }
      for (std::uint32_t k : code.kept) {
        const unsigned largest = code.codes[k] & 3U;
        if (code.per_key_code) w.write(code.codes[k], 3);
        unsigned j = 0;
        for (unsigned i = 0; i < 4; ++i) {
          if (i == largest) continue;
          w.write(code.q[k * 4 + j], code.per_key_code ? widest : code.bits[i]);
          ++j;
        }
      }
    }
  }
  std::vector<std::byte> bytes = std::move(w.bytes());
  const std::array<std::uint8_t, 4> magic = format::kMagic;
  for (std::size_t i = 0; i < 4; ++i) bytes[i] = static_cast<std::byte>(magic[i]);
  auto put_u32 = [&](std::size_t at, std::uint32_t v) {
    for (std::size_t i = 0; i < 4; ++i)
      bytes[at + i] = static_cast<std::byte>((v >> (8 * i)) & 0xFFU);
  };
  put_u32(4, kCompressedFormatVersion);
  put_u32(8, static_cast<std::uint32_t>(bytes.size()));
  put_u32(format::kCrcOffset, format::crc32(bytes));
  return bytes;
}

// --- The hierarchy's part: budgets per frame ---------------------------------------------------

double largest_column(const Mat4& m) {
  return std::max({glm::length(glm::dvec3(m[0])), glm::length(glm::dvec3(m[1])),
                   glm::length(glm::dvec3(m[2]))});
}

}  // namespace

Expected<ResolvedTarget> resolve_target(const KeyframedAnimationSet& set,
                                        const FrameHierarchy* hierarchy,
                                        const CompressTarget& target) {
  const std::string where = "invalid_call: compress \"" + std::string(set.name()) + "\": ";
  ResolvedTarget out;
  out.model_size = model_size(set, hierarchy);
  if (target.kind == CompressTarget::Kind::lossiness) {
    if (!(target.value >= 0.0 && target.value <= 1.0)) {
      return unexpected(where + "lossiness must be in [0, 1], got " + std::to_string(target.value));
    }
    out.bound = lossiness_bound(target.value, out.model_size);
  } else if (target.kind == CompressTarget::Kind::model_units) {
    if (!std::isfinite(target.value) || target.value < 0.0) {
      return unexpected(where + "the error bound must be finite and ≥ 0, got " +
                        std::to_string(target.value));
    }
    out.bound = target.value;
  } else {
    return unexpected(where + "unknown target kind");
  }
  if (!std::isfinite(target.shell_distance) || target.shell_distance < 0.0) {
    return unexpected(where + "the shell distance must be finite and ≥ 0 (0: the default), got " +
                      std::to_string(target.shell_distance));
  }
  out.shell_distance =
      target.shell_distance > 0.0 ? target.shell_distance : default_shell_distance(out.model_size);
  return out;
}

namespace {

Expected<std::vector<std::byte>> compress_with(const KeyframedAnimationSet& set, bool strong,
                                               const CompressTarget& target,
                                               const FrameHierarchy* hierarchy);

}  // namespace

Expected<std::vector<std::byte>> compress(const KeyframedAnimationSet& set, CompressFlags flags,
                                          const CompressTarget& target,
                                          const FrameHierarchy* hierarchy) {
  if (flags != CompressFlags::standard && flags != CompressFlags::strong) {
    return unexpected("invalid_call: compress \"" + std::string(set.name()) + "\": unknown flags " +
                      std::to_string(static_cast<unsigned>(flags)));
  }
  auto standard = compress_with(set, false, target, hierarchy);
  if (!standard || flags == CompressFlags::standard) return standard;
  // STRONG searches on from where the standard search stopped: its result is never larger.
  auto strong = compress_with(set, true, target, hierarchy);
  if (!strong) return strong;
  return strong->size() < standard->size() ? std::move(*strong) : std::move(*standard);
}

namespace {

Expected<std::vector<std::byte>> compress_with(const KeyframedAnimationSet& set, bool strong,
                                               const CompressTarget& target,
                                               const FrameHierarchy* hierarchy) {
  const std::string where = "invalid_call: compress \"" + std::string(set.name()) + "\": ";
  auto resolved = resolve_target(set, hierarchy, target);
  if (!resolved) return unexpected(resolved.error());
  const double bound = resolved->bound;
  const double shell = resolved->shell_distance;
  const std::size_t count = set.animation_count();
  if (count > 0xFFFFFFFFULL) return unexpected(where + "too many animations");

  // The period of the keys alone: create_compressed_set adds the callback keys it is given.
  double period_ticks = 0.0;
  for (std::size_t a = 0; a < count; ++a) {
    if (!set.scale_keys(a).empty())
      period_ticks = std::max(period_ticks, set.scale_keys(a).back().time_ticks);
    if (!set.rotation_keys(a).empty())
      period_ticks = std::max(period_ticks, set.rotation_keys(a).back().time_ticks);
    if (!set.translation_keys(a).empty())
      period_ticks = std::max(period_ticks, set.translation_keys(a).back().time_ticks);
  }

  // The grid, in ticks, and the original sampled on it.
  const std::vector<double> grid_s = error_grid_s(set, 4);
  std::vector<double> grid(grid_s.size());
  for (std::size_t g = 0; g < grid.size(); ++g) grid[g] = grid_s[g] * set.ticks_per_second();
  std::vector<Source> sources(count * 3);
  std::vector<std::vector<Srt>> truth(count, std::vector<Srt>(grid.size()));
  for (std::size_t a = 0; a < count; ++a) {
    std::string_view name;
    (void)set.animation_name(a, &name);
    if (name.size() > 0xFFFF)
      return unexpected(where + "an animation name longer than 65535 bytes");
    for (std::size_t g = 0; g < grid.size(); ++g) (void)set.sample_srt(grid_s[g], a, &truth[a][g]);
    for (int c = 0; c < 3; ++c) {
      Source& s = sources[a * 3 + static_cast<std::size_t>(c)];
      s.kind = static_cast<Kind>(c);
      s.grid = &grid;
      if (c == 1) {
        for (const QuaternionKey& k : set.rotation_keys(a)) {
          s.times.push_back(k.time_ticks);
          s.values.push_back(as_value(k.value));
        }
        // Normalised and sign-continuous, the first key's largest component positive.
        Value prev(0.0);
        for (std::size_t k = 0; k < s.values.size(); ++k) {
          Value u = s.values[k];
          const double len = glm::length(u);
          u = len > 0.0 ? u / len : Value(1, 0, 0, 0);
          if (k == 0) {
            int largest = 0;
            for (int i = 1; i < 4; ++i) {
              if (std::abs(u[i]) > std::abs(u[largest])) largest = i;
            }
            if (u[largest] < 0.0) u = -u;
          } else if (glm::dot(u, prev) < 0.0) {
            u = -u;
          }
          s.unit.push_back(u);
          prev = u;
        }
        for (std::size_t g = 0; g < grid.size(); ++g) {
          s.truth.push_back(as_value(glm::conjugate(truth[a][g].rotation)));  // stored convention
        }
      } else {
        const auto keys = c == 0 ? set.scale_keys(a) : set.translation_keys(a);
        for (const VectorKey& k : keys) {
          s.times.push_back(k.time_ticks);
          s.values.push_back(as_value(k.value));
        }
        for (std::size_t g = 0; g < grid.size(); ++g) {
          s.truth.push_back(as_value(c == 0 ? truth[a][g].scale : truth[a][g].translation));
        }
      }
    }
  }
  // Keys inside a run of three or more at one time are never sampled (before the run the first
  // key is interpolated to, from it on the last is the value): they go, so that a channel holds
  // at most two keys per time, as the format requires.
  for (Source& s : sources) {
    std::vector<double> times;
    std::vector<Value> values;
    std::vector<Value> unit;
    for (std::size_t k = 0; k < s.times.size(); ++k) {
      const bool inside = k > 0 && k + 1 < s.times.size() && s.times[k - 1] == s.times[k] &&
                          s.times[k + 1] == s.times[k];
      if (inside) continue;
      times.push_back(s.times[k]);
      values.push_back(s.values[k]);
      if (!s.unit.empty()) unit.push_back(s.unit[k]);
    }
    s.times = std::move(times);
    s.values = std::move(values);
    s.unit = std::move(unit);
  }
  std::vector<const Source*> source_ptrs(sources.size());
  for (std::size_t i = 0; i < sources.size(); ++i) source_ptrs[i] = &sources[i];

  std::vector<AnimationCode> anims(count);
  for (std::size_t a = 0; a < count; ++a) {
    std::string_view name;
    (void)set.animation_name(a, &name);
    anims[a].name = std::string(name);
  }

  // Lossless: every key as a 32-bit float.
  if (!(bound > 0.0)) {
    for (std::size_t a = 0; a < count; ++a) {
      for (int c = 0; c < 3; ++c)
        anims[a].channels[c] = encode_channel(sources[a * 3 + c], 0.0, strong);
    }
    return write_buffer(period_ticks, anims, source_ptrs);
  }

  // --- Sensitivities: how far a local error at each animation reaches in the world. -----------
  // reach: the distance from the joint to the furthest virtual vertex it moves (its own and its
  // descendants'), world units; parent_scale: the largest stretch of the parent's world matrix.
  std::vector<std::size_t> frame_of(count, kNoFrame);
  std::vector<double> reach(count, shell);
  std::vector<double> parent_scale(count, 1.0);
  std::vector<double> min_scale(count, 1.0);
  std::vector<int> chain(count, 1);  // lossy animations on the longest chain through this one
  std::vector<std::vector<std::size_t>> chain_of(count);  // animations from the root to this one
  for (std::size_t a = 0; a < count; ++a) {
    double m = std::numeric_limits<double>::infinity();
    for (const VectorKey& k : set.scale_keys(a)) {
      m = std::min({m, std::abs(k.value.x), std::abs(k.value.y), std::abs(k.value.z)});
    }
    min_scale[a] = std::isfinite(m) ? std::max(m, 1e-6) : 1.0;
    chain_of[a] = {a};
  }
  const double limit = bound * kBoundMargin;
  // Static animations (every channel the identity or a constant within a hundredth of the
  // bound) add next to nothing down a chain, so the chain's budget goes to the others; `dynamic`
  // says which channels of each animation take a share of it.
  std::vector<std::array<bool, 3>> dynamic(count, {false, false, false});
  std::vector<bool> lossy(count, false);
  auto classify = [&](std::size_t a) {
    const double tiny = 0.01 * limit;
    const double tol[3] = {tiny * min_scale[a] / reach[a], tiny / reach[a], tiny / parent_scale[a]};
    for (int c = 0; c < 3; ++c) {
      Code code;
      dynamic[a][static_cast<std::size_t>(c)] = !try_static(sources[a * 3 + c], tol[c], code);
      if (dynamic[a][static_cast<std::size_t>(c)]) lossy[a] = true;
    }
  };
  const FrameHierarchy* h = hierarchy;
  if (h != nullptr && !h->empty()) {
    const std::size_t frames = h->size();
    std::vector<std::size_t> anim_of(frames, kNoFrame);
    for (std::size_t a = 0; a < count; ++a) {
      frame_of[a] = h->find(anims[a].name);
      if (frame_of[a] != kNoFrame && anim_of[frame_of[a]] == kNoFrame) anim_of[frame_of[a]] = a;
    }
    // Subtree extents in the pre-order storage: frame f's subtree is [f, end[f]).
    std::vector<std::size_t> end(frames);
    for (std::size_t f = frames; f-- > 0;) {
      end[f] = f + 1;
      for (std::size_t c = h->first_child(f); c != kNoFrame; c = h->next_sibling(c)) {
        end[f] = std::max(end[f], end[c]);
      }
    }
    std::vector<double> frame_reach(frames, 0.0);
    std::vector<double> frame_parent_scale(frames, 0.0);
    std::vector<Mat4> local(frames);
    std::vector<Mat4> world(frames);
    for (std::size_t g = 0; g < grid.size(); ++g) {
      for (std::size_t f = 0; f < frames; ++f) local[f] = h->parent_from_local(f);
      for (std::size_t a = 0; a < count; ++a) {
        if (frame_of[a] != kNoFrame) local[frame_of[a]] = matrix_from_srt(truth[a][g]);
      }
      for (std::size_t f = 0; f < frames; ++f) {
        const std::size_t p = h->parent(f);
        world[f] = p == kNoFrame ? local[f] : world[p] * local[f];
      }
      for (std::size_t f = 0; f < frames; ++f) {
        const glm::dvec3 origin(world[f][3]);
        double r = 0.0;
        for (std::size_t d = f; d < end[f]; ++d) {
          r = std::max(
              r, glm::length(glm::dvec3(world[d][3]) - origin) + shell * largest_column(world[d]));
        }
        frame_reach[f] = std::max(frame_reach[f], r);
        const std::size_t p = h->parent(f);
        frame_parent_scale[f] =
            std::max(frame_parent_scale[f], p == kNoFrame ? 1.0 : largest_column(world[p]));
      }
    }
    for (std::size_t a = 0; a < count; ++a) {
      const std::size_t f = frame_of[a];
      if (f == kNoFrame || anim_of[f] != a) continue;
      reach[a] = std::max(frame_reach[f], shell);
      parent_scale[a] = std::max(frame_parent_scale[f], 1e-12);
    }
    for (std::size_t a = 0; a < count; ++a) classify(a);
    auto lossy_frame = [&](std::size_t f) { return anim_of[f] != kNoFrame && lossy[anim_of[f]]; };
    // Chains: lossy frames from the root down to each frame, and below it.
    std::vector<int> up(frames, 0);
    std::vector<int> down(frames, 0);
    for (std::size_t f = 0; f < frames; ++f) {
      const std::size_t p = h->parent(f);
      up[f] = (p == kNoFrame ? 0 : up[p]) + (lossy_frame(f) ? 1 : 0);
    }
    for (std::size_t f = frames; f-- > 0;) {
      int below = 0;
      for (std::size_t c = h->first_child(f); c != kNoFrame; c = h->next_sibling(c)) {
        below = std::max(below, down[c]);
      }
      down[f] = below + (lossy_frame(f) ? 1 : 0);
    }
    for (std::size_t a = 0; a < count; ++a) {
      const std::size_t f = frame_of[a];
      if (f == kNoFrame || anim_of[f] != a) continue;
      chain[a] = std::max(1, up[f] + down[f] - (lossy_frame(f) ? 1 : 0));
      chain_of[a].clear();
      for (std::size_t x = f; x != kNoFrame; x = h->parent(x)) {
        if (anim_of[x] != kNoFrame) chain_of[a].push_back(anim_of[x]);
      }
    }
  } else {
    for (std::size_t a = 0; a < count; ++a) {
      double s = 1.0;
      for (const VectorKey& k : set.scale_keys(a)) {
        s = std::max({s, std::abs(k.value.x), std::abs(k.value.y), std::abs(k.value.z)});
      }
      reach[a] = shell * s;
      classify(a);
    }
  }

  // --- Encode at budgets, measure, tighten. ----------------------------------------------------
  ErrorMeasureOptions measure;
  measure.shell_distance = shell;
  measure.hierarchy = h != nullptr && !h->empty() ? h : nullptr;
  measure.keep_series = false;

  // Channel encodings depend only on (channel, tolerance): remembered across attempts.
  std::map<std::pair<std::size_t, double>, Code> memo;
  auto encode = [&](std::size_t a, int c, double tol) -> const Code& {
    const auto key = std::make_pair(a * 3 + static_cast<std::size_t>(c), tol);
    auto it = memo.find(key);
    if (it == memo.end())
      it = memo.emplace(key, encode_channel(sources[key.first], tol, strong)).first;
    return it->second;
  };
  auto build = [&](const std::vector<double>& budget) {
    for (std::size_t a = 0; a < count; ++a) {
      // Static channels get a hundredth of the budget each, dynamic ones split the rest.
      int moving = 0;
      for (int c = 0; c < 3; ++c) moving += dynamic[a][static_cast<std::size_t>(c)] ? 1 : 0;
      double share[3];
      for (int c = 0; c < 3; ++c) {
        share[c] = dynamic[a][static_cast<std::size_t>(c)]
                       ? budget[a] * (1.0 - 0.01 * (3 - moving)) / moving
                       : budget[a] * 0.01;
      }
      const double tol[3] = {share[0] * min_scale[a] / reach[a], share[1] / reach[a],
                             share[2] / parent_scale[a]};
      for (int c = 0; c < 3; ++c) anims[a].channels[c] = encode(a, c, tol[c]);
    }
    return write_buffer(period_ticks, anims, source_ptrs);
  };
  // The world error per animation of a buffer (its frame's; without a frame, its local error).
  std::vector<double> worst(count, 0.0);
  auto check = [&](const std::vector<std::byte>& buffer) -> Expected<bool> {
    auto decoded = create_compressed_set(std::string(set.name()), set.ticks_per_second(),
                                         set.playback(), buffer);
    if (!decoded) return unexpected(decoded.error());
    bool ok = true;
    std::fill(worst.begin(), worst.end(), 0.0);
    if (measure.hierarchy != nullptr) {
      auto report = measure_error(set, **decoded, measure);
      if (!report) return unexpected(report.error());
      // A frame's error is charged to the lossy animations on its chain: the nearest one.
      for (std::size_t f = 0; f < h->size(); ++f) {
        const double e = report->outputs[f].max;
        if (!(e <= limit)) {
          ok = false;
          for (std::size_t x = f; x != kNoFrame; x = h->parent(x)) {
            bool found = false;
            for (std::size_t a = 0; a < count; ++a) {
              if (frame_of[a] == x) {
                worst[a] = std::max(worst[a], e);
                found = true;
              }
            }
            if (found) break;
          }
        }
      }
    }
    // Animations that drive no frame are held to the bound locally.
    ErrorMeasureOptions local = measure;
    local.hierarchy = nullptr;
    bool any_unbound = measure.hierarchy == nullptr;
    for (std::size_t a = 0; a < count && !any_unbound; ++a) any_unbound = frame_of[a] == kNoFrame;
    if (any_unbound) {
      auto report = measure_error(set, **decoded, local);
      if (!report) return unexpected(report.error());
      for (std::size_t a = 0; a < count; ++a) {
        if (measure.hierarchy != nullptr && frame_of[a] != kNoFrame) continue;
        const double e = report->outputs[a].max;
        if (!(e <= limit)) {
          ok = false;
          worst[a] = std::max(worst[a], e);
        }
      }
    }
    return ok;
  };

  // One search: budgets start at factor × the even split down the chain, and every chain with
  // a frame over the bound is halved until none is.
  auto search = [&](double factor) -> Expected<std::vector<std::byte>> {
    std::vector<double> budget(count);
    for (std::size_t a = 0; a < count; ++a) budget[a] = limit * factor / chain[a];
    for (int round = 0; round < kMaxTightenings; ++round) {
      std::vector<std::byte> buffer = build(budget);
      auto ok = check(buffer);
      if (!ok) return unexpected(ok.error());
      if (*ok) return buffer;
      for (std::size_t a = 0; a < count; ++a) {
        if (worst[a] <= limit) continue;
        // Halve (or more, when far over) every lossy animation up the chain.
        const double cut = std::clamp(0.9 * limit / worst[a], 0.05, 0.8);
        for (std::size_t up : chain_of[a]) budget[up] *= up == a ? cut : std::sqrt(cut);
      }
    }
    return std::vector<std::byte>{};
  };

  std::vector<std::byte> best;
  const std::vector<double> factors =
      strong ? std::vector<double>{1.0,  1.5,  2.0,  3.0,  4.0,  6.0, 8.0,
                                   12.0, 16.0, 24.0, 32.0, 48.0, 64.0}
             : std::vector<double>{1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0};
  for (double factor : factors) {
    auto buffer = search(factor);
    if (!buffer) return unexpected(buffer.error());
    if (buffer->empty()) continue;
    if (best.empty() || buffer->size() < best.size()) {
      best = std::move(*buffer);
    } else if (!strong) {
      break;  // larger factors lose once one does
    }
  }
  if (best.empty()) {
    // Nothing lossy held: every key as a float, if that holds.
    for (std::size_t a = 0; a < count; ++a) {
      for (int c = 0; c < 3; ++c)
        anims[a].channels[c] = encode_channel(sources[a * 3 + c], 0.0, strong);
    }
    best = write_buffer(period_ticks, anims, source_ptrs);
    auto ok = check(best);
    if (!ok) return unexpected(ok.error());
    if (!*ok) {
      double e = 0.0;
      for (double x : worst) e = std::max(e, x);
      return unexpected(Error(where + "the bound " + std::to_string(bound) +
                                  " is below what 32-bit floats hold for this set (error " +
                                  std::to_string(e) + ")",
                              ErrorKind::input));
    }
  }
  return best;
}

}  // namespace

Expected<std::shared_ptr<CompressedAnimationSet>> compress_set(const KeyframedAnimationSet& set,
                                                               CompressFlags flags,
                                                               const CompressTarget& target,
                                                               const FrameHierarchy* hierarchy) {
  auto buffer = compress(set, flags, target, hierarchy);
  if (!buffer) return unexpected(buffer.error());
  std::vector<CallbackKey> callbacks(set.callback_key_count());
  (void)set.get_callback_keys(callbacks);
  return create_compressed_set(std::string(set.name()), set.ticks_per_second(), set.playback(),
                               *buffer, callbacks);
}

}  // namespace xanim::anim
