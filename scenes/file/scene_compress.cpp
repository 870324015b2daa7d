// SPDX-License-Identifier: MIT
#include "scenes/file/scene_compress.h"

#include "anim/names.h"
#include "scenes/file/scene_setup.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace xanim::scenes::file {

namespace {

using SetPtr = std::shared_ptr<anim::KeyframedAnimationSet>;

xanim::Error request_error(const CompressRequest& r, std::string_view suffix,
                           std::string_view what) {
  return xanim::Error(r.field + std::string(suffix) + ": " + std::string(what), r.where,
                      ErrorKind::input);
}

}  // namespace

std::vector<CompressRequest> scene_compress_requests(const SceneSpec& spec) {
  std::vector<CompressRequest> out;
  for (const CompressSpec& c : spec.compress) {
    CompressRequest r;
    r.set = c.set;
    r.target = c.lossiness ? anim::CompressTarget::lossiness(*c.lossiness)
                           : anim::CompressTarget::error(c.error.value_or(0.0));
    r.field = c.field;
    r.where = scene_error(spec, c.set_pos, "", "").where;
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<CompressRequest> merge_compress_requests(std::vector<CompressRequest> base,
                                                     std::span<const CompressRequest> flags) {
  for (const CompressRequest& f : flags) {
    bool replaced = false;
    for (CompressRequest& b : base) {
      if (b.set == f.set) {
        b = f;
        replaced = true;
        break;
      }
    }
    if (!replaced) base.push_back(f);
  }
  return base;
}

xanim::Expected<CompressRequest> parse_compress_flag(const std::string& text) {
  const std::size_t eq = text.rfind('=');
  auto fail = [&](const std::string& why) {
    return xanim::unexpected(xanim::Error(
        "--compress " + text + ": " + why + " (expected SET=LOSSINESS, LOSSINESS from 0 to 1)",
        ErrorKind::usage));
  };
  if (eq == std::string::npos || eq == 0) return fail("no set name before '='");
  const std::string number = text.substr(eq + 1);
  char* end = nullptr;
  errno = 0;
  const double l = std::strtod(number.c_str(), &end);
  if (number.empty() || end != number.c_str() + number.size() || errno != 0 || !std::isfinite(l)) {
    return fail("'" + number + "' is not a number");
  }
  if (l < 0.0 || l > 1.0) return fail("lossiness " + number + " is outside [0, 1]");
  CompressRequest r;
  r.set = text.substr(0, eq);
  r.target = anim::CompressTarget::lossiness(l);
  r.field = "--compress " + text;
  return r;
}

std::size_t keyframed_key_bytes(const anim::KeyframedAnimationSet& set) {
  std::size_t bytes = 0;
  for (std::size_t a = 0; a < set.animation_count(); ++a) {
    bytes += set.scale_key_count(a) * (4 + 12) + set.rotation_key_count(a) * (4 + 16) +
             set.translation_key_count(a) * (4 + 12);
  }
  return bytes;
}

xanim::Expected<void> compress_sets(anim::xfile::Model& model,
                                    std::span<const CompressRequest> requests,
                                    std::deque<CompressedSetRecord>& records) {
  for (const CompressRequest& r : requests) {
    // A flag's messages name the model, as --set's do; a scene entry's name its own place.
    CompressRequest named = r;
    if (named.where.file.empty()) named.where = xanim::FileLocation{model.source_name};
    SetPtr set;
    for (const SetPtr& s : model.animation_sets) {
      if (s->name() == r.set) {
        set = s;
        break;
      }
    }
    if (!set && r.set == kUnnamedSetName) {
      for (const SetPtr& s : model.animation_sets) {
        if (s->name().empty()) {
          set = s;
          break;
        }
      }
    }
    const char* suffix = r.where.file.empty() ? "" : ".set";
    if (!set) {
      return xanim::unexpected(
          request_error(named, suffix, anim::no_set_named(r.set, model.animation_sets)));
    }
    for (const CompressedSetRecord& done : records) {
      if (done.original == set) {
        return xanim::unexpected(request_error(
            named, suffix, "set \"" + r.set + "\" is already compressed by " + done.field));
      }
    }
    anim::AnimationController* c = model.controller.get();
    bool registered = false;
    for (std::size_t i = 0; c != nullptr && i < c->animation_set_count(); ++i) {
      registered = registered || c->animation_set(i) == set;
    }
    if (!registered) {
      return xanim::unexpected(request_error(
          named, suffix, "set \"" + r.set + "\" is not registered with the controller"));
    }

    auto buffer = anim::compress(*set, anim::CompressFlags::standard, r.target, &model.hierarchy);
    if (!buffer) return xanim::unexpected(request_error(named, "", buffer.error().message));
    auto resolved = anim::resolve_target(*set, &model.hierarchy, r.target);
    if (!resolved) return xanim::unexpected(request_error(named, "", resolved.error().message));
    std::vector<anim::CallbackKey> keys(set->callback_key_count());
    set->get_callback_keys(keys);
    auto created = anim::create_compressed_set(std::string(set->name()), set->ticks_per_second(),
                                               set->playback(), *buffer, keys);
    if (!created) return xanim::unexpected(request_error(named, "", created.error().message));
    std::shared_ptr<anim::CompressedAnimationSet> compressed = std::move(*created);

    anim::ErrorMeasureOptions measure;
    measure.shell_distance = resolved->shell_distance;
    measure.hierarchy = &model.hierarchy;  // still the bind pose: nothing has played yet
    auto error = anim::measure_error(*set, *compressed, measure);
    if (!error) return xanim::unexpected(request_error(named, "", error.error().message));

    // The sample's swap: the tracks that played the keyframed set, unregistered, then the
    // compressed set registered and put on those tracks (their descriptions are untouched).
    std::vector<std::size_t> tracks;
    for (std::size_t t = 0; t < c->maxima().tracks; ++t) {
      if (c->track_animation_set(t) == set) tracks.push_back(t);
    }
    if (c->unregister_animation_set(set.get()) != anim::D3dxStatus::ok ||
        c->register_animation_set(compressed) != anim::D3dxStatus::ok) {
      return xanim::unexpected(
          request_error(named, "", "the controller refused the compressed set"));
    }
    for (std::size_t t : tracks) {
      if (c->set_track_animation_set(t, compressed) != anim::D3dxStatus::ok) {
        return xanim::unexpected(request_error(
            named, "", "cannot put the compressed set on track " + std::to_string(t)));
      }
    }

    CompressedSetRecord& rec = records.emplace_back();
    rec.set = std::string(set->name());
    rec.field = r.field;
    rec.target = r.target;
    rec.resolved = *resolved;
    rec.original = set;
    rec.compressed = compressed;
    rec.bytes_before = keyframed_key_bytes(*set);
    rec.bytes_after = buffer->size();
    rec.error = std::move(*error);
  }
  return xanim::ok();
}

}  // namespace xanim::scenes::file
