xof 0303txt 0064
// Written by xanim.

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

template FVFData {
 <B6E70A0E-8EF9-4E83-94AD-ECC8B0C04897>
 DWORD dwFVF;
 DWORD nDWords;
 array DWORD data[nDWords];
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

Material UpperArm {
 0.8;0.35;0.15;1.0;;
 30.0;
 0.4;0.4;0.4;;
 0.0;0.0;0.0;;
}
Material Forearm {
 0.2;0.45;0.8;1.0;;
 30.0;
 0.4;0.4;0.4;;
 0.0;0.0;0.0;;
}
Material Base {
 0.4;0.4;0.42;1.0;;
 0.0;
 0.0;0.0;0.0;;
 0.0;0.0;0.0;;
}
Frame Rig {
 FrameTransformMatrix {
  1.0,0.0,0.0,0.0,
  0.0,1.0,0.0,0.0,
  0.0,0.0,1.0,0.0,
  0.0,0.0,0.0,1.0;;
 }
 Mesh ArmMesh {
  72;
  30.0;36.0;-4.0;,
  30.0;44.0;-4.0;,
  30.0;44.0;4.0;,
  30.0;36.0;4.0;,
  0.0;36.0;-4.0;,
  0.0;36.0;4.0;,
  0.0;44.0;4.0;,
  0.0;44.0;-4.0;,
  0.0;44.0;-4.0;,
  0.0;44.0;4.0;,
  30.0;44.0;4.0;,
  30.0;44.0;-4.0;,
  0.0;36.0;-4.0;,
  30.0;36.0;-4.0;,
  30.0;36.0;4.0;,
  0.0;36.0;4.0;,
  0.0;36.0;4.0;,
  30.0;36.0;4.0;,
  30.0;44.0;4.0;,
  0.0;44.0;4.0;,
  0.0;36.0;-4.0;,
  0.0;44.0;-4.0;,
  30.0;44.0;-4.0;,
  30.0;36.0;-4.0;,
  60.0;36.0;-4.0;,
  60.0;44.0;-4.0;,
  60.0;44.0;4.0;,
  60.0;36.0;4.0;,
  30.0;36.0;-4.0;,
  30.0;36.0;4.0;,
  30.0;44.0;4.0;,
  30.0;44.0;-4.0;,
  30.0;44.0;-4.0;,
  30.0;44.0;4.0;,
  60.0;44.0;4.0;,
  60.0;44.0;-4.0;,
  30.0;36.0;-4.0;,
  60.0;36.0;-4.0;,
  60.0;36.0;4.0;,
  30.0;36.0;4.0;,
  30.0;36.0;4.0;,
  60.0;36.0;4.0;,
  60.0;44.0;4.0;,
  30.0;44.0;4.0;,
  30.0;36.0;-4.0;,
  30.0;44.0;-4.0;,
  60.0;44.0;-4.0;,
  60.0;36.0;-4.0;,
  6.0;0.0;-6.0;,
  6.0;36.0;-6.0;,
  6.0;36.0;6.0;,
  6.0;0.0;6.0;,
  -6.0;0.0;-6.0;,
  -6.0;0.0;6.0;,
  -6.0;36.0;6.0;,
  -6.0;36.0;-6.0;,
  -6.0;36.0;-6.0;,
  -6.0;36.0;6.0;,
  6.0;36.0;6.0;,
  6.0;36.0;-6.0;,
  -6.0;0.0;-6.0;,
  6.0;0.0;-6.0;,
  6.0;0.0;6.0;,
  -6.0;0.0;6.0;,
  -6.0;0.0;6.0;,
  6.0;0.0;6.0;,
  6.0;36.0;6.0;,
  -6.0;36.0;6.0;,
  -6.0;0.0;-6.0;,
  -6.0;36.0;-6.0;,
  6.0;36.0;-6.0;,
  6.0;0.0;-6.0;;
  18;
  4;0,1,2,3;,
  4;4,5,6,7;,
  4;8,9,10,11;,
  4;12,13,14,15;,
  4;16,17,18,19;,
  4;20,21,22,23;,
  4;24,25,26,27;,
  4;28,29,30,31;,
  4;32,33,34,35;,
  4;36,37,38,39;,
  4;40,41,42,43;,
  4;44,45,46,47;,
  4;48,49,50,51;,
  4;52,53,54,55;,
  4;56,57,58,59;,
  4;60,61,62,63;,
  4;64,65,66,67;,
  4;68,69,70,71;;
  MeshNormals {
   72;
   1.0;0.0;0.0;,
   1.0;0.0;0.0;,
   1.0;0.0;0.0;,
   1.0;0.0;0.0;,
   -1.0;0.0;0.0;,
   -1.0;0.0;0.0;,
   -1.0;0.0;0.0;,
   -1.0;0.0;0.0;,
   0.0;1.0;0.0;,
   0.0;1.0;0.0;,
   0.0;1.0;0.0;,
   0.0;1.0;0.0;,
   0.0;-1.0;0.0;,
   0.0;-1.0;0.0;,
   0.0;-1.0;0.0;,
   0.0;-1.0;0.0;,
   0.0;0.0;1.0;,
   0.0;0.0;1.0;,
   0.0;0.0;1.0;,
   0.0;0.0;1.0;,
   0.0;0.0;-1.0;,
   0.0;0.0;-1.0;,
   0.0;0.0;-1.0;,
   0.0;0.0;-1.0;,
   1.0;0.0;0.0;,
   1.0;0.0;0.0;,
   1.0;0.0;0.0;,
   1.0;0.0;0.0;,
   -1.0;0.0;0.0;,
   -1.0;0.0;0.0;,
   -1.0;0.0;0.0;,
   -1.0;0.0;0.0;,
   0.0;1.0;0.0;,
   0.0;1.0;0.0;,
   0.0;1.0;0.0;,
   0.0;1.0;0.0;,
   0.0;-1.0;0.0;,
   0.0;-1.0;0.0;,
   0.0;-1.0;0.0;,
   0.0;-1.0;0.0;,
   0.0;0.0;1.0;,
   0.0;0.0;1.0;,
   0.0;0.0;1.0;,
   0.0;0.0;1.0;,
   0.0;0.0;-1.0;,
   0.0;0.0;-1.0;,
   0.0;0.0;-1.0;,
   0.0;0.0;-1.0;,
   1.0;0.0;0.0;,
   1.0;0.0;0.0;,
   1.0;0.0;0.0;,
   1.0;0.0;0.0;,
   -1.0;0.0;0.0;,
   -1.0;0.0;0.0;,
   -1.0;0.0;0.0;,
   -1.0;0.0;0.0;,
   0.0;1.0;0.0;,
   0.0;1.0;0.0;,
   0.0;1.0;0.0;,
   0.0;1.0;0.0;,
   0.0;-1.0;0.0;,
   0.0;-1.0;0.0;,
   0.0;-1.0;0.0;,
   0.0;-1.0;0.0;,
   0.0;0.0;1.0;,
   0.0;0.0;1.0;,
   0.0;0.0;1.0;,
   0.0;0.0;1.0;,
   0.0;0.0;-1.0;,
   0.0;0.0;-1.0;,
   0.0;0.0;-1.0;,
   0.0;0.0;-1.0;;
   18;
   4;0,1,2,3;,
   4;4,5,6,7;,
   4;8,9,10,11;,
   4;12,13,14,15;,
   4;16,17,18,19;,
   4;20,21,22,23;,
   4;24,25,26,27;,
   4;28,29,30,31;,
   4;32,33,34,35;,
   4;36,37,38,39;,
   4;40,41,42,43;,
   4;44,45,46,47;,
   4;48,49,50,51;,
   4;52,53,54,55;,
   4;56,57,58,59;,
   4;60,61,62,63;,
   4;64,65,66,67;,
   4;68,69,70,71;;
  }
  MeshMaterialList {
   3;
   18;
   0,0,0,0,0,0,1,1,1,1,1,1,2,2,2,2,2,2;
   { UpperArm }
   { Forearm }
   { Base }
  }
  XSkinMeshHeader {
   1;
   1;
   3;
  }
  SkinWeights {
   "Shoulder";
   24;
   0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20,21,22,23;
   1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0;
   1.0,0.0,0.0,0.0,
   0.0,1.0,0.0,0.0,
   0.0,0.0,1.0,0.0,
   0.0,-40.0,0.0,1.0;;
  }
  SkinWeights {
   "Elbow";
   24;
   24,25,26,27,28,29,30,31,32,33,34,35,36,37,38,39,40,41,42,43,44,45,46,47;
   1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0;
   1.0,0.0,0.0,0.0,
   0.0,1.0,0.0,0.0,
   0.0,0.0,1.0,0.0,
   -30.0,-40.0,0.0,1.0;;
  }
  SkinWeights {
   "Rig";
   24;
   48,49,50,51,52,53,54,55,56,57,58,59,60,61,62,63,64,65,66,67,68,69,70,71;
   1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0,1.0;
   1.0,0.0,0.0,0.0,
   0.0,1.0,0.0,0.0,
   0.0,0.0,1.0,0.0,
   0.0,0.0,0.0,1.0;;
  }
 }
 Frame Shoulder {
  FrameTransformMatrix {
   1.0,0.0,0.0,0.0,
   0.0,1.0,0.0,0.0,
   0.0,0.0,1.0,0.0,
   0.0,40.0,0.0,1.0;;
  }
  Frame Elbow {
   FrameTransformMatrix {
    1.0,0.0,0.0,0.0,
    0.0,1.0,0.0,0.0,
    0.0,0.0,1.0,0.0,
    30.0,0.0,0.0,1.0;;
   }
  }
 }
}
AnimTicksPerSecond {
 4800;
}

AnimationSet Rest {
 Animation {
  { Shoulder }
  AnimationKey {
   0;
   2;
   0;4;1.0,0.0,0.0,0.0;;,
   4800;4;1.0,0.0,0.0,0.0;;;
  }
  AnimationKey {
   2;
   2;
   0;3;0.0,40.0,0.0;;,
   4800;3;0.0,40.0,0.0;;;
  }
 }
 Animation {
  { Elbow }
  AnimationKey {
   0;
   2;
   0;4;1.0,0.0,0.0,0.0;;,
   4800;4;1.0,0.0,0.0,0.0;;;
  }
  AnimationKey {
   2;
   2;
   0;3;30.0,0.0,0.0;;,
   4800;3;30.0,0.0,0.0;;;
  }
 }
}

