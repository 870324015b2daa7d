// SPDX-License-Identifier: MIT
#include "bench/chapter_get_srt.h"

#include <cmath>

namespace xanim::bench {

double ChapterKeyframedSet::GetPeriodicPosition(double position) const {
  double p = std::fmod(position, period_s);
  return p < 0 ? p + period_s : p;
}
unsigned ChapterKeyframedSet::GetNumScaleKeys(unsigned a) const {
  return static_cast<unsigned>(animations[a].scale.size());
}
unsigned ChapterKeyframedSet::GetNumRotationKeys(unsigned a) const {
  return static_cast<unsigned>(animations[a].rotation.size());
}
unsigned ChapterKeyframedSet::GetNumTranslationKeys(unsigned a) const {
  return static_cast<unsigned>(animations[a].translation.size());
}
void ChapterKeyframedSet::GetScaleKeys(unsigned a, D3dxKeyVector3* out) const {
  for (const auto& k : animations[a].scale) *out++ = k;
}
void ChapterKeyframedSet::GetRotationKeys(unsigned a, D3dxKeyQuaternion* out) const {
  for (const auto& k : animations[a].rotation) *out++ = k;
}
void ChapterKeyframedSet::GetTranslationKeys(unsigned a, D3dxKeyVector3* out) const {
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

int chapter_get_srt(double Time, unsigned Index, D3dxVector3* pScale, D3dxQuaternion* pRotate,
                    D3dxVector3* pTranslate, const ChapterKeyframedSet* pSet) {
  unsigned i;
  double fInterpVal;
  D3dxKeyVector3 *pKeyVec1, *pKeyVec2;
  D3dxKeyQuaternion *pKeyQuat1, *pKeyQuat2;
  D3dxVector3 v1, v2;
  D3dxQuaternion q1, q2;
  if (!pScale || !pRotate || !pTranslate) return -1;
  *pScale = {0.0f, 0.0f, 0.0f};
  *pTranslate = {0.0f, 0.0f, 0.0f};
  *pRotate = {0.0f, 0.0f, 0.0f, 1.0f};
  const unsigned ScaleKeyCount = pSet->GetNumScaleKeys(Index);
  const unsigned RotationKeyCount = pSet->GetNumRotationKeys(Index);
  const unsigned TranslationKeyCount = pSet->GetNumTranslationKeys(Index);
  const double TicksPerSecond = pSet->GetSourceTicksPerSecond();
  const double CurrentTick = Time * TicksPerSecond;

  D3dxKeyVector3* ScaleKeys = ScaleKeyCount ? new D3dxKeyVector3[ScaleKeyCount] : nullptr;
  D3dxKeyQuaternion* RotateKeys =
      RotationKeyCount ? new D3dxKeyQuaternion[RotationKeyCount] : nullptr;
  D3dxKeyVector3* TranslateKeys =
      TranslationKeyCount ? new D3dxKeyVector3[TranslationKeyCount] : nullptr;
  if (ScaleKeys) pSet->GetScaleKeys(Index, ScaleKeys);
  if (RotateKeys) pSet->GetRotationKeys(Index, RotateKeys);
  if (TranslateKeys) pSet->GetTranslationKeys(Index, TranslateKeys);

  pKeyVec1 = pKeyVec2 = nullptr;
  for (i = 0; i + 1 < ScaleKeyCount; ++i) {
    D3dxKeyVector3* pKey = &ScaleKeys[i];
    D3dxKeyVector3* pNextKey = &ScaleKeys[i + 1];
    if (CurrentTick >= pKey->Time && CurrentTick <= pNextKey->Time) {
      pKeyVec1 = pKey;
      pKeyVec2 = pNextKey;
      break;
    }
  }
  if (pKeyVec1 && pKeyVec2) {
    v1 = pKeyVec1->Value;
    v2 = pKeyVec2->Value;
    fInterpVal = CurrentTick - pKeyVec1->Time;
    fInterpVal /= (pKeyVec2->Time - pKeyVec1->Time);
    vec3_lerp(pScale, &v1, &v2, static_cast<float>(fInterpVal));
  }

  pKeyQuat1 = pKeyQuat2 = nullptr;
  for (i = 0; i + 1 < RotationKeyCount; ++i) {
    D3dxKeyQuaternion* pKey = &RotateKeys[i];
    D3dxKeyQuaternion* pNextKey = &RotateKeys[i + 1];
    if (CurrentTick >= pKey->Time && CurrentTick <= pNextKey->Time) {
      pKeyQuat1 = pKey;
      pKeyQuat2 = pNextKey;
      break;
    }
  }
  if (pKeyQuat1 && pKeyQuat2) {
    quaternion_conjugate(&q1, &pKeyQuat1->Value);
    quaternion_conjugate(&q2, &pKeyQuat2->Value);
    fInterpVal = CurrentTick - pKeyQuat1->Time;
    fInterpVal /= (pKeyQuat2->Time - pKeyQuat1->Time);
    quaternion_slerp(pRotate, &q1, &q2, static_cast<float>(fInterpVal));
  }

  pKeyVec1 = pKeyVec2 = nullptr;
  for (i = 0; i + 1 < TranslationKeyCount; ++i) {
    D3dxKeyVector3* pKey = &TranslateKeys[i];
    D3dxKeyVector3* pNextKey = &TranslateKeys[i + 1];
    if (CurrentTick >= pKey->Time && CurrentTick <= pNextKey->Time) {
      pKeyVec1 = pKey;
      pKeyVec2 = pNextKey;
      break;
    }
  }
  if (pKeyVec1 && pKeyVec2) {
    v1 = pKeyVec1->Value;
    v2 = pKeyVec2->Value;
    fInterpVal = CurrentTick - pKeyVec1->Time;
    fInterpVal /= (pKeyVec2->Time - pKeyVec1->Time);
    vec3_lerp(pTranslate, &v1, &v2, static_cast<float>(fInterpVal));
  }

  delete[] ScaleKeys;
  delete[] RotateKeys;
  delete[] TranslateKeys;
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
    const double periodic = track.set->GetPeriodicPosition(track.position);
    const unsigned n = track.set->GetNumAnimations();
    for (unsigned a = 0; a < n; ++a) {
      D3dxVector3 scale, translate;
      D3dxQuaternion rotate;
      chapter_get_srt(periodic, a, &scale, &rotate, &translate, track.set);
      d3dx_matrix_transformation(&outputs[a], scale, rotate, translate);
    }
  }
}

}  // namespace xanim::bench
