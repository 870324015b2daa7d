// SPDX-License-Identifier: MIT
#include "bench/chapter_get_srt.h"

#include <cmath>

namespace xanim::bench {

double ChapterKeyframedSet::get_periodic_position(double position) const {
  double p = std::fmod(position, period_s);
  return p < 0 ? p + period_s : p;
}
unsigned ChapterKeyframedSet::get_num_scale_keys(unsigned a) const {
  return static_cast<unsigned>(animations[a].scale.size());
}
unsigned ChapterKeyframedSet::get_num_rotation_keys(unsigned a) const {
  return static_cast<unsigned>(animations[a].rotation.size());
}
unsigned ChapterKeyframedSet::get_num_translation_keys(unsigned a) const {
  return static_cast<unsigned>(animations[a].translation.size());
}
void ChapterKeyframedSet::get_scale_keys(unsigned a, D3dxKeyVector3* out) const {
  for (const auto& k : animations[a].scale) *out++ = k;
}
void ChapterKeyframedSet::get_rotation_keys(unsigned a, D3dxKeyQuaternion* out) const {
  for (const auto& k : animations[a].rotation) *out++ = k;
}
void ChapterKeyframedSet::get_translation_keys(unsigned a, D3dxKeyVector3* out) const {
  for (const auto& k : animations[a].translation) *out++ = k;
}

namespace {

void vec3_lerp(D3dxVector3* out, const D3dxVector3* a, const D3dxVector3* b, float s) {
  out->x = a->x + s * (b->x - a->x);
  out->y = a->y + s * (b->y - a->y);
  out->z = a->z + s * (b->z - a->z);
}

void quaternion_conjugate(D3dxQuaternion* out, const D3dxQuaternion* q) {
  *out = {-q->x, -q->y, -q->z, q->w};
}

void quaternion_slerp(D3dxQuaternion* out, const D3dxQuaternion* a, const D3dxQuaternion* b,
                      float t) {
  float dot = a->x * b->x + a->y * b->y + a->z * b->z + a->w * b->w;
  float sign = 1.0f;
  if (dot < 0.0f) {
    dot = -dot;
    sign = -1.0f;
  }
  float wa = 1.0f - t, wb = t;
  if (dot < 0.9999f) {
    const float theta = std::acos(dot);
    const float st = std::sin(theta);
    wa = std::sin((1.0f - t) * theta) / st;
    wb = std::sin(t * theta) / st;
  }
  wb *= sign;
  *out = {wa * a->x + wb * b->x, wa * a->y + wb * b->y, wa * a->z + wb * b->z,
          wa * a->w + wb * b->w};
}

}  // namespace

int chapter_get_srt(double time, unsigned index, D3dxVector3* p_scale, D3dxQuaternion* p_rotate,
                    D3dxVector3* p_translate, const ChapterKeyframedSet* p_set) {
  unsigned i;
  double f_interp_val;
  D3dxKeyVector3 *p_key_vec1, *p_key_vec2;
  D3dxKeyQuaternion *p_key_quat1, *p_key_quat2;
  D3dxVector3 v1, v2;
  D3dxQuaternion q1, q2;
  if (!p_scale || !p_rotate || !p_translate) return -1;
  *p_scale = {0.0f, 0.0f, 0.0f};
  *p_translate = {0.0f, 0.0f, 0.0f};
  *p_rotate = {0.0f, 0.0f, 0.0f, 1.0f};
  const unsigned scale_key_count = p_set->get_num_scale_keys(index);
  const unsigned rotation_key_count = p_set->get_num_rotation_keys(index);
  const unsigned translation_key_count = p_set->get_num_translation_keys(index);
  const double ticks_per_second = p_set->get_source_ticks_per_second();
  const double current_tick = time * ticks_per_second;

  D3dxKeyVector3* scale_keys = scale_key_count ? new D3dxKeyVector3[scale_key_count] : nullptr;
  D3dxKeyQuaternion* rotate_keys =
      rotation_key_count ? new D3dxKeyQuaternion[rotation_key_count] : nullptr;
  D3dxKeyVector3* translate_keys =
      translation_key_count ? new D3dxKeyVector3[translation_key_count] : nullptr;
  if (scale_keys) p_set->get_scale_keys(index, scale_keys);
  if (rotate_keys) p_set->get_rotation_keys(index, rotate_keys);
  if (translate_keys) p_set->get_translation_keys(index, translate_keys);

  p_key_vec1 = p_key_vec2 = nullptr;
  for (i = 0; i + 1 < scale_key_count; ++i) {
    D3dxKeyVector3* p_key = &scale_keys[i];
    D3dxKeyVector3* p_next_key = &scale_keys[i + 1];
    if (current_tick >= p_key->time && current_tick <= p_next_key->time) {
      p_key_vec1 = p_key;
      p_key_vec2 = p_next_key;
      break;
    }
  }
  if (p_key_vec1 && p_key_vec2) {
    v1 = p_key_vec1->value;
    v2 = p_key_vec2->value;
    f_interp_val = current_tick - p_key_vec1->time;
    f_interp_val /= (p_key_vec2->time - p_key_vec1->time);
    vec3_lerp(p_scale, &v1, &v2, static_cast<float>(f_interp_val));
  }

  p_key_quat1 = p_key_quat2 = nullptr;
  for (i = 0; i + 1 < rotation_key_count; ++i) {
    D3dxKeyQuaternion* p_key = &rotate_keys[i];
    D3dxKeyQuaternion* p_next_key = &rotate_keys[i + 1];
    if (current_tick >= p_key->time && current_tick <= p_next_key->time) {
      p_key_quat1 = p_key;
      p_key_quat2 = p_next_key;
      break;
    }
  }
  if (p_key_quat1 && p_key_quat2) {
    quaternion_conjugate(&q1, &p_key_quat1->value);
    quaternion_conjugate(&q2, &p_key_quat2->value);
    f_interp_val = current_tick - p_key_quat1->time;
    f_interp_val /= (p_key_quat2->time - p_key_quat1->time);
    quaternion_slerp(p_rotate, &q1, &q2, static_cast<float>(f_interp_val));
  }

  p_key_vec1 = p_key_vec2 = nullptr;
  for (i = 0; i + 1 < translation_key_count; ++i) {
    D3dxKeyVector3* p_key = &translate_keys[i];
    D3dxKeyVector3* p_next_key = &translate_keys[i + 1];
    if (current_tick >= p_key->time && current_tick <= p_next_key->time) {
      p_key_vec1 = p_key;
      p_key_vec2 = p_next_key;
      break;
    }
  }
  if (p_key_vec1 && p_key_vec2) {
    v1 = p_key_vec1->value;
    v2 = p_key_vec2->value;
    f_interp_val = current_tick - p_key_vec1->time;
    f_interp_val /= (p_key_vec2->time - p_key_vec1->time);
    vec3_lerp(p_translate, &v1, &v2, static_cast<float>(f_interp_val));
  }

  delete[] scale_keys;
  delete[] rotate_keys;
  delete[] translate_keys;
  return 0;
}

void d3dx_matrix_transformation(D3dxMatrix* out, const D3dxVector3& s, const D3dxQuaternion& r,
                                const D3dxVector3& t) {
  const float xx = r.x * r.x, yy = r.y * r.y, zz = r.z * r.z;
  const float xy = r.x * r.y, xz = r.x * r.z, yz = r.y * r.z;
  const float wx = r.w * r.x, wy = r.w * r.y, wz = r.w * r.z;
  const float rot[3][3] = {{1 - 2 * (yy + zz), 2 * (xy + wz), 2 * (xz - wy)},
                           {2 * (xy - wz), 1 - 2 * (xx + zz), 2 * (yz + wx)},
                           {2 * (xz + wy), 2 * (yz - wx), 1 - 2 * (xx + yy)}};
  const float sc[3] = {s.x, s.y, s.z};
  for (int row = 0; row < 3; ++row) {
    for (int c = 0; c < 3; ++c) out->m[row][c] = sc[row] * rot[row][c];
    out->m[row][3] = 0.0f;
  }
  out->m[3][0] = t.x;
  out->m[3][1] = t.y;
  out->m[3][2] = t.z;
  out->m[3][3] = 1.0f;
}

void chapter_advance_time(double elapsed, std::vector<ChapterTrack>& tracks,
                          std::vector<D3dxMatrix>& outputs) {
  for (ChapterTrack& track : tracks) {
    track.position += elapsed * track.speed;
    const double periodic = track.set->get_periodic_position(track.position);
    const unsigned n = track.set->get_num_animations();
    for (unsigned a = 0; a < n; ++a) {
      D3dxVector3 scale, translate;
      D3dxQuaternion rotate;
      chapter_get_srt(periodic, a, &scale, &rotate, &translate, track.set);
      d3dx_matrix_transformation(&outputs[a], scale, rotate, translate);
    }
  }
}

}  // namespace xanim::bench
