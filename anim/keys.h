// SPDX-License-Identifier: MIT
#pragma once

#include "anim/math.h"

namespace xanim::anim {

// Key times are in the set's source ticks (seconds = ticks / ticks_per_second). They are doubles
// (D3DX uses float; every float and every 32-bit tick count is exactly representable).
// Valid key times are finite and ≥ 0.

// A scale or translation key (D3DXKEY_VECTOR3).
struct VectorKey {
  double time_ticks = 0.0;
  Vec3 value{0.0, 0.0, 0.0};
};

// A rotation key (D3DXKEY_QUATERNION). `value` is the stored quaternion: the file's (w, x, y, z)
// reordered only. The rotation GetSRT returns, and the frame matrix uses, is its conjugate
// (SEMANTICS 1.5).
struct QuaternionKey {
  double time_ticks = 0.0;
  Quat value{1.0, 0.0, 0.0, 0.0};
};

// A callback key (D3DXKEY_CALLBACK). `payload` is opaque: never dereferenced, handed back to the
// callback handler as is. The caller keeps whatever it points to alive.
struct CallbackKey {
  double time_ticks = 0.0;
  void* payload = nullptr;
};

}  // namespace xanim::anim
