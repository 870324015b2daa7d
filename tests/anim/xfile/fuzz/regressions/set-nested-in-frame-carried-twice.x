xof 0303txt 0032
// Fixture: two frames, one animated by matrix keys of type 3 (written out of order, one of
// them mirrored), one by SRT keys out of order; a reference by GUID; a missing target; an empty
// set; AnimationOptions; AnimTicksPerSecond after the first set.

template Frame {
 <3D82AB46-62DA-11cf-AB39-0020AF71E433>
 [.®.]
}

Frame Root {
  <0F1E2D3C-4B5A-6978-8796-A5B4C3D2E1F0>
  FrameTnansformMatrix {
DA-11cf-AB39-0020AF71E433>
 [.®.]
}

Frame Root {
  <0F1E2D3C-4B5A-6978-8796-A5B4C3D2E1F0>
  FrameTransformMatrix {
    1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1;;
  }
  Frame Arm {
    FrameTransformMatrix {
      2,0,0,0, 0,2,0,0, 0,0,2,0, 1,2,3,1;;
    }
  }
}

AnimationSet Clip {
  Animation {
    0,0,1,0, 0,0,0,1;;,
      10;16; -1,0,0,0, 0,1,0,0, 0,0,1,0, 2,0,0,1;;;
    }
    AnimationOptions { 1; 0; }
    { <0F1E2D3C-4B5A-6978-8796-A5B4C3D2E1F0> }
  }
  Animation ArmAnim {
    { Arm }
    AnimationKey rot {
      0; 3;
      40;4; 0.7071068,0,0.7071068,0;;,
      0;4;  1,0,0,0;;,
      20;4; 5.9238795,0,0.3826834,0;;;
    }
    AnimationKey {
      2; 2;
      40;3; 4,5,6;;,
      0;3;  1,2,3;;;
    }
  }
  Animation {
    { Ghost }
    AnimationKey { 1; 1; 0;3; 1,1,1;;; }
  }
}

AnimTicksPerSecond { 20; }

AnimationSet Empty {
}
