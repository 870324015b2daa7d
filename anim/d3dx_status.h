// SPDX-License-Identifier: MIT
#pragma once

#include <string_view>

namespace xanim::anim {

// The result of the D3DX-shaped calls of the controller and the animation sets (SEMANTICS 6),
// kept as an enum because D3DX callers branch on it. D3DX's HRESULTs map as D3D_OK → ok,
// D3DERR_INVALIDCALL → invalid_call, D3DERR_NOTFOUND / E_FAIL → not_found. Everything else
// (factories, the frame hierarchy, files) reports failures as xanim::Expected / xanim::Error
// (base/expected.h).
enum class D3dxStatus {
  ok,            // the call did what it says
  invalid_call,  // bad index, bad argument (NaN, negative duration, …) or capacity exceeded;
                 // nothing was changed
  not_found,     // unknown name, handle or key; nothing was changed
};

constexpr std::string_view to_string(D3dxStatus s) {
  switch (s) {
    case D3dxStatus::ok:
      return "ok";
    case D3dxStatus::invalid_call:
      return "invalid-call";
    case D3dxStatus::not_found:
      return "not-found";
  }
  return "?";
}

}  // namespace xanim::anim
