// SPDX-License-Identifier: MIT
// A literal port of the chapter's GetSRT (section 10.6.2) and of its simplified AdvanceTime
// (10.8.5): the baseline our controller is measured against. Float data as in D3DX, key arrays
// copied out of the set on every call, and a linear scan for the bounding keys.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace xanim::bench {

struct D3dxVector3 {
  float x, y, z;
};
struct D3dxQuaternion {
  float x, y, z, w;
};
struct D3dxKeyVector3 {
  float time;
  D3dxVector3 value;
};
struct D3dxKeyQuaternion {
  float time;
  D3dxQuaternion value;
};
struct D3dxMatrix {
  float m[4][4];
};

// The parts of ID3DXKeyframedAnimationSet the chapter's GetSRT calls.
class ChapterKeyframedSet {
 public:
  struct Animation {
    std::string name;
    std::vector<D3dxKeyVector3> scale, translation;
    std::vector<D3dxKeyQuaternion> rotation;
  };
  double ticks_per_second = 1.0;
  double period_s = 1.0;
  std::vector<Animation> animations;

  double get_source_ticks_per_second() const { return ticks_per_second; }
  double get_periodic_position(double position) const;  // looping
  unsigned get_num_animations() const { return static_cast<unsigned>(animations.size()); }
  unsigned get_num_scale_keys(unsigned a) const;
  unsigned get_num_rotation_keys(unsigned a) const;
  unsigned get_num_translation_keys(unsigned a) const;
  void get_scale_keys(unsigned a, D3dxKeyVector3* out) const;
  void get_rotation_keys(unsigned a, D3dxKeyQuaternion* out) const;
  void get_translation_keys(unsigned a, D3dxKeyVector3* out) const;
};

// Section 10.6.2, with its one slip fixed: the chapter interpolates rotations with the scale
// keys' times (pKeyVec1/pKeyVec2); the port uses the rotation keys' own times.
int chapter_get_srt(double time, unsigned index, D3dxVector3* scale, D3dxQuaternion* rotate,
                    D3dxVector3* translate, const ChapterKeyframedSet* set);

// D3DXMatrixTransformation with null centres: Scaling · RotationQuaternion · Translation.
void d3dx_matrix_transformation(D3dxMatrix* out, const D3dxVector3& s, const D3dxQuaternion& r,
                                const D3dxVector3& t);

// Section 10.8.5's simplified AdvanceTime: every track's timer advances by dt·speed, is mapped to
// a periodic position, and every animation of its set writes its frame matrix (outputs[i] for
// animation i; later tracks overwrite earlier ones — the chapter's sketch has no mixing).
struct ChapterTrack {
  const ChapterKeyframedSet* set = nullptr;
  double position = 0.0;
  double speed = 1.0;
};
void chapter_advance_time(double elapsed, std::vector<ChapterTrack>& tracks,
                          std::vector<D3dxMatrix>& outputs);

}  // namespace xanim::bench
