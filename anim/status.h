// SPDX-License-Identifier: MIT
#pragma once

#include <string_view>

namespace xanim::anim {

// The result of every animation API call that can fail (SEMANTICS 6). D3DX's HRESULTs map as
// D3D_OK → ok, D3DERR_INVALIDCALL → invalid_call, D3DERR_NOTFOUND / E_FAIL → not_found.
enum class Status {
  ok,            // the call did what it says
  invalid_call,  // bad index, bad argument (NaN, negative duration, …) or capacity exceeded;
                 // nothing was changed
  not_found,     // unknown name, handle or key; nothing was changed
};

constexpr std::string_view to_string(Status s) {
  switch (s) {
    case Status::ok:
      return "ok";
    case Status::invalid_call:
      return "invalid-call";
    case Status::not_found:
      return "not-found";
  }
  return "?";
}

}  // namespace xanim::anim
