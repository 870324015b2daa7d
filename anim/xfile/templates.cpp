// SPDX-License-Identifier: MIT
#include "anim/xfile/templates.h"

#include <algorithm>
#include <cctype>

namespace xanim::anim::xfile {

namespace {

// Microsoft's standard and D3DX skinning/extension templates, in an order where every member
// type is declared before use.
constexpr std::string_view kStandardTemplates = R"(
template Header {
 <3D82AB43-62DA-11cf-AB39-0020AF71E433>
 WORD major;
 WORD minor;
 DWORD flags;
}

template Vector {
 <3D82AB5E-62DA-11cf-AB39-0020AF71E433>
 FLOAT x;
 FLOAT y;
 FLOAT z;
}

template Coords2d {
 <F6F23F44-7686-11cf-8F52-0040333594A3>
 FLOAT u;
 FLOAT v;
}

template Matrix4x4 {
 <F6F23F45-7686-11cf-8F52-0040333594A3>
 array FLOAT matrix[16];
}

template ColorRGBA {
 <35FF44E0-6C7C-11cf-8F52-0040333594A3>
 FLOAT red;
 FLOAT green;
 FLOAT blue;
 FLOAT alpha;
}

template ColorRGB {
 <D3E16E81-7835-11cf-8F52-0040333594A3>
 FLOAT red;
 FLOAT green;
 FLOAT blue;
}

template IndexedColor {
 <1630B820-7842-11cf-8F52-0040333594A3>
 DWORD index;
 ColorRGBA indexColor;
}

template Boolean {
 <4885AE61-78E8-11cf-8F52-0040333594A3>
 WORD truefalse;
}

template Boolean2d {
 <4885AE63-78E8-11cf-8F52-0040333594A3>
 Boolean u;
 Boolean v;
}

template MaterialWrap {
 <4885AE60-78E8-11cf-8F52-0040333594A3>
 Boolean u;
 Boolean v;
}

template TextureFilename {
 <A42790E1-7810-11cf-8F52-0040333594A3>
 STRING filename;
}

template Material {
 <3D82AB4D-62DA-11cf-AB39-0020AF71E433>
 ColorRGBA faceColor;
 FLOAT power;
 ColorRGB specularColor;
 ColorRGB emissiveColor;
 [...]
}

template MeshFace {
 <3D82AB5F-62DA-11cf-AB39-0020AF71E433>
 DWORD nFaceVertexIndices;
 array DWORD faceVertexIndices[nFaceVertexIndices];
}

template MeshFaceWraps {
 <4885AE62-78E8-11cf-8F52-0040333594A3>
 DWORD nFaceWrapValues;
 array Boolean2d faceWrapValues[nFaceWrapValues];
}

template MeshTextureCoords {
 <F6F23F40-7686-11cf-8F52-0040333594A3>
 DWORD nTextureCoords;
 array Coords2d textureCoords[nTextureCoords];
}

template MeshMaterialList {
 <F6F23F42-7686-11cf-8F52-0040333594A3>
 DWORD nMaterials;
 DWORD nFaceIndexes;
 array DWORD faceIndexes[nFaceIndexes];
 [Material <3D82AB4D-62DA-11cf-AB39-0020AF71E433>]
}

template MeshNormals {
 <F6F23F43-7686-11cf-8F52-0040333594A3>
 DWORD nNormals;
 array Vector normals[nNormals];
 DWORD nFaceNormals;
 array MeshFace faceNormals[nFaceNormals];
}

template MeshVertexColors {
 <1630B821-7842-11cf-8F52-0040333594A3>
 DWORD nVertexColors;
 array IndexedColor vertexColors[nVertexColors];
}

template Mesh {
 <3D82AB44-62DA-11cf-AB39-0020AF71E433>
 DWORD nVertices;
 array Vector vertices[nVertices];
 DWORD nFaces;
 array MeshFace faces[nFaces];
 [...]
}

template FrameTransformMatrix {
 <F6F23F41-7686-11cf-8F52-0040333594A3>
 Matrix4x4 frameMatrix;
}

template Frame {
 <3D82AB46-62DA-11cf-AB39-0020AF71E433>
 [...]
}

template FloatKeys {
 <10DD46A9-775B-11cf-8F52-0040333594A3>
 DWORD nValues;
 array FLOAT values[nValues];
}

template TimedFloatKeys {
 <F406B180-7B3B-11cf-8F52-0040333594A3>
 DWORD time;
 FloatKeys tfkeys;
}

template AnimationKey {
 <10DD46A8-775B-11cf-8F52-0040333594A3>
 DWORD keyType;
 DWORD nKeys;
 array TimedFloatKeys keys[nKeys];
}

template AnimationOptions {
 <E2BF56C0-840F-11cf-8F52-0040333594A3>
 DWORD openclosed;
 DWORD positionquality;
}

template Animation {
 <3D82AB4F-62DA-11cf-AB39-0020AF71E433>
 [...]
}

template AnimationSet {
 <3D82AB50-62DA-11cf-AB39-0020AF71E433>
 [Animation <3D82AB4F-62DA-11cf-AB39-0020AF71E433>]
}

template AnimTicksPerSecond {
 <9E415A43-7BA6-4a73-8743-B73D47E88476>
 DWORD AnimTicksPerSecond;
}

template XSkinMeshHeader {
 <3CF169CE-FF7C-44ab-93C0-F78F62D172E2>
 WORD nMaxSkinWeightsPerVertex;
 WORD nMaxSkinWeightsPerFace;
 WORD nBones;
}

template VertexDuplicationIndices {
 <B8D65549-D7C9-4995-89CF-53A9A8B031E3>
 DWORD nIndices;
 DWORD nOriginalVertices;
 array DWORD indices[nIndices];
}

template SkinWeights {
 <6F0D123B-BAD2-4167-A0D0-80224F25FABB>
 STRING transformNodeName;
 DWORD nWeights;
 array DWORD vertexIndices[nWeights];
 array FLOAT weights[nWeights];
 Matrix4x4 matrixOffset;
}

template VertexElement {
 <F752461C-1E23-48f6-B9F8-8350850F336F>
 DWORD Type;
 DWORD Method;
 DWORD Usage;
 DWORD UsageIndex;
}

template DeclData {
 <BF22E553-292C-4781-9FEA-62BD554BDD93>
 DWORD nElements;
 array VertexElement Elements[nElements];
 DWORD nDWords;
 array DWORD data[nDWords];
}

template FVFData {
 <B6E70A0E-8EF9-4E83-94AD-ECC8B0C04897>
 DWORD dwFVF;
 DWORD nDWords;
 array DWORD data[nDWords];
}

template EffectFloats {
 <F1CFE2B3-0DE3-4e28-AFA1-155A750A282D>
 DWORD nFloats;
 array FLOAT Floats[nFloats];
}

template EffectString {
 <D55B097E-BDB6-4c52-B03D-6051C89D0E42>
 STRING Value;
}

template EffectDWord {
 <622C0ED0-956E-4da9-908A-2AF94F3CE716>
 DWORD Value;
}

template EffectParamFloats {
 <3014B9A0-62F5-478c-9B86-E4AC9F4E418B>
 STRING ParamName;
 DWORD nFloats;
 array FLOAT Floats[nFloats];
}

template EffectParamString {
 <1DBC4C88-94C1-46ee-9076-2C28818C9481>
 STRING ParamName;
 STRING Value;
}

template EffectParamDWord {
 <E13963BC-AE51-4c5d-B00F-CFA3A9D97CE5>
 STRING ParamName;
 DWORD Value;
}

template EffectInstance {
 <E331F7E4-0559-4cc2-8E99-1CEC1657928F>
 STRING EffectFilename;
 [...]
}
)";

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

std::string_view standard_template_text() {
  return kStandardTemplates;
}

bool is_fixed_standard_template(std::string_view name) {
  static constexpr std::string_view kReplaceable[] = {"Header", "Boolean", "Boolean2d",
                                                      "MaterialWrap", "MeshFaceWraps"};
  for (std::string_view r : kReplaceable) {
    if (iequals(r, name)) return false;
  }
  return true;
}

std::string signature(const Template& t) {
  std::string s;
  for (const Member& m : t.members) {
    s += m.type == Primitive::template_ ? lower(m.type_name)
                                        : std::to_string(static_cast<int>(m.type));
    for (const Dimension& d : m.dims) {
      s += '[';
      if (d.member != kNoMember) s += 'm';
      s += std::to_string(d.member == kNoMember ? std::size_t{d.value} : d.member);
      s += ']';
    }
    s += ';';
  }
  s += '|';
  s += std::to_string(static_cast<int>(t.openness));
  return s;
}

void finish_template(Template& t) {
  constexpr std::uint64_t kCap = std::uint64_t{1} << 40;  // saturate: only a lower bound
  std::uint64_t total = 0;
  std::size_t nesting = 1;
  for (const Member& m : t.members) {
    std::uint64_t one = 1;
    if (m.type == Primitive::template_ && m.type_template) {
      one = m.type_template->min_values;
      nesting = std::max(nesting, m.type_template->nesting + 1);
    }
    std::uint64_t count = 1;
    for (const Dimension& d : m.dims) {
      if (d.member != kNoMember) {
        count = 0;
        break;
      }
      count = std::min(kCap, count * std::max<std::uint64_t>(d.value, 0));
    }
    total = std::min(kCap, total + std::min(kCap, count * one));
  }
  t.min_values = total;
  t.nesting = nesting;
}

const Template* TemplateRegistry::find(std::string_view name) const {
  for (const Template* t : by_name_) {
    if (iequals(t->name, name)) return t;
  }
  return nullptr;
}

const Template* TemplateRegistry::find(const Guid& guid) const {
  for (const Template* t : by_name_) {
    if (t->guid && *t->guid == guid) return t;
  }
  return nullptr;
}

const Template* TemplateRegistry::add(Template t) {
  storage_.push_back(std::move(t));
  const Template* stored = &storage_.back();
  for (const Template*& slot : by_name_) {
    if (iequals(slot->name, stored->name)) {
      slot = stored;
      return stored;
    }
  }
  by_name_.push_back(stored);
  return stored;
}

}  // namespace xanim::anim::xfile
